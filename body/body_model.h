// Body models: GLB files whose skin carries the standard joint names, and the four that ship in data/bodies/.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

// What a body GLB holds, as far as MotionWave needs to know.
struct BodyCheck {
  std::vector<std::string> joint_names;  // the skin's joints, in skin order
  int vertex_count = 0;                  // over all primitives of the skinned meshes
};

// Checks that `glb` is a binary glTF with a skin whose joints include every standard joint name, each under the
// standard parent (other joints, such as the rig's LHipJoint, may sit between). Errors are one line naming
// `file_name`: not a GLB or truncated, no skin, or which standard joint names the skin lacks.
Result<BodyCheck> check_body_glb(std::string_view glb, std::string_view file_name);

// A body that ships with MotionWave.
struct ShippedBody {
  std::string name;     // "female", "mascot", "skeleton", "stick"
  std::string file;     // the GLB's file name in the bodies folder
  std::string licence;  // "CC0 1.0", "CC BY 3.0"
  std::string credit;   // the line that must be shown wherever the body appears, or empty
};

// Read from bodies.json in shipped_bodies_dir(); empty when the folder or its manifest is missing.
std::vector<ShippedBody> shipped_bodies();

// The folder holding the shipped GLBs: $MOTIONWAVE_BODIES_DIR when set, else the source tree's data/bodies.
std::filesystem::path shipped_bodies_dir();

}  // namespace mw

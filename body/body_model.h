// Body models: GLB files whose skin carries the standard joint names; data/bodies holds the four that ship.
#pragma once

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

}  // namespace mw

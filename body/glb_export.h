// glTF export: a body model posed by a motion on the standard skeleton, as one binary glTF.
#pragma once

#include <string>
#include <string_view>

#include "motion/motion.h"
#include "motion/result.h"

namespace mw {

struct GlbExportOptions {
  std::string animation_name = "motion";
};

// The body GLB `body_glb` (named `body_name` in messages) with one animation of `standard_motion` (a motion on
// standard_skeleton(), e.g. from retarget_to_standard): a rotation channel for every standard joint and a
// translation channel for Hips, LINEAR samplers keyed at the frame times f / frame_rate (duration
// (frames - 1) / frame_rate). The body's own rest pose is respected: each bone gets the world direction the
// standard bone has (a body bound in an A-pose is turned into the motion's pose like a T-pose body), and the root
// translation is scaled by the body's leg length over the standard one. Joints outside the standard skeleton (the
// rig's LHipJoint) keep their rest transform. The mesh, skin, materials and textures are kept as they are.
Result<std::string> export_glb(std::string_view body_glb, std::string_view body_name, const Motion& standard_motion,
                               const GlbExportOptions& options = {});

}  // namespace mw

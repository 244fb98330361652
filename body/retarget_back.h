// Retargeting from the standard skeleton back onto a given rig (the inverse of retarget_to_standard).
#pragma once

#include <string_view>

#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

// Retargets `standard_motion` (a motion on standard_skeleton()) onto `rig`, any skeleton the joint-role map
// knows. Each role bone of the rig (upper arm, forearm, hand, thigh, shin, foot, the pelvis, chest and neck) gets
// the global direction of the matching standard bone, twisted as the standard bone is; the rig's own rest pose
// (A-pose, T-pose, facing) is corrected per bone, so a take retargeted onto the standard skeleton and back keeps
// its limb directions. Joints between roles (twist bones, LHipJoint, extra spine joints) and joints no role
// reaches (fingers, end effectors) keep their rest pose relative to their parent. The hips' translation is
// scaled by the rig's leg length over the standard one. The result animates no joint translation but the root.
// `rig_name` names the rig in error messages.
Result<Motion> retarget_from_standard(const Motion& standard_motion, const Skeleton& rig,
                                      std::string_view rig_name = "rig");

}  // namespace mw

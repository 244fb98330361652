// The standard skeleton: a root and 28 joints that every body model's skin carries, with a fixed T-pose rest.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string_view>

#include "motion/skeleton.h"

namespace mw {

// Joint indices of the standard skeleton, parents before children (the order of standard_skeleton().joints).
enum class StandardJoint : unsigned char {
  Hips,
  LeftUpLeg,
  LeftLeg,
  LeftFoot,
  LeftToeBase,
  RightUpLeg,
  RightLeg,
  RightFoot,
  RightToeBase,
  LowerBack,
  Spine,
  Spine1,
  Neck,
  Neck1,
  Head,
  LeftShoulder,
  LeftArm,
  LeftForeArm,
  LeftHand,
  LeftFingerBase,
  LeftHandFinger1,
  LThumb,
  RightShoulder,
  RightArm,
  RightForeArm,
  RightHand,
  RightFingerBase,
  RightHandFinger1,
  RThumb,
};
inline constexpr int kStandardJointCount = 29;  // the root (Hips) and 28 joints

inline int index_of(StandardJoint joint) { return static_cast<int>(joint); }

// The standard joint names, in index order ("Hips", "LeftUpLeg", ...): the names the body models' joints carry.
std::span<const std::string_view> standard_joint_names();

// The skeleton in metres, +Y up, facing +Z, the character's left on +X, feet on y = 0, every rest rotation identity
// (world-aligned), in the T-pose. Offsets and end sites come from the shared rig's cmu31_joints.json (T-pose heads
// and tails). The rig's LHipJoint and RHipJoint are merged into Hips: they are zero-length bones (their head is the
// Hips head), so UpLeg's offset from Hips is the whole hip offset and no motion is lost. Channels: 6 on the root
// (positions, then Z X Y rotations), Z X Y rotations elsewhere, as CMU's BVH files have them.
const Skeleton& standard_skeleton();

// Rest-pose global positions [joints] of the standard skeleton (metres).
std::span<const Eigen::Vector3f> standard_rest_positions();

}  // namespace mw

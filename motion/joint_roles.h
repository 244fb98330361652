// Joint roles: which joint is the left wrist, the right knee or the head, whatever the file calls it.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/skeleton.h"

namespace mw {

// A role names a point of the body: a joint's global position, not a bone. "LeftShoulder" is where the upper arm
// starts (BVH "LeftArm", ASF "lhumerus"), "LeftWrist" where the forearm ends.
enum class JointRole : unsigned char {
  Root,   // the pelvis / hips joint that carries the root track
  Spine,  // a point on the spine between the pelvis and the shoulders (Kinect "SpineMid")
  Neck,
  Head,
  LeftShoulder,
  RightShoulder,
  LeftElbow,
  RightElbow,
  LeftWrist,
  RightWrist,
  LeftHand,
  RightHand,
  LeftHip,
  RightHip,
  LeftKnee,
  RightKnee,
  LeftAnkle,
  RightAnkle,
  LeftToe,
  RightToe,
};
inline constexpr int kJointRoleCount = 20;

std::string_view joint_role_name(JointRole role);  // "left_wrist"
std::span<const JointRole> all_joint_roles();

struct JointRoleMap {
  std::array<int, kJointRoleCount> joints;  // joint index per role, -1 when the skeleton has no such joint
  std::string convention;  // the shipped map that matched best ("cmu-bvh", "kinect-v2", ...), or "guessed"
  std::array<bool, kJointRoleCount> guessed{};  // true where the role came from a name guess or the chain

  JointRoleMap() { joints.fill(-1); }
  int operator[](JointRole role) const { return joints[static_cast<int>(role)]; }
  int& operator[](JointRole role) { return joints[static_cast<int>(role)]; }
  bool has(JointRole role) const { return (*this)[role] >= 0; }
  bool is_guessed(JointRole role) const { return guessed[static_cast<int>(role)]; }
  // The roles of `wanted` this map lacks, in the order given.
  std::vector<JointRole> missing(std::span<const JointRole> wanted) const;
  std::vector<JointRole> missing() const { return missing(all_joint_roles()); }
};

// Shipped conventions: "cmu-bvh" (LeftArm/LeftForeArm/LeftHand/LeftUpLeg/LeftLeg/LeftFoot, also Mixamo-style
// "mixamorig:LeftArm" and other namespace prefixes), "biovision" (LeftCollar/LeftShoulder/LeftElbow/LeftWrist/
// LeftHip/LeftKnee/LeftAnkle), "cmu-asf" (lhumerus/lradius/lwrist/lfemur/ltibia/lfoot), "iclone-cc" (CC_Base_*),
// "bandai" (UpperArm_L/LowerArm_L/Hand_L/UpperLeg_L/LowerLeg_L/Foot_L), "kinect-v2" (ShoulderLeft/ElbowLeft/...).
// The best-matching convention is used; roles it leaves open are guessed from the names and, when parents are
// known, from the chain (the elbow is the wrist's parent, the knee the ankle's).
JointRoleMap map_joint_roles(const Skeleton& skeleton);
// The same from names alone (no parents), e.g. for position captures.
JointRoleMap map_joint_roles(std::span<const std::string> joint_names);

// Kinect v2 joint names in the SDK's JointType order (the order of LabanotationSuite's CSV captures).
std::span<const std::string_view> kinect_v2_joint_names();

}  // namespace mw

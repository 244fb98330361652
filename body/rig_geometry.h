// Rig geometry shared by retargeting onto the standard skeleton and back onto a source rig (private to body/).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "body/standard_skeleton.h"
#include "motion/joint_roles.h"
#include "motion/motion.h"
#include "motion/skeleton.h"

namespace mw::rig {

using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;
using Mat3 = Eigen::Matrix3f;

inline constexpr float kTiny = 1e-6f;

// An orthonormal frame whose first axis is `primary` and whose second is `secondary` made orthogonal to it;
// nullopt when either is degenerate.
std::optional<Mat3> frame_of(const Vec3& primary, const Vec3& secondary);

// The standard joints and source roles of one side of the body.
struct Side {
  StandardJoint clavicle, arm, forearm, hand, finger_base, finger1, thumb, up_leg, leg, foot, toe;
  JointRole shoulder, elbow, wrist, hand_end, hip, knee, ankle, toe_role;
};
extern const Side kLeftSide;
extern const Side kRightSide;

// World positions [joints] with every rotation identity and the root at the origin.
std::vector<Vec3> rest_positions_of(const Skeleton& skeleton);

// The yaw taking +Z onto the rig's rest forward (from its hip line, else its shoulder line).
Quat rest_facing(const JointRoleMap& roles, const std::vector<Vec3>& rest);

// The source joint where the clavicle before `shoulder` begins, or -1 when the rig has none (the shoulder hangs
// from a trunk role, or the clavicle has no length).
int clavicle_start(const Skeleton& skeleton, const JointRoleMap& roles, const std::vector<Vec3>& rest,
                   JointRole shoulder);

// The summed rest lengths of both legs (hip-knee-ankle) of a rig, or 0 when it has no complete leg; `standard`
// receives the standard skeleton's legs over the same sides.
float leg_length(const JointRoleMap& roles, const std::vector<Vec3>& rest, float& standard);

// For each joint, its slot in Motion::translated_joints or -1.
std::vector<int> translation_slots(const Skeleton& skeleton, const Motion& motion);

// Reserves `count` floats in `values` and, for large buffers on Linux, asks for transparent huge pages before the
// first touch: filling a take of an hour otherwise spends most of its time in page faults (one per 4 KiB).
void reserve_large(std::vector<float>& values, size_t count);

// Forward kinematics of the joints in `wanted` and their ancestors only, without allocating per frame.
class PartialPose {
 public:
  PartialPose(const Skeleton& skeleton, const Motion& motion, const std::vector<int>& wanted);
  // Fills positions [joints x 3] and rotations [joints x 4] of the evaluated joints of frame `frame`.
  void pose(int frame, float* positions, float* rotations) const;

 private:
  const Skeleton& skeleton_;
  const Motion& motion_;
  std::vector<int> order_;  // evaluated joints, parents first
  std::vector<int> slots_;
};

}  // namespace mw::rig

#include "body/rig_geometry.h"

#include <algorithm>
#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace mw::rig {

using R = JointRole;
using S = StandardJoint;

std::optional<Mat3> frame_of(const Vec3& primary, const Vec3& secondary) {
  const float p_norm = primary.norm();
  if (p_norm < kTiny) return std::nullopt;
  const Vec3 p = primary / p_norm;
  Vec3 s = secondary - p * p.dot(secondary);
  const float s_norm = s.norm();
  if (s_norm < 1e-3f * std::max(1.0f, secondary.norm())) return std::nullopt;
  s /= s_norm;
  Mat3 frame;
  frame.col(0) = p;
  frame.col(1) = s;
  frame.col(2) = p.cross(s);
  return frame;
}

const Side kLeftSide = {S::LeftShoulder,    S::LeftArm,      S::LeftForeArm, S::LeftHand,  S::LeftFingerBase,
                        S::LeftHandFinger1, S::LThumb,       S::LeftUpLeg,   S::LeftLeg,   S::LeftFoot,
                        S::LeftToeBase,     R::LeftShoulder, R::LeftElbow,   R::LeftWrist, R::LeftHand,
                        R::LeftHip,         R::LeftKnee,     R::LeftAnkle,   R::LeftToe};
const Side kRightSide = {S::RightShoulder,    S::RightArm,      S::RightForeArm, S::RightHand,  S::RightFingerBase,
                         S::RightHandFinger1, S::RThumb,        S::RightUpLeg,   S::RightLeg,   S::RightFoot,
                         S::RightToeBase,     R::RightShoulder, R::RightElbow,   R::RightWrist, R::RightHand,
                         R::RightHip,         R::RightKnee,     R::RightAnkle,   R::RightToe};

std::vector<Vec3> rest_positions_of(const Skeleton& skeleton) {
  std::vector<Vec3> out(skeleton.joints.size(), Vec3::Zero());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) out[j] = out[parent] + skeleton.joints[j].offset;
  }
  return out;
}

Quat rest_facing(const JointRoleMap& roles, const std::vector<Vec3>& rest) {
  Vec3 side = Vec3::Zero();
  if (roles.has(R::LeftHip) && roles.has(R::RightHip)) {
    side = rest[roles[R::LeftHip]] - rest[roles[R::RightHip]];
  } else if (roles.has(R::LeftShoulder) && roles.has(R::RightShoulder)) {
    side = rest[roles[R::LeftShoulder]] - rest[roles[R::RightShoulder]];
  }
  // The character's left is +X when it faces +Z: forward = left x up.
  Vec3 forward = side.cross(Vec3::UnitY());
  forward.y() = 0.0f;
  if (forward.norm() < kTiny) return Quat::Identity();
  return Quat::FromTwoVectors(Vec3::UnitZ(), forward.normalized());
}

int clavicle_start(const Skeleton& skeleton, const JointRoleMap& roles, const std::vector<Vec3>& rest,
                   JointRole shoulder) {
  if (!roles.has(shoulder)) return -1;
  const int parent = skeleton.joints[roles[shoulder]].parent;
  if (parent < 0) return -1;
  for (R trunk : {R::Root, R::Spine, R::Neck, R::Head}) {
    if (roles[trunk] == parent) return -1;
  }
  if ((rest[parent] - rest[roles[shoulder]]).norm() < 0.01f) return -1;
  return parent;
}

float leg_length(const JointRoleMap& roles, const std::vector<Vec3>& rest, float& standard) {
  const auto std_rest = standard_rest_positions();
  float source = 0.0f;
  standard = 0.0f;
  for (const Side* side : {&kLeftSide, &kRightSide}) {
    if (!roles.has(side->hip) || !roles.has(side->knee) || !roles.has(side->ankle)) continue;
    const int hip = roles[side->hip], knee = roles[side->knee], ankle = roles[side->ankle];
    source += (rest[knee] - rest[hip]).norm() + (rest[ankle] - rest[knee]).norm();
    const Vec3& std_hip = std_rest[index_of(side->up_leg)];
    const Vec3& std_knee = std_rest[index_of(side->leg)];
    const Vec3& std_ankle = std_rest[index_of(side->foot)];
    standard += (std_knee - std_hip).norm() + (std_ankle - std_knee).norm();
  }
  return source;
}

std::vector<int> translation_slots(const Skeleton& skeleton, const Motion& motion) {
  std::vector<int> slots(skeleton.joints.size(), -1);
  for (size_t s = 0; s < motion.translated_joints.size(); ++s) slots[motion.translated_joints[s]] = int(s);
  return slots;
}

void reserve_large(std::vector<float>& values, size_t count) {
  values.reserve(count);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr size_t kPage = 4096, kLarge = size_t(8) << 20;
  const size_t bytes = values.capacity() * sizeof(float);
  if (bytes < kLarge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(values.data());
  const std::uintptr_t first = (begin + kPage - 1) / kPage * kPage, last = (begin + bytes) / kPage * kPage;
  // Advice only: where the kernel declines, the buffer is filled on ordinary pages.
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

PartialPose::PartialPose(const Skeleton& skeleton, const Motion& motion, const std::vector<int>& wanted)
    : skeleton_(skeleton), motion_(motion), slots_(translation_slots(skeleton, motion)) {
  std::vector<bool> needed(skeleton.joints.size(), false);
  for (int joint : wanted) {
    for (int j = joint; j >= 0 && !needed[j]; j = skeleton.joints[j].parent) needed[j] = true;
  }
  for (size_t j = 0; j < needed.size(); ++j) {
    if (needed[j]) order_.push_back(int(j));
  }
}

void PartialPose::pose(int frame, float* positions, float* rotations) const {
  const float* local = &motion_.local_rotations[4 * size_t(frame) * motion_.joint_count];
  for (int j : order_) {
    const Joint& joint = skeleton_.joints[j];
    Eigen::Map<Vec3> position(positions + 3 * j);
    Eigen::Map<Quat> rotation(rotations + 4 * j);
    if (joint.parent < 0) {
      position = motion_.root_position(frame);
      rotation = Eigen::Map<const Quat>(local + 4 * j);
      continue;
    }
    const Eigen::Map<const Vec3> parent_position(positions + 3 * joint.parent);
    const Eigen::Map<const Quat> parent_rotation(rotations + 4 * joint.parent);
    const Vec3 translation = slots_[j] >= 0 ? Vec3(motion_.joint_translation(frame, slots_[j])) : joint.offset;
    position = parent_position + parent_rotation * translation;
    rotation = parent_rotation * Eigen::Map<const Quat>(local + 4 * j);
  }
}

}  // namespace mw::rig

#include "motion/body_root.h"

#include <algorithm>
#include <cmath>

#include "motion/joint_roles.h"

namespace mw {
namespace {

int translation_slot(const Motion& motion, int joint) {
  const auto it = std::find(motion.translated_joints.begin(), motion.translated_joints.end(), joint);
  return it == motion.translated_joints.end() ? -1 : int(it - motion.translated_joints.begin());
}

// Rest positions relative to `origin`, in its frame (rest rotations are identity), for joints below it.
std::vector<Eigen::Vector3f> rest_below(const Skeleton& skeleton, int origin) {
  std::vector<Eigen::Vector3f> rest(skeleton.joints.size(), Eigen::Vector3f::Zero());
  std::vector<bool> below(skeleton.joints.size(), false);
  below[origin] = true;
  for (size_t j = size_t(origin) + 1; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < 0 || !below[parent]) continue;
    below[j] = true;
    rest[j] = rest[parent] + skeleton.joints[j].offset;
  }
  return rest;
}

// The coordinate axis (signed) nearest to a direction.
Eigen::Vector3f nearest_axis(const Eigen::Vector3f& direction) {
  int axis = 0;
  direction.cwiseAbs().maxCoeff(&axis);
  Eigen::Vector3f out = Eigen::Vector3f::Zero();
  out[axis] = direction[axis] < 0 ? -1.0f : 1.0f;
  return out;
}

Eigen::Vector3f forward_axis(const Skeleton& skeleton, const JointRoleMap& roles, int body_root) {
  using R = JointRole;
  if (!roles.has(R::LeftHip) || !roles.has(R::RightHip)) return Eigen::Vector3f::UnitZ();
  const std::vector<Eigen::Vector3f> rest = rest_below(skeleton, body_root);
  const Eigen::Vector3f across = rest[roles[R::LeftHip]] - rest[roles[R::RightHip]];
  Eigen::Vector3f up = Eigen::Vector3f::UnitY();
  for (R role : {R::Neck, R::Head, R::Spine}) {
    if (!roles.has(role) || roles[role] == body_root) continue;
    const Eigen::Vector3f line = rest[roles[role]];
    if (line.norm() > 1e-6f) {
      up = nearest_axis(line);
      break;
    }
  }
  Eigen::Vector3f forward = across.cross(up);
  if (forward.norm() < 1e-6f) return Eigen::Vector3f::UnitZ();
  return forward.normalized();
}

}  // namespace

BodyRoot joint0_body_root(const Eigen::Vector3f& forward_local) {
  BodyRoot root;
  root.chain = {0};
  root.offsets = {Eigen::Vector3f::Zero()};
  root.forward_local = forward_local;
  return root;
}

int body_root_joint(const Skeleton& skeleton) {
  const JointRoleMap roles = map_joint_roles(skeleton);
  const int joint = roles[JointRole::Root];
  return joint >= 0 && joint < skeleton.joint_count() ? joint : 0;
}

BodyRoot find_body_root(const Skeleton& skeleton) {
  if (skeleton.joints.empty()) return joint0_body_root();
  const JointRoleMap roles = map_joint_roles(skeleton);
  BodyRoot root;
  root.joint = roles.has(JointRole::Root) ? roles[JointRole::Root] : 0;
  for (int j = root.joint; j >= 0; j = skeleton.joints[j].parent) root.chain.push_back(j);
  std::reverse(root.chain.begin(), root.chain.end());
  for (int j : root.chain) root.offsets.push_back(skeleton.joints[j].offset);
  root.forward_local = forward_axis(skeleton, roles, root.joint);
  return root;
}

RootTransform chain_transform(const BodyRoot& root, const Motion& motion, int frame, int depth) {
  RootTransform transform;
  for (int d = 0; d <= depth && d < int(root.chain.size()); ++d) {
    const int joint = root.chain[d];
    const Eigen::Quaternionf local(motion.local_rotation(frame, joint));
    if (d == 0) {
      transform.position = motion.root_position(frame);
      transform.rotation = local;
      continue;
    }
    const int slot = translation_slot(motion, joint);
    const Eigen::Vector3f translation =
        slot >= 0 ? Eigen::Vector3f(motion.joint_translation(frame, slot)) : root.offsets[d];
    transform.position += transform.rotation * translation;
    transform.rotation = (transform.rotation * local).normalized();
  }
  return transform;
}

void set_body_root_transform(const BodyRoot& root, Motion& motion, int frame, const RootTransform& transform) {
  const int depth = int(root.chain.size()) - 1;
  if (depth <= 0) {
    motion.root_position(frame) = transform.position;
    motion.local_rotation(frame, 0) = transform.rotation.normalized();
    return;
  }
  const RootTransform parent = chain_transform(root, motion, frame, depth - 1);
  motion.local_rotation(frame, root.joint) = (parent.rotation.conjugate() * transform.rotation).normalized();
  const int slot = translation_slot(motion, root.joint);
  if (slot >= 0) {
    motion.joint_translation(frame, slot) = parent.rotation.conjugate() * (transform.position - parent.position);
    return;
  }
  const Eigen::Vector3f now = body_root_transform(root, motion, frame).position;
  motion.root_position(frame) += transform.position - now;
}

}  // namespace mw

#include "compose/root_alignment.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mw {

Eigen::Vector3f RootAlignment::apply(const Eigen::Vector3f& p) const {
  return rotation() * p + Eigen::Vector3f(float(dx_m), float(dy_m), float(dz_m));
}

Eigen::Quaternionf RootAlignment::rotation() const { return heading_rotation(yaw_rad); }

RootAlignment RootAlignment::after(const RootAlignment& first) const {
  // R2 (R1 p + t1) + t2 = (R2 R1) p + (R2 t1 + t2)
  const Eigen::Vector3f t = rotation() * Eigen::Vector3f(float(first.dx_m), float(first.dy_m), float(first.dz_m));
  return {wrap_heading_rad(yaw_rad + first.yaw_rad), dx_m + t.x(), dz_m + t.z(), dy_m + t.y()};
}

Eigen::Vector3f body_forward_axis(const Skeleton& skeleton) { return find_body_root(skeleton).forward_local; }

Eigen::Quaternionf root_tilt(const Eigen::Quaternionf& root_rotation, const Eigen::Vector3f& forward_local) {
  return (heading_rotation(rotation_heading_rad(root_rotation, forward_local)).conjugate() * root_rotation)
      .normalized();
}

RootAlignment align_root(const Motion& a, int a_frame, const Motion& b, int b_frame,
                         const Eigen::Vector3f& forward_local) {
  return align_root(joint0_body_root(forward_local), a, a_frame, b, b_frame);
}

RootAlignment align_root(const BodyRoot& root, const Motion& a, int a_frame, const Motion& b, int b_frame) {
  assert(a_frame >= 0 && a_frame < a.frame_count && b_frame >= 0 && b_frame < b.frame_count);
  const RootTransform at_a = body_root_transform(root, a, a_frame), at_b = body_root_transform(root, b, b_frame);
  RootAlignment alignment;
  alignment.yaw_rad = wrap_heading_rad(rotation_heading_rad(at_a.rotation, root.forward_local) -
                                       rotation_heading_rad(at_b.rotation, root.forward_local));
  // t = p_A - R p_B in X-Z, so that B's body root at b_frame lands on A's.
  const Eigen::Vector3f rotated_b = alignment.rotation() * at_b.position;
  alignment.dx_m = double(at_a.position.x()) - rotated_b.x();
  alignment.dz_m = double(at_a.position.z()) - rotated_b.z();
  return alignment;
}

void apply_root_alignment(Motion& motion, const RootAlignment& alignment) {
  const Eigen::Quaternionf rotation = alignment.rotation();
  for (int f = 0; f < motion.frame_count; ++f) {
    motion.root_position(f) = alignment.apply(motion.root_position(f));
    motion.local_rotation(f, 0) = (rotation * Eigen::Quaternionf(motion.local_rotation(f, 0))).normalized();
  }
}

void apply_root_alignment(const BodyRoot& root, Motion& motion, const RootAlignment& alignment) {
  const bool own_translation = std::find(motion.translated_joints.begin(), motion.translated_joints.end(),
                                         root.joint) != motion.translated_joints.end();
  if (root.chain.size() <= 1 || !own_translation) {
    apply_root_alignment(motion, alignment);
    return;
  }
  const Eigen::Quaternionf rotation = alignment.rotation();
  for (int f = 0; f < motion.frame_count; ++f) {
    const RootTransform transform = body_root_transform(root, motion, f);
    set_body_root_transform(root, motion, f, {rotation * transform.rotation, alignment.apply(transform.position)});
  }
}

}  // namespace mw

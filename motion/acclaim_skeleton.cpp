// The skeleton of an ASF, and how each joint's AMC values become its tracks (motion/impl/acclaim.h).
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "motion/impl/acclaim.h"

namespace mw::impl {
namespace {

// Rotations about fixed axes, the first listed applied first (Acclaim): R = R(last) * ... * R(first).
Eigen::Quaterniond fixed_axes_rotation(const std::array<Axis, 3>& sequence, const Eigen::Vector3d& xyz_rad) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (const Axis axis : sequence) {
    const int a = static_cast<int>(axis);
    q = Eigen::AngleAxisd(xyz_rad[a], Eigen::Vector3d::Unit(a)) * q;
  }
  return q;
}

// The listed rotation axes first, then the missing ones in x, y, z order: `rx rz` gives XZY.
EulerOrder order_of_rotations(const std::vector<Dof>& dofs) {
  std::array<Axis, 3> axes{};
  std::array<bool, 3> used{};
  int n = 0;
  for (const Dof dof : dofs) {
    if (is_rotation(dof)) axes[n++] = Axis(dof_axis(dof)), used[dof_axis(dof)] = true;
  }
  for (int a = 0; a < 3; ++a) {
    if (!used[a]) axes[n++] = Axis(a);
  }
  return euler_order_from_axes(axes[0], axes[1], axes[2]).value_or(EulerOrder::XYZ);
}

std::vector<Channel> channels_of(const std::vector<Dof>& dofs) {
  std::vector<Channel> channels;
  for (const Dof dof : dofs) {
    if (is_rotation(dof)) channels.push_back(Channel(int(Channel::Xrotation) + dof_axis(dof)));
    if (is_translation(dof)) channels.push_back(Channel(int(Channel::Xposition) + dof_axis(dof)));
    // `l` (stretch along the bone) has no channel in the model; it moves the children (see JointTrack).
  }
  return channels;
}

}  // namespace

Layout build_layout(const Asf& asf, double metres_per_unit) {
  Layout layout;
  layout.metres_per_unit = metres_per_unit;
  layout.angle_scale = asf.degrees ? kRadiansPerDegree : 1.0;
  layout.root_position = asf.root.position * metres_per_unit;
  Skeleton& skeleton = layout.skeleton;
  skeleton.unit_scale = metres_per_unit;
  skeleton.source_format = "asf";

  Joint root;
  root.name = "root";
  root.channels = channels_of(asf.root.order);
  root.rotation_order = order_of_rotations(asf.root.order);
  skeleton.joints.push_back(std::move(root));
  JointTrack root_track;
  root_track.dofs = asf.root.order;
  root_track.axis = fixed_axes_rotation(euler_axes(asf.root.axis), asf.root.orientation * layout.angle_scale);
  layout.tracks.push_back(root_track);
  layout.joint_by_name.emplace("root", 0);

  // Depth first in the hierarchy's order, so that parents precede children as in a BVH file.
  struct Pending {
    int bone;
    int parent_joint;
  };
  std::vector<Pending> stack;
  for (auto it = asf.root_children.rbegin(); it != asf.root_children.rend(); ++it) stack.push_back({*it, 0});
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const AsfBone& bone = asf.bones[pending.bone];
    const int joint_index = skeleton.joint_count();
    const double norm = bone.direction.norm();
    const Eigen::Vector3d direction = norm > 0.0 ? Eigen::Vector3d(bone.direction / norm) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d bone_end = direction * bone.length * metres_per_unit;

    Joint joint;
    joint.name = bone.name;
    joint.parent = pending.parent_joint;
    joint.channels = channels_of(bone.dofs);
    joint.rotation_order = order_of_rotations(bone.dofs);
    if (bone.children.empty()) joint.end_site = bone_end.cast<float>();
    // The joint sits at the bone's start, which is the parent bone's end (the root's children start at the root).
    if (pending.parent_joint > 0) {
      const AsfBone& parent_bone = asf.bones[asf.bones[pending.bone].parent];
      const double parent_norm = parent_bone.direction.norm();
      if (parent_norm > 0.0) {
        joint.offset = (parent_bone.direction / parent_norm * parent_bone.length * metres_per_unit).cast<float>();
      }
    }
    skeleton.joints.push_back(std::move(joint));

    JointTrack track;
    track.dofs = bone.dofs;
    track.axis = fixed_axes_rotation(euler_axes(bone.axis_order), bone.axis * layout.angle_scale);
    track.direction = direction;
    track.translates = std::any_of(bone.dofs.begin(), bone.dofs.end(), is_translation);
    track.stretches = std::find(bone.dofs.begin(), bone.dofs.end(), Dof::L) != bone.dofs.end();
    layout.tracks.push_back(track);
    layout.joint_by_name.emplace(bone.name, joint_index);

    for (auto it = bone.children.rbegin(); it != bone.children.rend(); ++it) stack.push_back({*it, joint_index});
  }

  // A joint's translation is animated when its bone has tx/ty/tz or its parent bone stretches (`l`).
  for (int j = 1; j < skeleton.joint_count(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (layout.tracks[j].translates || (parent > 0 && layout.tracks[parent].stretches)) {
      layout.translated_joints.push_back(j);
    }
  }
  return layout;
}

}  // namespace mw::impl

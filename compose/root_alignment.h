// Root alignment (the paper's section 6.3): B is turned about +y and moved in X-Z so that it continues A.
// Axes: x right, y up, z toward the viewer; yaw (heading) is rotation about +y, so yaw θ turns +z into
// (sin θ, 0, cos θ).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motion/body_frame.h"
#include "motion/body_root.h"
#include "motion/motion.h"
#include "motion/skeleton.h"

namespace mw {

// A rigid motion of the ground plane, with an optional height offset: p' = R_y(yaw_rad) p + (dx_m, dy_m, dz_m).
struct RootAlignment {
  double yaw_rad = 0.0;
  double dx_m = 0.0;
  double dz_m = 0.0;
  double dy_m = 0.0;  // 0 for the paper's rule (height is kept); Ceres refinement may add a small offset

  Eigen::Vector3f apply(const Eigen::Vector3f& p) const;
  Eigen::Quaternionf rotation() const;
  // The alignment that applies `first`, then this one.
  RootAlignment after(const RootAlignment& first) const;
};

// The body's forward direction in the body root's own frame (find_body_root(skeleton).forward_local): perpendicular
// to the line from the right hip to the left hip in the rest pose (forward = (left - right) x up). Skeletons whose
// root axes are not the body's (iClone's CC_Base_Hip, Bandai's Hips) need it; +z when the hips are not known.
Eigen::Vector3f body_forward_axis(const Skeleton& skeleton);

// Headings of root rotations, rotations about +y and wrapped angles are motion/body_frame.h's
// (rotation_heading_rad, heading_rotation, wrap_heading_rad): one implementation for every module.

// Splits a root rotation into heading and tilt: root_rotation = heading_rotation(heading) * tilt.
Eigen::Quaternionf root_tilt(const Eigen::Quaternionf& root_rotation,
                             const Eigen::Vector3f& forward_local = Eigen::Vector3f::UnitZ());

// Section 6.3: the alignment that gives B at b_frame A's heading at a_frame and puts B's root there on A's root in
// X-Z. Applied to every frame of B it gives frame f A's yaw plus B's own change of yaw since b_frame, and B's X-Z
// travel rotated by the yaw difference; height is kept.
RootAlignment align_root(const Motion& a, int a_frame, const Motion& b, int b_frame,
                         const Eigen::Vector3f& forward_local = Eigen::Vector3f::UnitZ());

// The same on the body's root (its global rotation and position, whatever joints sit above it).
RootAlignment align_root(const BodyRoot& root, const Motion& a, int a_frame, const Motion& b, int b_frame);

// Applies the alignment to the root track: root positions and root rotations (joint 0). The other joints' local
// rotations are relative to their parents and do not change.
void apply_root_alignment(Motion& motion, const RootAlignment& alignment);
// The same on the body's root: when it has a translation channel of its own below joint 0 (Bandai's Hips under a
// static joint_Root), its global transform is turned and moved and the joints above it are left as they are, so a
// static root stays static; otherwise at joint 0. Either way the body moves rigidly.
void apply_root_alignment(const BodyRoot& root, Motion& motion, const RootAlignment& alignment);

}  // namespace mw

// The body's heading and size: one implementation for score generation (laban/), the segmenter's features
// (segment/), the pose features (index/) and root alignment (compose/). The heading is read either from a posed
// frame's joint positions (the line across the hips, and the shoulders when asked) or from the body root's rotation.
// Axes: x right, y up, z toward the viewer. A heading is a yaw about +y with 0 facing +z: heading θ faces
// (sin θ, 0, cos θ) and has the body's left at (cos θ, 0, -sin θ).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <vector>

#include "motion/joint_roles.h"
#include "motion/skeleton.h"

namespace mw {

// The body's heading on the floor, as its lateral axis. The default faces +z (the left is +x).
struct BodyHeading {
  Eigen::Vector3f left = Eigen::Vector3f::UnitX();  // unit, horizontal, towards the body's left

  // Unit, horizontal, the way the body faces: left x up.
  Eigen::Vector3f forward() const { return left.cross(Eigen::Vector3f::UnitY()); }
  // The yaw about +y in (-pi, pi], 0 facing +z, counter-clockwise seen from above positive.
  double heading_rad() const;
  // A world-space vector in the heading frame: x towards the body's left, y up, z forward.
  Eigen::Vector3f to_heading_frame(const Eigen::Vector3f& world) const;
};

// The heading of a line across the body pointing to its left (left hip - right hip, plus left shoulder - right
// shoulder when the shoulders count): the line made horizontal and unit. nullopt when its horizontal part is shorter
// than 1e-6 or not finite: a body seen edge-on from above (lying along that line) has no heading.
std::optional<BodyHeading> heading_from_across(const Eigen::Vector3f& across);

// Which joints give the line across the body.
enum class HeadingLine : unsigned char {
  Hips,              // left hip - right hip: the pelvis heading (score turns, the segmenter's features)
  HipsAndShoulders,  // (left hip - right hip) + (left shoulder - right shoulder): the pose features
};

// The roles a heading line reads.
std::span<const JointRole> heading_line_roles(HeadingLine line);

// The line across the body at one posed frame: `frame_positions` holds [joints x 3] global positions, `roles` names
// its joints (every role of heading_line_roles(line) must be mapped).
Eigen::Vector3f across_line(std::span<const float> frame_positions, const JointRoleMap& roles, HeadingLine line);

// Follows the heading from frame to frame: a frame without a heading (edge-on) keeps the previous frame's, and
// frames before the first that has one face +z.
class HeadingTracker {
 public:
  const BodyHeading& update(const Eigen::Vector3f& across) {
    if (const std::optional<BodyHeading> heading = heading_from_across(across)) current_ = *heading;
    return current_;
  }
  const BodyHeading& current() const { return current_; }

 private:
  BodyHeading current_;
};

// The heading of every frame of [frames x joints x 3] global positions, through a HeadingTracker.
std::vector<BodyHeading> body_headings(std::span<const float> positions, int joint_count, const JointRoleMap& roles,
                                       HeadingLine line);

// Headings made continuous (no jump of 2 pi between neighbouring frames), starting at the first frame's heading.
std::vector<double> unwrap_headings_rad(std::span<const BodyHeading> headings);

// Wraps an angle to (-pi, pi].
double wrap_heading_rad(double angle_rad);
// The rotation about +y by heading_rad.
Eigen::Quaternionf heading_rotation(double heading_rad);

// The heading of the body root's global rotation, radians in (-pi, pi]: the yaw of its forward axis (forward_local,
// e.g. BodyRoot::forward_local) projected on the floor, measured from forward_local's own yaw, so that the rest pose
// has heading 0. When the forward axis is (nearly) vertical (the body lies on its back or front), the axis turned
// 90 degrees from it about y gives the heading instead.
double rotation_heading_rad(const Eigen::Quaternionf& root_rotation,
                            const Eigen::Vector3f& forward_local = Eigen::Vector3f::UnitZ());

// The body's size along its rest bones, whatever axis the rig's rest pose stands on: lengths summed along the
// skeleton's chains. 0 where the roles are not mapped or not chained (the head not below the root, an ankle not
// below its hip). Skeleton::rest_height is the other measure the library uses: the vertical extent of the rest pose.
struct BodyLengths {
  double trunk_m = 0.0;  // root to head
  double leg_m = 0.0;    // hip to ankle, the mean of both legs

  bool known() const { return trunk_m > 0.0 && leg_m > 0.0; }
  // Trunk plus leg: about the standing height from ankle to head; 0 when not known.
  double body_m() const { return known() ? trunk_m + leg_m : 0.0; }
};
BodyLengths rest_body_lengths(const Skeleton& skeleton, const JointRoleMap& roles);

// The leg length (hip to knee plus knee to ankle) of posed frames, [frames x joints x 3]: the median over the frames
// of both legs. The roles of both hips, knees and ankles must be mapped; 0 without frames.
double posed_leg_length_m(std::span<const float> positions, int joint_count, const JointRoleMap& roles);

}  // namespace mw

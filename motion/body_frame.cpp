#include "motion/body_frame.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace mw {
namespace {

using R = JointRole;

constexpr JointRole kHipRoles[] = {R::LeftHip, R::RightHip};
constexpr JointRole kHipAndShoulderRoles[] = {R::LeftHip, R::RightHip, R::LeftShoulder, R::RightShoulder};

Eigen::Vector3f joint_position(std::span<const float> frame_positions, int joint) {
  const size_t at = 3 * static_cast<size_t>(joint);
  assert(joint >= 0 && at + 3 <= frame_positions.size());
  return {frame_positions[at], frame_positions[at + 1], frame_positions[at + 2]};
}

// Summed rest offsets from `joint` up to `ancestor` (excluded); -1 when `ancestor` is not above `joint`.
double chain_length_m(const Skeleton& skeleton, int joint, int ancestor) {
  if (joint < 0 || ancestor < 0) return -1.0;
  double length = 0.0;
  while (joint >= 0 && joint != ancestor) {
    length += skeleton.joints[joint].offset.norm();
    joint = skeleton.joints[joint].parent;
  }
  return joint == ancestor ? length : -1.0;
}

}  // namespace

double BodyHeading::heading_rad() const {
  const Eigen::Vector3f facing = forward();
  return std::atan2(facing.x(), facing.z());
}

Eigen::Vector3f BodyHeading::to_heading_frame(const Eigen::Vector3f& world) const {
  return {left.dot(world), world.y(), forward().dot(world)};
}

std::optional<BodyHeading> heading_from_across(const Eigen::Vector3f& across) {
  Eigen::Vector3f horizontal = across;
  horizontal.y() = 0.0f;
  const float norm = horizontal.norm();
  if (!(norm > 1e-6f) || !std::isfinite(norm)) return std::nullopt;
  BodyHeading heading;
  heading.left = horizontal / norm;
  return heading;
}

std::span<const JointRole> heading_line_roles(HeadingLine line) {
  if (line == HeadingLine::Hips) return kHipRoles;
  return kHipAndShoulderRoles;
}

Eigen::Vector3f across_line(std::span<const float> frame_positions, const JointRoleMap& roles, HeadingLine line) {
  auto at = [&](JointRole role) { return joint_position(frame_positions, roles[role]); };
  const Eigen::Vector3f hips = at(R::LeftHip) - at(R::RightHip);
  if (line == HeadingLine::Hips) return hips;
  return hips + (at(R::LeftShoulder) - at(R::RightShoulder));
}

std::vector<BodyHeading> body_headings(std::span<const float> positions, int joint_count, const JointRoleMap& roles,
                                       HeadingLine line) {
  assert(joint_count > 0 && positions.size() % (3 * static_cast<size_t>(joint_count)) == 0);
  const size_t stride = 3 * static_cast<size_t>(joint_count);
  const size_t frames = positions.size() / stride;
  std::vector<BodyHeading> headings(frames);
  HeadingTracker tracker;
  for (size_t f = 0; f < frames; ++f) {
    headings[f] = tracker.update(across_line(positions.subspan(f * stride, stride), roles, line));
  }
  return headings;
}

std::vector<double> unwrap_headings_rad(std::span<const BodyHeading> headings) {
  std::vector<double> out(headings.size());
  for (size_t f = 0; f < headings.size(); ++f) {
    const double heading = headings[f].heading_rad();
    out[f] = f == 0 ? heading : out[f - 1] + std::remainder(heading - out[f - 1], 2 * std::numbers::pi);
  }
  return out;
}

double wrap_heading_rad(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

Eigen::Quaternionf heading_rotation(double heading_rad) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(static_cast<float>(heading_rad), Eigen::Vector3f::UnitY()));
}

double rotation_heading_rad(const Eigen::Quaternionf& root_rotation, const Eigen::Vector3f& forward_local) {
  const Eigen::Vector3f forward = root_rotation * forward_local;
  // The yaw of forward_local itself is the rest heading; headings are measured from it.
  const double rest_yaw = std::atan2(forward_local.x(), forward_local.z());
  if (forward.x() * forward.x() + forward.z() * forward.z() > 1e-4f) {
    return wrap_heading_rad(std::atan2(forward.x(), forward.z()) - rest_yaw);
  }
  // The side axis: forward turned by -90 degrees about y, i.e. R_y(-pi/2) f, whose yaw is the heading - pi/2.
  const Eigen::Vector3f side = root_rotation * (heading_rotation(-0.5 * std::numbers::pi) * forward_local);
  return wrap_heading_rad(std::atan2(side.x(), side.z()) + 0.5 * std::numbers::pi - rest_yaw);
}

BodyLengths rest_body_lengths(const Skeleton& skeleton, const JointRoleMap& roles) {
  BodyLengths lengths;
  const double trunk = chain_length_m(skeleton, roles[R::Head], roles[R::Root]);
  const double left_leg = chain_length_m(skeleton, roles[R::LeftAnkle], roles[R::LeftHip]);
  const double right_leg = chain_length_m(skeleton, roles[R::RightAnkle], roles[R::RightHip]);
  if (trunk > 0.0) lengths.trunk_m = trunk;
  if (left_leg > 0.0 && right_leg > 0.0) lengths.leg_m = 0.5 * (left_leg + right_leg);
  return lengths;
}

double posed_leg_length_m(std::span<const float> positions, int joint_count, const JointRoleMap& roles) {
  assert(joint_count > 0 && positions.size() % (3 * static_cast<size_t>(joint_count)) == 0);
  const size_t stride = 3 * static_cast<size_t>(joint_count);
  const size_t frames = positions.size() / stride;
  if (frames == 0) return 0.0;
  struct Leg {
    JointRole hip, knee, ankle;
  };
  static constexpr Leg kLegs[2] = {{R::LeftHip, R::LeftKnee, R::LeftAnkle}, {R::RightHip, R::RightKnee, R::RightAnkle}};
  std::vector<float> lengths;
  lengths.reserve(2 * frames);
  for (size_t f = 0; f < frames; ++f) {
    const std::span<const float> frame = positions.subspan(f * stride, stride);
    for (const Leg& leg : kLegs) {
      const Eigen::Vector3f hip = joint_position(frame, roles[leg.hip]);
      const Eigen::Vector3f knee = joint_position(frame, roles[leg.knee]);
      const Eigen::Vector3f ankle = joint_position(frame, roles[leg.ankle]);
      lengths.push_back((knee - hip).norm() + (ankle - knee).norm());
    }
  }
  // The lower median: the k-th smallest with k = floor((n - 1) / 2).
  const size_t k = (lengths.size() - 1) / 2;
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(k), lengths.end());
  return lengths[k];
}

}  // namespace mw

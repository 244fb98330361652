#include "laban/body_frame.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace mw {
namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

}  // namespace

std::optional<BodyFrame> chest_frame(const Eigen::Vector3f& shoulder_left, const Eigen::Vector3f& shoulder_right,
                                     const Eigen::Vector3f& spine) {
  const Eigen::Vector3f left = shoulder_left - shoulder_right;
  // (down the torso) x (left) = forward in a right-handed frame.
  const Eigen::Vector3f forward = (spine - shoulder_right).cross(left);
  if (left.norm() < 1e-6f || forward.norm() < 1e-9f) return std::nullopt;
  BodyFrame frame;
  frame.left = left.normalized();
  frame.forward = forward.normalized();
  frame.up = frame.forward.cross(frame.left);
  return frame;
}

std::optional<BodyFrame> pelvis_frame(const Eigen::Vector3f& hip_left, const Eigen::Vector3f& hip_right) {
  const std::optional<BodyHeading> heading = heading_from_across(hip_left - hip_right);
  if (!heading) return std::nullopt;
  return pelvis_frame(*heading);
}

BodyFrame pelvis_frame(const BodyHeading& heading) {
  BodyFrame frame;
  frame.left = heading.left;
  frame.up = Eigen::Vector3f::UnitY();
  frame.forward = heading.forward();
  return frame;
}

std::optional<SphericalAngles> spherical_angles(const Eigen::Vector3f& v) {
  const float length = v.norm();
  if (!(length > 1e-9f)) return std::nullopt;
  SphericalAngles angles;
  angles.zenith_rad = std::acos(std::clamp(v.z() / length, -1.0f, 1.0f));
  angles.azimuth_rad = std::atan2(v.y(), v.x());
  return angles;
}

DirectionSign quantize(const SphericalAngles& angles) {
  const float zenith = angles.zenith_rad;
  if (zenith < 22.5f * kDegree) return {Direction::Place, Level::High};
  if (zenith >= 157.5f * kDegree) return {Direction::Place, Level::Low};
  const Level level = zenith < 67.5f * kDegree ? Level::High : zenith < 112.5f * kDegree ? Level::Middle : Level::Low;
  // Sector index 0..7 counter-clockwise (towards the left) from forward; rounding takes care of the seam at +/-180.
  int sector = static_cast<int>(std::lround(angles.azimuth_rad / (45.0f * kDegree)));
  sector = ((sector % 8) + 8) % 8;
  static constexpr Direction kSectors[8] = {Direction::Forward,      Direction::LeftForward, Direction::Left,
                                            Direction::LeftBackward, Direction::Backward,    Direction::RightBackward,
                                            Direction::Right,        Direction::RightForward};
  return {kSectors[sector], level};
}

std::optional<DirectionSign> quantize(const BodyFrame& frame, const Eigen::Vector3f& world_vector) {
  const std::optional<SphericalAngles> angles = spherical_angles(frame.to_body(world_vector));
  if (!angles) return std::nullopt;
  return quantize(*angles);
}

}  // namespace mw

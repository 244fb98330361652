// Body frames and the quantisation of a limb direction into Labanotation's nine directions and three levels.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "laban/score.h"
#include "motion/body_frame.h"

namespace mw {

// An orthonormal frame given in world coordinates: forward, left and up of the body.
struct BodyFrame {
  Eigen::Vector3f forward = Eigen::Vector3f::UnitZ();
  Eigen::Vector3f left = Eigen::Vector3f::UnitX();
  Eigen::Vector3f up = Eigen::Vector3f::UnitY();

  Eigen::Vector3f to_body(const Eigen::Vector3f& world) const {
    return {forward.dot(world), left.dot(world), up.dot(world)};
  }
};

// The chest frame of LabanotationSuite: left along the shoulders, forward normal to the plane of the shoulders and a
// spine point below them, up completing the frame (it leans with the torso). nullopt when degenerate.
std::optional<BodyFrame> chest_frame(const Eigen::Vector3f& shoulder_left, const Eigen::Vector3f& shoulder_right,
                                     const Eigen::Vector3f& spine);

// The pelvis frame: up is world +Y, left is the hip line made horizontal (the body's heading, motion/body_frame.h);
// it turns with the pelvis, never tilts. nullopt edge-on.
std::optional<BodyFrame> pelvis_frame(const Eigen::Vector3f& hip_left, const Eigen::Vector3f& hip_right);
// The pelvis frame of a heading.
BodyFrame pelvis_frame(const BodyHeading& heading);

// Spherical angles of a body-frame vector (x forward, y left, z up): zenith from up in [0, pi], azimuth from forward
// towards the left in (-pi, pi] (atan2: no wrap error at +/-pi, and x < 0, y = 0 is backward).
struct SphericalAngles {
  float zenith_rad = 0;
  float azimuth_rad = 0;
};
std::optional<SphericalAngles> spherical_angles(const Eigen::Vector3f& body_vector);

struct DirectionSign {
  Direction direction = Direction::Place;
  Level level = Level::Middle;
  bool operator==(const DirectionSign&) const = default;
};

// Azimuth into eight 45-degree sectors centred on forward; zenith: place high below 22.5 degrees, high below 67.5,
// middle below 112.5, low below 157.5, place low beyond (LabanotationSuite's boundaries).
DirectionSign quantize(const SphericalAngles& angles);
// The sign of a world-space segment vector seen in `frame`; nullopt for a zero vector.
std::optional<DirectionSign> quantize(const BodyFrame& frame, const Eigen::Vector3f& world_vector);

}  // namespace mw

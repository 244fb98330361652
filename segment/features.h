// Skeleton-independent signals for segmentation: pose features in the root's heading frame and a kinetic-energy
// curve, both in body heights so that performers of different size and skeletons of different naming compare.
#pragma once

#include <vector>

#include "motion/joint_roles.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

struct BodySignals {
  double frame_rate = 0.0;
  int frame_count = 0;
  int feature_count = 0;  // values per frame in pose_features
  // The body size every length is divided by: rest_body_lengths' body_m (root to head plus hip to ankle, along the
  // rest bones), or Skeleton::rest_height where those chains are not mapped. "Heights" below are this length.
  double height_m = 0.0;
  // The roles whose positions make up the features, in order: x (left), y (up), z (forward) of each relative to
  // the root, in the root's heading frame, in heights; the last feature is the root's height above the world
  // origin, in heights.
  std::vector<JointRole> roles;
  std::vector<float> pose_features;  // [frames x feature_count]
  // Per frame, the mean over the roles and the root of the squared world-frame speed, (heights / s)^2, robust to
  // a single bad frame (see body_signals).
  std::vector<float> energy;
  // Per frame, where the body is on the floor and which way it faces: the root's x and z (world, in heights), then
  // the heading's left vector's x and z (unit, horizontal). The partition method reads its travel and turning.
  std::vector<float> root_track;  // [frames x kRootTrackValues]
  static constexpr int kRootTrackValues = 4;

  const float* features(int frame) const { return pose_features.data() + static_cast<size_t>(frame) * feature_count; }
};

// Roles the features need: the root, both hips (they give the heading), the head, both wrists and both ankles.
// Shoulders, elbows, knees and toes are used when the skeleton has them.
Result<BodySignals> body_signals(const Skeleton& skeleton, const Motion& motion);

}  // namespace mw

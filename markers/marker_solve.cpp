#include "markers/marker_solve.h"

#include <Eigen/Geometry>

#include "motion/kinematics.h"

namespace mw {

MarkerCapture place_markers(const Skeleton& skeleton, const Motion& motion, const MarkerSet& set) {
  MarkerCapture capture;
  const int markers = static_cast<int>(set.markers.size());
  for (const MarkerDefinition& marker : set.markers) {
    capture.marker_names.push_back(marker.name);
    capture.descriptions.emplace_back();
  }
  capture.frame_rate = motion.frame_rate;
  capture.frame_count = motion.frame_count;
  capture.source_up_axis = "Y";
  capture.positions.assign(static_cast<size_t>(motion.frame_count) * markers * 3, 0.0f);
  capture.samples.assign(static_cast<size_t>(motion.frame_count) * markers, MarkerSample::Measured);
  std::vector<float> positions;
  std::vector<float> rotations;
  compute_global_pose(skeleton, motion, positions, &rotations);
  const int joints = skeleton.joint_count();
  for (int frame = 0; frame < motion.frame_count; ++frame) {
    for (int m = 0; m < markers; ++m) {
      const int joint = set.markers[m].segment;
      const size_t slot = static_cast<size_t>(frame) * joints + joint;
      const Eigen::Map<const Eigen::Vector3f> origin(&positions[3 * slot]);
      const Eigen::Map<const Eigen::Quaternionf> rotation(&rotations[4 * slot]);
      Eigen::Map<Eigen::Vector3f>(capture.position(frame, m)) = origin + rotation * set.markers[m].offset;
    }
  }
  return capture;
}

}  // namespace mw

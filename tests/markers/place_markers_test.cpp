// Virtual markers: where a set's markers are on a moving standard skeleton.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "body/standard_skeleton.h"
#include "markers/marker_solve.h"

namespace mw {
namespace {

MarkerSet two_marker_set() {
  MarkerSet set;
  set.name = "test";
  set.markers.push_back({"LKNE", {}, index_of(StandardJoint::LeftLeg), Eigen::Vector3f(0.05f, 0.0f, 0.0f)});
  set.markers.push_back({"STRN", {}, index_of(StandardJoint::Spine1), Eigen::Vector3f(0.0f, 0.0f, 0.1f)});
  return set;
}

TEST(PlaceMarkers, AtRestAMarkerIsItsJointPlusItsOffset) {
  const Skeleton& skeleton = standard_skeleton();
  Motion motion;
  motion.frame_rate = 100.0;
  motion.allocate(1, skeleton.joint_count());
  motion.root_position(0) = standard_rest_positions()[0];  // the root track places the hips, as at rest
  const MarkerCapture capture = place_markers(skeleton, motion, two_marker_set());
  ASSERT_EQ(capture.marker_count(), 2);
  ASSERT_EQ(capture.frame_count, 1);
  const Eigen::Vector3f knee = standard_rest_positions()[index_of(StandardJoint::LeftLeg)];
  EXPECT_NEAR(capture.position(0, 0)[0], knee.x() + 0.05f, 1e-5f);
  EXPECT_NEAR(capture.position(0, 0)[1], knee.y(), 1e-5f);
  EXPECT_EQ(capture.sample(0, 1), MarkerSample::Measured);
}

TEST(PlaceMarkers, AMarkerTurnsWithItsSegment) {
  const Skeleton& skeleton = standard_skeleton();
  Motion motion;
  motion.frame_rate = 100.0;
  motion.allocate(2, skeleton.joint_count());
  motion.root_position(0) = motion.root_position(1) = standard_rest_positions()[0];
  // Frame 1: the whole body a quarter turn to its left about +Y: the sternum marker's +Z offset goes to +X.
  motion.local_rotation(1, 0) =
      Eigen::Quaternionf(Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitY()));
  const MarkerCapture capture = place_markers(skeleton, motion, two_marker_set());
  const Eigen::Vector3f chest = standard_rest_positions()[index_of(StandardJoint::Spine1)];
  const Eigen::Vector3f hips = standard_rest_positions()[0];
  const Eigen::Vector3f turned = hips + Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitY()) *
                                            (chest - hips + Eigen::Vector3f(0.0f, 0.0f, 0.1f));
  EXPECT_NEAR(capture.position(1, 1)[0], turned.x(), 1e-5f);
  EXPECT_NEAR(capture.position(1, 1)[2], turned.z(), 1e-5f);
  EXPECT_GT(capture.position(1, 1)[0] - capture.position(0, 1)[0], 0.05f);
}

}  // namespace
}  // namespace mw

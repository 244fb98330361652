// Pose features and the energy curve: the same movement gives the same signals whatever the performer's size,
// facing and place, and a skeleton without the needed joints is an error.
#include <gtest/gtest.h>

#include "segment/features.h"
#include "synthetic_motion.h"

namespace mw {
namespace {

using namespace mw::synthetic;

std::vector<Piece> routine() { return {{arm_circles(1.5), 1.5}, {squats(), 2.0}, {side_bends(), 1.5}}; }

TEST(SegmentFeatures, AreInTheHeadingFrameAndInBodyHeights) {
  const Skeleton skeleton = humanoid();
  auto base = body_signals(skeleton, join(routine(), 60.0));
  ASSERT_TRUE(base.ok()) << base.error().message;
  EXPECT_EQ(base->frame_count, 300);
  EXPECT_EQ(base->feature_count, 3 * 13 + 1);  // every feature role present, plus the root height
  // The body size along the rest bones: root to head 0.60 m plus hip to ankle 0.84 m (the rest pose stands 1.69 m).
  EXPECT_NEAR(base->height_m, 1.44, 0.01);

  // Turned by 2 rad, moved 3 m away and 1.3 times as tall: the features and the energy are unchanged.
  const Skeleton tall = humanoid(1.3f);
  auto moved = body_signals(tall, join(routine(), 60.0, nullptr, 0.0, 2.0, Eigen::Vector3f(3, 0, -1), 1.3f));
  ASSERT_TRUE(moved.ok()) << moved.error().message;
  ASSERT_EQ(moved->pose_features.size(), base->pose_features.size());
  for (size_t i = 0; i < base->pose_features.size(); ++i) {
    ASSERT_NEAR(moved->pose_features[i], base->pose_features[i], 1e-4) << "feature value " << i;
  }
  for (int f = 0; f < base->frame_count; ++f) {
    ASSERT_NEAR(moved->energy[f], base->energy[f], 1e-3 * (1 + base->energy[f])) << "frame " << f;
  }
}

TEST(SegmentFeatures, EnergyIsZeroWhenStillAndIgnoresOneBadFrame) {
  const Skeleton skeleton = humanoid();
  Motion motion = join({{stand(), 2.0}}, 60.0);
  auto still = body_signals(skeleton, motion);
  ASSERT_TRUE(still.ok());
  for (float e : still->energy) EXPECT_EQ(e, 0.0f);
  // A T-pose on frame 0 (as the CMU BVH conversions prepend) and a glitch on frame 60.
  motion.local_rotation(0, LeftArm) = about(Eigen::Vector3f::UnitZ(), 1.57);
  motion.local_rotation(0, RightArm) = about(Eigen::Vector3f::UnitZ(), -1.57);
  motion.local_rotation(60, LeftArm) = about(Eigen::Vector3f::UnitX(), 1.0);
  auto glitched = body_signals(skeleton, motion);
  ASSERT_TRUE(glitched.ok());
  for (float e : glitched->energy) EXPECT_EQ(e, 0.0f);
}

TEST(SegmentFeatures, NeedTheRoleJoints) {
  Skeleton skeleton = humanoid();
  skeleton.joints.resize(LeftUpLeg);  // no legs
  Motion motion;
  motion.frame_rate = 60;
  motion.allocate(10, skeleton.joint_count());
  auto signals = body_signals(skeleton, motion);
  ASSERT_FALSE(signals.ok());
  EXPECT_NE(signals.error().message.find("left_ankle"), std::string::npos) << signals.error().message;

  Motion mismatched;
  mismatched.frame_rate = 60;
  mismatched.allocate(10, 3);
  EXPECT_FALSE(body_signals(humanoid(), mismatched).ok());
}

}  // namespace
}  // namespace mw

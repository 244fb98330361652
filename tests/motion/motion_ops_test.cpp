#include "motion/motion_ops.h"

#include <gtest/gtest.h>

namespace mw {
namespace {

// One joint turning about Y at a constant 90 degrees per second, moving 1 m/s along X, at 10 fps for 1 s.
Motion make_turning_motion() {
  Motion motion;
  motion.frame_rate = 10;
  motion.allocate(11, 1);
  for (int f = 0; f < 11; ++f) {
    const float t = f / 10.0f;
    motion.root_position(f) = Eigen::Vector3f(t, 0, 0);
    motion.local_rotation(f, 0) = Eigen::AngleAxisf(float(M_PI / 2) * t, Eigen::Vector3f::UnitY());
  }
  return motion;
}

TEST(MotionOps, ResampleSlerpsRotationsAndLerpsPositions) {
  const Motion motion = make_turning_motion();
  auto resampled = resample(motion, 25);
  ASSERT_TRUE(resampled.ok());
  EXPECT_EQ(resampled->frame_count, 26);  // 0 .. 1 s at 25 fps
  EXPECT_DOUBLE_EQ(resampled->frame_rate, 25);
  for (int f = 0; f < resampled->frame_count; ++f) {
    const float t = f / 25.0f;
    EXPECT_NEAR(resampled->root_position(f).x(), t, 1e-5f);
    const Eigen::Quaternionf expected(Eigen::AngleAxisf(float(M_PI / 2) * t, Eigen::Vector3f::UnitY()));
    EXPECT_NEAR(std::abs(resampled->local_rotation(f, 0).dot(expected)), 1.0f, 1e-5f) << "frame " << f;
  }
}

TEST(MotionOps, ResampleRejectsBadRates) {
  const Motion motion = make_turning_motion();
  EXPECT_FALSE(resample(motion, 0).ok());
  EXPECT_FALSE(resample(motion, -3).ok());
  EXPECT_FALSE(resample(Motion{}, 30).ok());
}

TEST(MotionOps, CutKeepsTheHalfOpenRange) {
  const Motion motion = make_turning_motion();
  auto part = extract_frames(motion, 3, 7);
  ASSERT_TRUE(part.ok());
  EXPECT_EQ(part->frame_count, 4);
  EXPECT_NEAR(part->root_position(0).x(), 0.3f, 1e-6f);
  EXPECT_NEAR(part->root_position(3).x(), 0.6f, 1e-6f);
  EXPECT_FALSE(extract_frames(motion, 5, 5).ok());
  EXPECT_FALSE(extract_frames(motion, -1, 4).ok());
  EXPECT_FALSE(extract_frames(motion, 0, 12).ok());
}

}  // namespace
}  // namespace mw

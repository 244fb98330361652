#include <gtest/gtest.h>

#include "common/test_data.h"
#include "motion/bvh.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

// Largest distance between the same joint (matched by name) in two motions, over all frames.
double max_position_difference(const ParsedMotion& a, const ParsedMotion& b) {
  EXPECT_EQ(a.motion.frame_count, b.motion.frame_count);
  EXPECT_EQ(a.skeleton.joint_count(), b.skeleton.joint_count());
  const auto pa = global_positions(a.skeleton, a.motion);
  const auto pb = global_positions(b.skeleton, b.motion);
  double worst = 0;
  const int joints = a.skeleton.joint_count();
  for (int j = 0; j < joints; ++j) {
    const int k = b.skeleton.find_joint(a.skeleton.joints[j].name);
    EXPECT_GE(k, 0) << a.skeleton.joints[j].name;
    if (k < 0) return 1e9;
    for (int f = 0; f < a.motion.frame_count; ++f) {
      const Eigen::Map<const Eigen::Vector3f> x(&pa[3 * (f * joints + j)]);
      const Eigen::Map<const Eigen::Vector3f> y(&pb[3 * (f * joints + k)]);
      worst = std::max(worst, double((x - y).norm()));
    }
  }
  return worst;
}

class BvhRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(BvhRoundTrip, ReadWriteReadKeepsGlobalPositionsWithin1e4Metres) {
  auto first = read_skeleton_motion(testing::data_path(GetParam()));
  ASSERT_TRUE(first.ok()) << first.error().message;
  const std::string written = write_bvh(first->skeleton, first->motion);
  auto second = read_bvh(written, "written.bvh");
  ASSERT_TRUE(second.ok()) << second.error().message;
  EXPECT_DOUBLE_EQ(second->skeleton.unit_scale, first->skeleton.unit_scale);
  EXPECT_NEAR(second->motion.frame_rate, first->motion.frame_rate, 1e-6);
  EXPECT_LT(max_position_difference(*first, *second), 1e-4);
  // In metres too.
  auto metres = read_bvh(write_bvh(first->skeleton, first->motion, {.source_units = false}), "m.bvh",
                         ReadOptions{LengthUnit::Metre});
  ASSERT_TRUE(metres.ok());
  EXPECT_LT(max_position_difference(*first, *metres), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Data, BvhRoundTrip,
                         ::testing::Values("bvh/cmu05/005_11.bvh", "bvh/cmu131/131_03.bvh", "bvh/wspr/walk.bvh",
                                           "amc/cmu86/86_01.amc", "amc/hdm05/HDM_bk_walk.amc"),
                         [](const auto& param_info) {
                           return "f" + std::filesystem::path(param_info.param).stem().string();
                         });

TEST(BvhWriter, WritesEveryJointsOrderAndAnimatedTranslations) {
  Skeleton skeleton;
  skeleton.unit_scale = 1.0;
  skeleton.joints.resize(3);
  skeleton.joints[0].name = "root";
  skeleton.joints[1] = Joint{"a", 0, {0, 0.5f, 0}, {}, EulerOrder::YXZ, std::nullopt};
  skeleton.joints[2] = Joint{"b", 1, {0, 0.5f, 0}, {}, EulerOrder::XZY, Eigen::Vector3f(0, 0.1f, 0)};
  Motion motion;
  motion.frame_rate = 50;
  motion.allocate(3, 3, {2});
  for (int f = 0; f < 3; ++f) {
    motion.root_position(f) = Eigen::Vector3f(0.1f * f, 1.0f, 0);
    motion.local_rotation(f, 1) = Eigen::AngleAxisf(0.3f * f, Eigen::Vector3f(1, 2, 3).normalized());
    motion.joint_translation(f, 0) = Eigen::Vector3f(0, 0.5f + 0.1f * f, 0);
  }
  const std::string text = write_bvh(skeleton, motion);
  EXPECT_NE(text.find("CHANNELS 3 Yrotation Xrotation Zrotation"), std::string::npos);
  EXPECT_NE(text.find("CHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation"), std::string::npos);
  EXPECT_NE(text.find("End Site"), std::string::npos);
  auto back = read_bvh(text, "w.bvh", ReadOptions{LengthUnit::Metre});
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->motion.translated_joints, std::vector<int>{2});
  ParsedMotion original{skeleton, motion, ""};
  EXPECT_LT(max_position_difference(original, *back), 1e-5);
}

}  // namespace
}  // namespace mw

// Pose features of real takes: what they hold, and what they do not depend on (facing, place, frame rate, side).
#include "index/pose_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "index/index_test_support.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using mw::testing::parsed_mirrored;
using mw::testing::parsed_resampled;
using mw::testing::parsed_turned;
using mw::testing::read_data_motion;

float max_difference(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float worst = 0.0f;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

TEST(PoseFeatures, LayoutHasPointsRootHeightAndVelocities) {
  PoseFeatureOptions options;
  EXPECT_EQ(pose_feature_count(options), 55);
  const auto names = pose_feature_names(options);
  ASSERT_EQ(names.size(), 55u);
  EXPECT_EQ(names[0], "left_wrist.x");
  EXPECT_EQ(names[27], "root.y");
  EXPECT_EQ(names[28], "left_wrist.vx");
  const auto groups = pose_feature_groups(options);
  EXPECT_EQ(std::count(groups.begin(), groups.end(), PoseFeatureGroup::Velocities), 27);
  options.velocities = false;
  EXPECT_EQ(pose_feature_count(options), 28);
}

TEST(PoseFeatures, ComputedForEverySampleRig) {
  for (const char* file : {"bvh/cmu05/005_02.bvh", "bvh/cmu131/131_03.bvh", "bvh/wspr/walk.bvh", "amc/cmu86/86_01.amc",
                           "amc/hdm05/HDM_bk_walk.amc"}) {
    const ParsedMotion parsed = read_data_motion(file);
    auto features = pose_features_compute(parsed.skeleton, parsed.motion, {});
    ASSERT_TRUE(features.ok()) << file << ": " << features.error().message;
    EXPECT_EQ(features->size(), static_cast<size_t>(parsed.motion.frame_count) * 55) << file;
    // Scaled by the body: a standing performer's head is about one body length up (0.7 to 1.3 of it).
    const float head_height = (*features)[3 * 4 + 1];
    EXPECT_GT(head_height, 0.5f) << file;
    EXPECT_LT(head_height, 1.3f) << file;
  }
}

TEST(PoseFeatures, BodyLengthMakesHalfScaleSkeletonsComparable) {
  // HDM05's bk skeleton is written at half scale: its body length is half, its features the same size.
  const ParsedMotion bk = read_data_motion("amc/hdm05/HDM_bk_walk.amc");
  const ParsedMotion cmu = read_data_motion("amc/cmu86/86_01.amc");
  const double bk_length = pose_feature_body_length_m(bk.skeleton, map_joint_roles(bk.skeleton));
  const double cmu_length = pose_feature_body_length_m(cmu.skeleton, map_joint_roles(cmu.skeleton));
  EXPECT_GT(bk_length, 0.3);
  EXPECT_LT(bk_length, 0.9);
  EXPECT_GT(cmu_length, 1.1);
  auto bk_features = pose_features_compute(bk.skeleton, bk.motion, {});
  auto cmu_features = pose_features_compute(cmu.skeleton, cmu.motion, {});
  ASSERT_TRUE(bk_features.ok() && cmu_features.ok());
  EXPECT_NEAR((*bk_features)[13], (*cmu_features)[13], 0.2f);  // head height, in body lengths
}

TEST(PoseFeatures, IndependentOfHeadingAndPlace) {
  const ParsedMotion parsed = read_data_motion("bvh/cmu05/005_06.bvh");
  auto original = pose_features_compute(parsed.skeleton, parsed.motion, {});
  const ParsedMotion turned = parsed_turned(parsed, 2.1f, Eigen::Vector3f(3.0f, 0.0f, -1.5f));
  auto moved = pose_features_compute(turned.skeleton, turned.motion, {});
  ASSERT_TRUE(original.ok() && moved.ok());
  EXPECT_LT(max_difference(*original, *moved), 1e-4f);
}

TEST(PoseFeatures, MirroredMotionHasMirroredFeatures) {
  const ParsedMotion parsed = read_data_motion("bvh/cmu05/005_02.bvh");
  const ParsedMotion mirrored = parsed_mirrored(parsed);
  EXPECT_EQ(map_joint_roles(mirrored.skeleton)[JointRole::LeftWrist],
            map_joint_roles(parsed.skeleton)[JointRole::RightWrist]);
  auto original = pose_features_compute(parsed.skeleton, parsed.motion, {});
  auto of_mirror = pose_features_compute(mirrored.skeleton, mirrored.motion, {});
  ASSERT_TRUE(original.ok() && of_mirror.ok()) << (of_mirror.ok() ? "" : of_mirror.error().message);
  std::vector<float> expected = *original;
  pose_features_mirror(expected, {});
  EXPECT_LT(max_difference(expected, *of_mirror), 1e-4f);
  // And the mirror is not the identity: a dance is not symmetric.
  EXPECT_GT(max_difference(*original, *of_mirror), 0.1f);
  // Mirroring twice gives the original back.
  pose_features_mirror(expected, {});
  EXPECT_LT(max_difference(expected, *original), 1e-6f);
}

TEST(PoseFeatures, MirroredPositionsAndRolesGiveTheSameAsMirroredFeatures) {
  const ParsedMotion parsed = read_data_motion("bvh/cmu131/131_03.bvh");
  const JointRoleMap roles = map_joint_roles(parsed.skeleton);
  const double length = pose_feature_body_length_m(parsed.skeleton, roles);
  std::vector<float> positions = global_positions(parsed.skeleton, parsed.motion);
  auto original = pose_features_from_positions(positions, parsed.skeleton.joint_count(), parsed.motion.frame_rate,
                                               roles, length, {});
  for (size_t i = 0; i < positions.size(); i += 3) positions[i] = -positions[i];
  auto mirrored = pose_features_from_positions(positions, parsed.skeleton.joint_count(), parsed.motion.frame_rate,
                                               joint_roles_mirrored(roles), length, {});
  ASSERT_TRUE(original.ok() && mirrored.ok());
  pose_features_mirror(*original, {});
  EXPECT_LT(max_difference(*original, *mirrored), 1e-4f);
}

TEST(PoseFeatures, VelocitiesAreInSecondsSoResamplingKeepsThem) {
  const ParsedMotion parsed = read_data_motion("amc/cmu86/86_01.amc");  // 120 fps
  const ParsedMotion slower = parsed_resampled(parsed, 60.0);
  auto at_120 = pose_features_compute(parsed.skeleton, parsed.motion, {});
  auto at_60 = pose_features_compute(slower.skeleton, slower.motion, {});
  ASSERT_TRUE(at_120.ok() && at_60.ok());
  // Frame 2f at 120 fps is frame f at 60 fps: same positions, velocities over the same 0.1 s window.
  float worst_position = 0.0f, worst_velocity = 0.0f, typical_velocity = 0.0f;
  const int columns = 55;
  for (int f = 10; f < slower.motion.frame_count - 10; ++f) {
    for (int c = 0; c < columns; ++c) {
      const float a = (*at_120)[static_cast<size_t>(2 * f) * columns + c];
      const float b = (*at_60)[static_cast<size_t>(f) * columns + c];
      if (c < 28) worst_position = std::max(worst_position, std::abs(a - b));
      if (c >= 28) {
        worst_velocity = std::max(worst_velocity, std::abs(a - b));
        typical_velocity = std::max(typical_velocity, std::abs(a));
      }
    }
  }
  EXPECT_LT(worst_position, 1e-4f);
  EXPECT_LT(worst_velocity, 0.05f * typical_velocity);
}

TEST(PoseFeatures, UnmappableSkeletonNamesTheMissingRoles) {
  ParsedMotion parsed = read_data_motion("bvh/cmu131/131_03.bvh");
  for (size_t j = 0; j < parsed.skeleton.joints.size(); ++j) parsed.skeleton.joints[j].name = "J" + std::to_string(j);
  auto features = pose_features_compute(parsed.skeleton, parsed.motion, {});
  ASSERT_FALSE(features.ok());
  EXPECT_NE(features.error().message.find("no joint for"), std::string::npos) << features.error().message;
  EXPECT_NE(features.error().message.find("left_wrist"), std::string::npos) << features.error().message;
}

TEST(PoseFeatures, RejectsBadInputWithAMessage) {
  JointRoleMap roles;
  auto none = pose_features_from_positions({}, 3, 60.0, roles, 1.0, {});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("root"), std::string::npos);
}

}  // namespace
}  // namespace mw

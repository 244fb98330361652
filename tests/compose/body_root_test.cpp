// The body's root (motion/body_root.h) on rigs whose motion is carried by a translated child of a static root:
// Bandai Namco takes from the shared data (read from there, never copied; skipped when absent). Composition,
// heading and alignment must move the body, not the static `joint_Root`.
#include "motion/body_root.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "compose/composition.h"
#include "compose/seam_quality.h"
#include "compose_test_support.h"
#include "index/pose_features.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"
#include "segment/features.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using mw::testing::load_sample;

fs::path bandai_folder() {
  return fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data/bvh/bandai-dataset1";
}

std::optional<ParsedMotion> load_bandai(const std::string& name) {
  const fs::path path = bandai_folder() / name;
  if (!fs::exists(path)) return std::nullopt;
  auto parsed = read_motion_file(path);
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  if (!parsed) return std::nullopt;
  return std::move(*parsed);
}

Eigen::Vector3f global_position(const std::vector<float>& positions, int joints, int frame, int joint) {
  return Eigen::Map<const Eigen::Vector3f>(&positions[(size_t(frame) * joints + joint) * 3]);
}

// The body root's forward axis points where the body walks: heading against the direction of travel.
double heading_error_rad(const ParsedMotion& take) {
  const BodyRoot root = find_body_root(take.skeleton);
  const Motion& m = take.motion;
  const Eigen::Vector3f travel =
      body_root_transform(root, m, m.frame_count - 1).position - body_root_transform(root, m, 0).position;
  const Eigen::Vector3f facing = body_root_transform(root, m, m.frame_count / 2).rotation * root.forward_local;
  return std::abs(wrap_heading_rad(std::atan2(facing.x(), facing.z()) - std::atan2(travel.x(), travel.z())));
}

TEST(BodyRoot, IsTheHipsWithTheStaticRootFoldedIn) {
  const auto take = load_bandai("dataset-1_walk_normal_001.bvh");
  if (!take) GTEST_SKIP() << "shared Bandai Namco takes not present at " << bandai_folder();
  const Skeleton& skeleton = take->skeleton;
  const BodyRoot root = find_body_root(skeleton);
  ASSERT_EQ(skeleton.joints[0].name, "joint_Root");
  EXPECT_EQ(skeleton.joints[root.joint].name, "Hips");
  EXPECT_EQ(root.chain, (std::vector<int>{0, root.joint}));
  EXPECT_EQ(body_root_joint(skeleton), root.joint);
  const std::vector<float> positions = global_positions(skeleton, take->motion);
  for (int f = 0; f < take->motion.frame_count; f += 17) {
    const RootTransform transform = body_root_transform(root, take->motion, f);
    EXPECT_LT((transform.position - global_position(positions, skeleton.joint_count(), f, root.joint)).norm(), 1e-4);
  }
  // Bandai's bones run along x: the hips' frame is not the world's, yet the heading follows the walk.
  EXPECT_LT(heading_error_rad(*take), 0.35);
  // The same definition on a rig whose joint 0 is the hips.
  const ParsedMotion walk = load_sample("bvh/wspr/walk.bvh");
  EXPECT_EQ(find_body_root(walk.skeleton).chain, std::vector<int>{0});
  EXPECT_LT(heading_error_rad(walk), 0.35);
}

TEST(BodyRoot, SettingTheTransformMovesTheHipsNotTheStaticRoot) {
  const auto take = load_bandai("dataset-1_walk_normal_001.bvh");
  if (!take) GTEST_SKIP() << "shared Bandai Namco takes not present";
  const BodyRoot root = find_body_root(take->skeleton);
  Motion motion = take->motion;
  const RootTransform wanted{Eigen::Quaternionf(Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitY())) *
                                 body_root_transform(root, motion, 10).rotation,
                             Eigen::Vector3f(1.0f, 0.9f, -2.0f)};
  const Eigen::Vector3f static_root(motion.root_position(10));
  set_body_root_transform(root, motion, 10, wanted);
  const RootTransform got = body_root_transform(root, motion, 10);
  EXPECT_LT((got.position - wanted.position).norm(), 1e-5);
  EXPECT_GT(std::abs(got.rotation.dot(wanted.rotation)), 1.0f - 1e-6f);
  EXPECT_EQ(Eigen::Vector3f(motion.root_position(10)), static_root);
}

TEST(BodyRoot, PoseFeaturesAndSegmentationReadTheHipsNotTheStaticRoot) {
  const auto take = load_bandai("dataset-1_walk_normal_001.bvh");
  if (!take) GTEST_SKIP() << "shared Bandai Namco takes not present";
  const Skeleton& skeleton = take->skeleton;
  const BodyRoot root = find_body_root(skeleton);
  // The segmenter's last feature is the root's height in body heights; the pose index's the same in body lengths.
  auto signals = body_signals(skeleton, take->motion);
  ASSERT_TRUE(signals.ok()) << signals.error().message;
  PoseFeatureOptions options;
  auto features = pose_features_compute(skeleton, take->motion, options);
  ASSERT_TRUE(features.ok()) << features.error().message;
  const int columns = pose_feature_count(options);
  const double body_length = pose_feature_body_length_m(skeleton, map_joint_roles(skeleton));
  for (int f = 0; f < take->motion.frame_count; f += 29) {
    const double hips_height = body_root_transform(root, take->motion, f).position.y();
    EXPECT_GT(hips_height, 0.5);  // joint_Root is at 0
    EXPECT_NEAR(signals->features(f)[signals->feature_count - 1], hips_height / signals->height_m, 1e-4);
    EXPECT_NEAR((*features)[size_t(f) * columns + 3 * kPoseFeaturePointCount], hips_height / body_length, 1e-4);
  }
}

TEST(BodyRoot, TwoBandaiWalksComposeWithoutAJump) {
  const auto first = load_bandai("dataset-1_walk_normal_001.bvh");
  const auto second = load_bandai("dataset-1_walk_normal_002.bvh");
  if (!first || !second) GTEST_SKIP() << "shared Bandai Namco takes not present";
  const SourceClip a{"walk_001", first->skeleton, first->motion, std::nullopt};
  const SourceClip b{"walk_002", second->skeleton, second->motion, std::nullopt};
  for (auto policy :
       {InterpolationPolicy::AddFrameMix, InterpolationPolicy::FrontFrameMix, InterpolationPolicy::BackFrameMix}) {
    JoinSettings settings;  // the defaults: best join, the default blend
    settings.policy = policy;
    auto composition = compose_clips(a, b, settings);
    ASSERT_TRUE(composition.ok()) << composition.error().message;
    const JoinReport& join = composition->joins.front();
    const SeamQuality seam =
        measure_seam_quality(composition->skeleton, composition->motion, join.layout, a.motion, b.motion);
    // The issue measured 21 m/s, 90x the sources' jumps, when the static root was aligned instead of the body.
    EXPECT_LT(seam.velocity_jump_ratio, 2.0) << policy_name(policy) << ": jump " << seam.velocity_jump_m_s
                                             << " m/s, sources' p95 " << seam.source_velocity_jump_m_s;
    EXPECT_LT(seam.root_spin_rad, 0.01) << policy_name(policy);
    // The alignment moved the body: B's hips continue from A's (within one transition of walking).
    const BodyRoot root = find_body_root(a.skeleton);
    const Eigen::Vector3f before = body_root_transform(root, composition->motion, join.layout.a_pose_frame).position;
    const Eigen::Vector3f after =
        body_root_transform(root, composition->motion, join.layout.transition_end_frame).position;
    EXPECT_LT((after - before).norm(), 2.0 * (join.layout.transition_frames + 1) / a.motion.frame_rate)
        << "the body root jumps by " << (after - before).norm() << " m";
  }
  // With the paper's linear blend and hold, B's hips land on A's in X-Z exactly.
  JoinSettings linear;
  linear.blend = TransitionBlend::Linear;
  linear.join = JoinMode::End;
  auto composition = compose_clips(a, b, linear);
  ASSERT_TRUE(composition.ok());
  const BodyRoot root = find_body_root(a.skeleton);
  const TransitionLayout& layout = composition->joins.front().layout;
  const Eigen::Vector3f at_a = body_root_transform(root, composition->motion, layout.a_pose_frame).position;
  const Eigen::Vector3f at_b = body_root_transform(root, composition->motion, layout.transition_end_frame).position;
  EXPECT_NEAR(at_a.x(), at_b.x(), 1e-4);
  EXPECT_NEAR(at_a.z(), at_b.z(), 1e-4);
}

}  // namespace
}  // namespace mw

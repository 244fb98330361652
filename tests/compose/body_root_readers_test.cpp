// The modules that read the body's root (motion/body_root.h) on rigs whose motion is carried by a translated child
// of a static root: Bandai Namco takes from the shared data (read from there, never copied; skipped when absent).
// Pose features, segmentation and composition must read and move the body, not the static `joint_Root`.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/test_data.h"
#include "compose/composition.h"
#include "compose/seam_quality.h"
#include "index/pose_features.h"
#include "motion/body_root.h"
#include "motion/joint_roles.h"
#include "segment/features.h"

namespace mw {
namespace {

using mw::testing::read_shared_take;

std::optional<ParsedMotion> load_bandai(const std::string& name) {
  return read_shared_take("bvh/bandai-dataset1/" + name);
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

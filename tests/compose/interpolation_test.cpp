// The three interpolation policies (section 6.4), exactly: frame counts, what each output frame is, the heading
// held through the transition, B's yaw relative to its join, its X-Z travel rotated and moved, its height kept.
#include "compose/interpolation.h"

#include <gtest/gtest.h>

#include "compose_test_support.h"

namespace mw {
namespace {

using mw::testing::angle_difference;
using mw::testing::cut_or_die;
using mw::testing::load_sample;

class Policies : public ::testing::TestWithParam<InterpolationPolicy> {
 protected:
  static void SetUpTestSuite() {
    sample_ = new ParsedMotion(load_sample("bvh/cmu05/005_02.bvh"));
    other_ = new ParsedMotion(load_sample("bvh/cmu05/005_06.bvh"));
  }
  static void TearDownTestSuite() {
    delete sample_;
    delete other_;
  }
  static ParsedMotion* sample_;
  static ParsedMotion* other_;
};
ParsedMotion* Policies::sample_ = nullptr;
ParsedMotion* Policies::other_ = nullptr;

bool same_rotation(const Eigen::Quaternionf& p, const Eigen::Quaternionf& q, float tolerance = 1e-5f) {
  return std::abs(std::abs(p.dot(q)) - 1.0f) < tolerance;
}

TEST_P(Policies, FrameCountsAndSourcesOfEveryFrame) {
  const Motion& a = sample_->motion;
  const Motion& b = other_->motion;
  const JoinFrames join{400, 30};
  const int h = 12, n = join.a_frame + 1, m = b.frame_count - join.b_frame;
  auto composed = compose_motions(a, b, join, {GetParam(), h, RootMotion::Hold, TransitionBlend::Linear});
  ASSERT_TRUE(composed.ok()) << composed.error().message;
  const TransitionLayout& layout = composed->layout;
  const Motion& out = composed->motion;
  switch (GetParam()) {
    case InterpolationPolicy::AddFrameMix:  // n + h + m
      EXPECT_EQ(out.frame_count, n + h + m);
      EXPECT_EQ(layout.a_pose_frame, n - 1);
      EXPECT_EQ(layout.b_pose_frame, join.b_frame);
      break;
    case InterpolationPolicy::FrontFrameMix:  // A to n-1-h, h frames, all of B
      EXPECT_EQ(out.frame_count, n + m);
      EXPECT_EQ(layout.a_pose_frame, n - 1 - h);
      EXPECT_EQ(layout.b_pose_frame, join.b_frame);
      break;
    case InterpolationPolicy::BackFrameMix:  // all of A, h frames to B's frame h, B from frame h
      EXPECT_EQ(out.frame_count, n + m);
      EXPECT_EQ(layout.a_pose_frame, n - 1);
      EXPECT_EQ(layout.b_pose_frame, join.b_frame + h);
      break;
  }
  EXPECT_EQ(layout.transition_begin_frame, layout.a_pose_frame + 1);
  EXPECT_EQ(layout.transition_end_frame - layout.transition_begin_frame, h);
  EXPECT_EQ(layout.output_frames, out.frame_count);
  // A's frames are A's, untouched.
  for (int f = 0; f < layout.transition_begin_frame; f += 23) {
    EXPECT_EQ(Eigen::Vector3f(out.root_position(f)), Eigen::Vector3f(a.root_position(f)));
    for (int j = 0; j < a.joint_count; j += 7)
      EXPECT_TRUE(same_rotation(out.local_rotation(f, j), a.local_rotation(f, j)));
  }
  // B's frames keep their joints' local rotations (only the root is turned).
  for (int f = layout.transition_end_frame; f < out.frame_count; f += 19) {
    const int fb = layout.b_pose_frame + (f - layout.transition_end_frame);
    for (int j = 1; j < b.joint_count; j += 7)
      EXPECT_TRUE(same_rotation(out.local_rotation(f, j), b.local_rotation(fb, j)));
  }
  // The interpolated frames slerp every joint between the end poses at t = k / (h + 1).
  for (int k = 1; k <= h; ++k) {
    const int f = layout.transition_begin_frame + k - 1;
    const float t = float(k) / float(h + 1);
    for (int j = 1; j < a.joint_count; j += 5) {
      const Eigen::Quaternionf expected = Eigen::Quaternionf(a.local_rotation(layout.a_pose_frame, j))
                                              .slerp(t, Eigen::Quaternionf(b.local_rotation(layout.b_pose_frame, j)));
      EXPECT_TRUE(same_rotation(out.local_rotation(f, j), expected, 1e-4f)) << "frame " << f << " joint " << j;
    }
  }
}

TEST_P(Policies, HeadingHeldThroughTheTransitionAndBContinuesFromIt) {
  const Motion& a = sample_->motion;
  const Motion& b = other_->motion;
  auto composed = compose_motions(a, b, {450, 60}, {GetParam(), 15, RootMotion::Hold, TransitionBlend::Linear});
  ASSERT_TRUE(composed.ok()) << composed.error().message;
  const TransitionLayout& layout = composed->layout;
  const Motion& out = composed->motion;
  const double heading_a = rotation_heading_rad(a.local_rotation(layout.a_pose_frame, 0));
  // Constant from A's pose frame through the interpolated frames to B's pose frame (no spin).
  for (int f = layout.transition_begin_frame; f <= layout.transition_end_frame; ++f) {
    EXPECT_LT(angle_difference(rotation_heading_rad(out.local_rotation(f, 0)), heading_a), 1e-5) << "frame " << f;
  }
  const Eigen::Vector3f root_a(a.root_position(layout.a_pose_frame));
  const Eigen::Vector3f root_b0(b.root_position(layout.b_pose_frame));
  const double yaw = composed->b_alignment.yaw_rad;
  const Eigen::Matrix3f turn = heading_rotation(yaw).toRotationMatrix();
  const double heading_b0 = rotation_heading_rad(b.local_rotation(layout.b_pose_frame, 0));
  for (int f = layout.transition_end_frame; f < out.frame_count; f += 11) {
    const int fb = layout.b_pose_frame + (f - layout.transition_end_frame);
    // B's yaw is A's at the join plus B's own change since its join.
    const double expected_heading = heading_a + (rotation_heading_rad(b.local_rotation(fb, 0)) - heading_b0);
    EXPECT_LT(angle_difference(rotation_heading_rad(out.local_rotation(f, 0)), expected_heading), 1e-4)
        << "frame " << f;
    // B's X-Z travel since its join, rotated by the yaw difference, starting from A's root.
    Eigen::Vector3f travel = turn * (Eigen::Vector3f(b.root_position(fb)) - root_b0);
    const Eigen::Vector3f expected = root_a + travel;
    EXPECT_NEAR(out.root_position(f).x(), expected.x(), 1e-4) << "frame " << f;
    EXPECT_NEAR(out.root_position(f).z(), expected.z(), 1e-4) << "frame " << f;
    // Height kept.
    EXPECT_FLOAT_EQ(out.root_position(f).y(), b.root_position(fb).y());
  }
  EXPECT_NEAR(yaw, wrap_heading_rad(heading_a - heading_b0), 1e-6);
}

TEST_P(Policies, HoldKeepsTheRootOnItsSpotAndCarryMovesItAtTheMeanVelocity) {
  const Motion& a = sample_->motion;
  const Motion& b = other_->motion;
  const int h = 10;
  for (RootMotion root_motion : {RootMotion::Hold, RootMotion::Carry}) {
    auto composed = compose_motions(a, b, {450, 60}, {GetParam(), h, root_motion, TransitionBlend::Linear});
    ASSERT_TRUE(composed.ok());
    const TransitionLayout& layout = composed->layout;
    const Motion& out = composed->motion;
    const Eigen::Vector3f start(out.root_position(layout.transition_begin_frame - 1));
    const Eigen::Vector3f end(out.root_position(layout.transition_end_frame));
    if (root_motion == RootMotion::Hold) {
      EXPECT_NEAR(start.x(), end.x(), 1e-5);
      EXPECT_NEAR(start.z(), end.z(), 1e-5);
    } else {
      Eigen::Vector3f step_a = Eigen::Vector3f(a.root_position(layout.a_pose_frame)) -
                               Eigen::Vector3f(a.root_position(layout.a_pose_frame - 1));
      Eigen::Vector3f step_b =
          heading_rotation(composed->b_alignment.yaw_rad) * (Eigen::Vector3f(b.root_position(layout.b_pose_frame + 1)) -
                                                             Eigen::Vector3f(b.root_position(layout.b_pose_frame)));
      const Eigen::Vector3f travel = 0.5f * (step_a + step_b) * float(h + 1);
      EXPECT_NEAR(end.x() - start.x(), travel.x(), 1e-4);
      EXPECT_NEAR(end.z() - start.z(), travel.z(), 1e-4);
    }
    // Either way the root moves in equal steps through the transition.
    const Eigen::Vector3f step = (end - start) / float(h + 1);
    for (int f = layout.transition_begin_frame; f < layout.transition_end_frame; ++f) {
      EXPECT_LT((Eigen::Vector3f(out.root_position(f)) - Eigen::Vector3f(out.root_position(f - 1)) - step).norm(),
                1e-4);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, Policies,
                         ::testing::Values(InterpolationPolicy::AddFrameMix, InterpolationPolicy::FrontFrameMix,
                                           InterpolationPolicy::BackFrameMix),
                         [](const auto& param_info) { return std::string(policy_name(param_info.param)); });

TEST(PlanTransition, RefusesFramesThePolicyCannotHave) {
  EXPECT_FALSE(plan_transition(10, 10, {5, 0}, InterpolationPolicy::FrontFrameMix, 6).ok());
  EXPECT_TRUE(plan_transition(10, 10, {5, 0}, InterpolationPolicy::FrontFrameMix, 5).ok());
  EXPECT_FALSE(plan_transition(10, 10, {9, 4}, InterpolationPolicy::BackFrameMix, 6).ok());
  EXPECT_TRUE(plan_transition(10, 10, {9, 4}, InterpolationPolicy::BackFrameMix, 5).ok());
  EXPECT_FALSE(plan_transition(10, 10, {10, 0}, InterpolationPolicy::AddFrameMix, 2).ok());
  EXPECT_FALSE(plan_transition(10, 10, {0, 0}, InterpolationPolicy::AddFrameMix, -1).ok());
}

TEST(PlanTransition, ZeroFramesIsAStraightCut) {
  auto layout = plan_transition(100, 50, {99, 0}, InterpolationPolicy::AddFrameMix, 0);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->output_frames, 150);
  EXPECT_EQ(layout->transition_begin_frame, layout->transition_end_frame);
}

TEST(JoinForEndPoses, InvertsThePolicysOffsets) {
  for (auto policy :
       {InterpolationPolicy::AddFrameMix, InterpolationPolicy::FrontFrameMix, InterpolationPolicy::BackFrameMix}) {
    const JoinFrames join = join_for_end_poses(policy, 7, 300, 40);
    auto layout = plan_transition(400, 200, join, policy, 7);
    ASSERT_TRUE(layout.ok());
    EXPECT_EQ(layout->a_pose_frame, 300);
    EXPECT_EQ(layout->b_pose_frame, 40);
  }
}

TEST(ComposeMotions, RefusesMotionsOfDifferentSkeletonsOrRates) {
  const ParsedMotion a = load_sample("bvh/cmu05/005_02.bvh");
  const ParsedMotion walk = load_sample("bvh/wspr/walk.bvh");
  EXPECT_FALSE(compose_motions(a.motion, walk.motion, {10, 0}, {}).ok());
  Motion fast = a.motion;
  fast.frame_rate = 120.0;
  EXPECT_FALSE(compose_motions(a.motion, fast, {10, 0}, {}).ok());
}

}  // namespace
}  // namespace mw

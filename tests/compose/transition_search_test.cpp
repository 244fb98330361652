// Transition-point search: a copy of A shifted in time, turned and moved is found at the matching frames with
// the transform; the coarse-to-fine scan and candidate lists agree with the exhaustive scan.
#include "compose/transition_search.h"

#include <gtest/gtest.h>

#include "compose/composition.h"
#include "compose_test_support.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using mw::testing::angle_difference;
using mw::testing::cut_or_die;
using mw::testing::inverse;
using mw::testing::load_sample;
using mw::testing::transformed;

constexpr int kShiftFrames = 350;

struct ShiftedCopy {
  ParsedMotion source = load_sample("bvh/cmu05/005_02.bvh");
  RootAlignment transform{-2.4, 3.5, -1.25};
  SourceClip a{"a", source.skeleton, cut_or_die(source.motion, 0, 400), std::nullopt};
  SourceClip b{"b", source.skeleton, transformed(cut_or_die(source.motion, kShiftFrames, 562), transform),
               std::nullopt};
};

TEST(FindTransitions, FindsTheMatchingFramesOfAShiftedTurnedMovedCopy) {
  const ShiftedCopy copy;
  JoinSettings settings;  // join best, 1 s window, add policy
  auto best = find_best_join(copy.a, copy.b, settings);
  ASSERT_TRUE(best.ok()) << best.error().message;
  EXPECT_NEAR(best->end_poses.a_frame - best->end_poses.b_frame, kShiftFrames, 1);
  EXPECT_LT(best->end_poses.distance_m2, 1e-6);
  const RootAlignment expected = inverse(copy.transform);  // B's window onto A's undoes the transform
  EXPECT_LT(angle_difference(best->end_poses.alignment.yaw_rad, expected.yaw_rad), 1e-3);
  EXPECT_NEAR(best->end_poses.alignment.dx_m, expected.dx_m, 5e-3);
  EXPECT_NEAR(best->end_poses.alignment.dz_m, expected.dz_m, 5e-3);
}

TEST(FindTransitions, ComposingTheCopyFindsTheFramesAndTheTransformForEveryPolicy) {
  const ShiftedCopy copy;
  const RootAlignment expected = inverse(copy.transform);
  for (auto policy :
       {InterpolationPolicy::AddFrameMix, InterpolationPolicy::FrontFrameMix, InterpolationPolicy::BackFrameMix}) {
    JoinSettings settings;
    settings.policy = policy;
    settings.transition_frames = 8;
    settings.blend = TransitionBlend::Linear;  // the paper's hold: B's alignment is the copy's inverse
    auto composition = compose_clips(copy.a, copy.b, settings);
    ASSERT_TRUE(composition.ok()) << composition.error().message;
    const JoinReport& join = composition->joins.front();
    EXPECT_NEAR(join.layout.a_pose_frame - join.layout.b_pose_frame, kShiftFrames, 1) << policy_name(policy);
    // Section 6.3 at the end poses and the window fit both undo the transform.
    for (const RootAlignment& found :
         {join.b_alignment, join.window_alignment.closed_form, join.window_alignment.refined}) {
      EXPECT_LT(angle_difference(found.yaw_rad, expected.yaw_rad), 1e-3) << policy_name(policy);
      EXPECT_NEAR(found.dx_m, expected.dx_m, 5e-3);
      EXPECT_NEAR(found.dz_m, expected.dz_m, 5e-3);
    }
    EXPECT_LE(join.window_alignment.cost_refined, join.window_alignment.cost_closed_form);
  }
}

class WholeClips : public ::testing::Test {
 protected:
  void SetUp() override {
    const ParsedMotion a = load_sample("bvh/cmu05/005_02.bvh");
    const ParsedMotion b = load_sample("bvh/cmu05/005_06.bvh");
    WindowOptions window;
    window.joints = comparison_joints(a.skeleton);
    const WindowSampling sampling = make_window_sampling(60.0, a.motion.joint_count, window);
    a_ = build_window_features(global_positions(a.skeleton, a.motion), a.motion.frame_count, a.motion.joint_count,
                               sampling);
    b_ = build_window_features(global_positions(b.skeleton, b.motion), b.motion.frame_count, b.motion.joint_count,
                               sampling);
    range_ = {0, a_.frame_count, 0, b_.frame_count};
  }
  WindowFeatures a_, b_;
  TransitionSearchRange range_;
};

TEST_F(WholeClips, CoarseToFineFindsTheExhaustiveBestWithFewerPairs) {
  TransitionSearchOptions exhaustive;
  exhaustive.coarse_stride_frames = 1;
  auto reference = find_transitions(a_, b_, range_, exhaustive);
  ASSERT_TRUE(reference.ok());
  const std::vector<float> matrix = window_distance_matrix(a_, b_, range_);
  const auto lowest = std::min_element(matrix.begin(), matrix.end());
  EXPECT_NEAR(reference->transitions.front().distance_m2, *lowest, 1e-6);
  EXPECT_EQ(reference->pairs_evaluated, int64_t(a_.frame_count) * b_.frame_count);

  TransitionSearchOptions coarse;
  coarse.frame_rate = 60.0;
  coarse.exhaustive_below = 0;
  auto fast = find_transitions(a_, b_, range_, coarse);
  ASSERT_TRUE(fast.ok());
  EXPECT_EQ(fast->transitions.front().a_frame, reference->transitions.front().a_frame);
  EXPECT_EQ(fast->transitions.front().b_frame, reference->transitions.front().b_frame);
  EXPECT_LT(fast->pairs_evaluated * 5, reference->pairs_evaluated);
}

TEST_F(WholeClips, CandidateListsAreRefinedToTheirLocalMinimum) {
  TransitionSearchOptions exhaustive;
  exhaustive.coarse_stride_frames = 1;
  auto reference = find_transitions(a_, b_, range_, exhaustive);
  ASSERT_TRUE(reference.ok());
  const Transition& best = reference->transitions.front();
  // A candidate two frames off, as a pose index might give it, and one far away.
  const std::vector<TransitionCandidates> candidates = {{best.a_frame + 2, {best.b_frame - 1, 5}}, {10, {300}}};
  auto found = find_transitions(a_, b_, range_, {}, candidates);
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->transitions.front().a_frame, best.a_frame);
  EXPECT_EQ(found->transitions.front().b_frame, best.b_frame);
  EXPECT_LT(found->pairs_evaluated, 1000);
  const std::vector<TransitionCandidates> outside = {{100000, {1}}};
  EXPECT_FALSE(find_transitions(a_, b_, range_, {}, outside).ok());
}

TEST_F(WholeClips, ReturnsSeveralDistinctTransitionsBestFirst) {
  TransitionSearchOptions options;
  options.frame_rate = 60.0;
  options.result_count = 4;
  auto found = find_transitions(a_, b_, range_, options);
  ASSERT_TRUE(found.ok());
  ASSERT_GE(found->transitions.size(), 2u);
  for (size_t k = 1; k < found->transitions.size(); ++k) {
    EXPECT_LE(found->transitions[k - 1].distance_m2, found->transitions[k].distance_m2);
  }
}

TEST(FindTransitions, RefusesAnEmptyRange) {
  WindowFeatures a, b;
  a.frame_count = b.frame_count = 10;
  EXPECT_FALSE(find_transitions(a, b, {5, 5, 0, 10}, {}).ok());
  EXPECT_FALSE(find_transitions(a, b, {0, 11, 0, 10}, {}).ok());
}

// The hardening issue: `motionwave compose A B` with A a short take at 10,000 fps crashed (the coarse grid, whose
// step is a fifteenth of a second, had no row in A's 10 frames, and the empty result was taken for a success);
// and B was resampled to 10,000 fps whatever its length.
TEST(FindTransitions, AShortTakeAt10000FpsIsAClearError) {
  const ParsedMotion source = load_sample("bvh/cmu05/005_02.bvh");  // 60 fps
  SourceClip a{"a", source.skeleton, cut_or_die(source.motion, 0, 10), std::nullopt};
  a.motion.frame_rate = 10000.0;
  const SourceClip b{"b", source.skeleton, cut_or_die(source.motion, 100, 300), std::nullopt};
  // Refused before any resampling or search: B would be resampled up 167 times to A's rate. (Before the 4x rule
  // the search ran and, with its grid of 667 frames finding no pair in A's 10, said so; before that it crashed.)
  auto composed = compose_clips(a, b, JoinSettings{});
  ASSERT_FALSE(composed.ok());
  EXPECT_NE(composed.error().message.find("166.7 times its own rate"), std::string::npos) << composed.error().message;
  auto best = find_best_join(a, b, JoinSettings{});
  ASSERT_FALSE(best.ok());
}

TEST(FindTransitions, ACompositionLongerThanTheLimitIsRefusedBeforeItIsMade) {
  const ParsedMotion source = load_sample("amc/cmu86/86_01.amc");  // 4,579 frames at 120 fps
  SourceClip a{"a", source.skeleton, cut_or_die(source.motion, 0, 10), std::nullopt};
  a.motion.frame_rate = 10000.0;
  const SourceClip b{"86_01.amc", source.skeleton, source.motion, std::nullopt};
  JoinSettings end_join;
  end_join.join = JoinMode::End;
  auto resampled = compose_clips(a, b, end_join);
  ASSERT_FALSE(resampled.ok());
  EXPECT_EQ(resampled.error().message,
            "86_01.amc: resampling from 120.00 to the composition's 10000.00 fps (A's rate) would make 381501 frames, "
            "83.3 times its own rate; a clip is resampled to at most 4 times its rate (put the clip of the higher "
            "rate second, or resample A first)");
  // At its own rate B fits, but not with a million interpolation frames after all of A.
  JoinSettings long_transition = end_join;
  long_transition.transition_frames = 1000000;
  auto too_long = compose_clips(b, b, long_transition);
  ASSERT_FALSE(too_long.ok());
  EXPECT_EQ(too_long.error().message,
            "86_01.amc then 86_01.amc: the join would make 1009158 frames, more than the 1000000 a composition may "
            "have");
}

// The hardening issue: "take:2: the clips are too short" when A was the short one. The clip that leaves no joining
// frame is named first, whichever side it is; errors of the join itself name both clips, A first.
TEST(FindTransitions, TheClipTooShortForThePolicyIsTheOneNamed) {
  const ParsedMotion source = load_sample("bvh/cmu05/005_02.bvh");  // 60 fps
  const SourceClip long_clip{"take:2", source.skeleton, cut_or_die(source.motion, 100, 400), std::nullopt};
  const SourceClip short_clip{"take:1", source.skeleton, cut_or_die(source.motion, 0, 20), std::nullopt};
  JoinSettings front;
  front.policy = InterpolationPolicy::FrontFrameMix;  // takes the last 30 frames of A
  front.transition_frames = 30;
  auto a_short = compose_clips(short_clip, long_clip, front);
  ASSERT_FALSE(a_short.ok());
  EXPECT_EQ(a_short.error().kind, ErrorKind::Invalid);
  EXPECT_EQ(a_short.error().message,
            "take:1 is too short to join take:2 with 30 interpolation frames and the front policy: it has 20 "
            "frames; give fewer interpolation frames or another policy");
  JoinSettings back = front;
  back.policy = InterpolationPolicy::BackFrameMix;  // takes the first 30 frames of B
  const SourceClip short_b{"take:3", source.skeleton, cut_or_die(source.motion, 500, 520), std::nullopt};
  auto b_short = compose_clips(long_clip, short_b, back);
  ASSERT_FALSE(b_short.ok());
  EXPECT_EQ(b_short.error().message.rfind("take:3 is too short to join take:2 with 30 interpolation frames and the "
                                          "back policy: it has 20 frames",
                                          0),
            0u)
      << b_short.error().message;
  // Each is fine on the other side of the policy.
  EXPECT_TRUE(compose_clips(short_clip, long_clip, back).ok());
  EXPECT_TRUE(compose_clips(long_clip, short_b, front).ok());
  // A fixed join past A's end names both clips, A first.
  JoinSettings fixed;
  fixed.join = JoinMode::Fixed;
  fixed.fixed_join = {25, 0};
  auto past_end = compose_clips(short_clip, long_clip, fixed);
  ASSERT_FALSE(past_end.ok());
  EXPECT_EQ(past_end.error().message.rfind("take:1 then take:2: A's joining frame 25", 0), 0u)
      << past_end.error().message;
}

}  // namespace
}  // namespace mw

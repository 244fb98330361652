// Issue 15's targets on the shared Bandai Namco pairs of tests/compose/seam_pairs.h (read from ../shared/data,
// skipped when absent), with the defaults and --join best: for each policy, the median velocity jump at most 1.5x
// the sources' 95th percentile, the median foot sliding at most the sources' plus 5 cm, no root spin, and every
// frame count the paper's. And why add and back can report the same seam: the search finds the same end poses.
#include <gtest/gtest.h>

#include <algorithm>

#include "compose/composition.h"
#include "compose/seam_quality.h"
#include "compose_test_support.h"
#include "seam_pairs.h"

namespace mw {
namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

TEST(SeamTargets, BandaiPairsMeetTheTargetsWithTheDefaults) {
  auto pairs = seam_pairs::load_pairs(MW_DATA_DIR);
  ASSERT_TRUE(pairs.ok()) << pairs.error().message;
  std::erase_if(*pairs, [](const seam_pairs::Pair& pair) { return pair.set != seam_pairs::PairSet::Bandai; });
  if (pairs->empty())
    GTEST_SKIP() << "shared Bandai Namco takes not present at " << seam_pairs::bandai_folder(MW_DATA_DIR);
  for (auto policy :
       {InterpolationPolicy::AddFrameMix, InterpolationPolicy::FrontFrameMix, InterpolationPolicy::BackFrameMix}) {
    std::vector<double> ratio, sliding, source_sliding;
    for (const seam_pairs::Pair& pair : *pairs) {
      JoinSettings settings;  // the defaults: best join, hermite, feet kept
      settings.policy = policy;
      auto composition = compose_clips(pair.a, pair.b, settings);
      ASSERT_TRUE(composition.ok()) << pair.a.name << " -> " << pair.b.name << ": " << composition.error().message;
      const JoinReport& join = composition->joins.front();
      const int n = join.join.a_frame + 1, m = pair.b.motion.frame_count - join.join.b_frame;
      const int h = join.layout.transition_frames;
      EXPECT_EQ(composition->motion.frame_count, policy == InterpolationPolicy::AddFrameMix ? n + h + m : n + m)
          << pair.a.name << " -> " << pair.b.name << " " << policy_name(policy);
      const SeamQuality seam =
          measure_seam_quality(composition->skeleton, composition->motion, join.layout, pair.a.motion, pair.b.motion);
      EXPECT_LT(seam.root_spin_rad, 0.01) << pair.a.name << " -> " << pair.b.name << " " << policy_name(policy);
      ratio.push_back(seam.velocity_jump_ratio);
      sliding.push_back(seam.foot_sliding_m);
      source_sliding.push_back(seam.source_foot_sliding_m);
    }
    EXPECT_LE(median(ratio), 1.5) << policy_name(policy) << " over " << pairs->size() << " pairs";
    EXPECT_LE(median(sliding), median(source_sliding) + 0.05) << policy_name(policy);
  }
}

TEST(SeamTargets, AddAndBackMakeTheSameMotionWhenTheSearchFindsTheSameEndPoses) {
  // With --join best the search chooses the end poses; add's range for B's is its first second, back's the same
  // shifted by h. When both hold the best pair, back's join frames are add's with B's moved back by h (n + m frames
  // with m larger by h): the same motion, frame for frame, so the seam figures are equal too.
  const ParsedMotion walk = testing::load_sample("bvh/wspr/walk.bvh");
  const SourceClip a{"walk[0,172)", walk.skeleton, testing::cut_or_die(walk.motion, 0, 172), std::nullopt};
  const SourceClip b{"walk[172,344)", walk.skeleton, testing::cut_or_die(walk.motion, 172, 344), std::nullopt};
  JoinSettings add, back;
  back.policy = InterpolationPolicy::BackFrameMix;
  auto added = compose_clips(a, b, add), backed = compose_clips(a, b, back);
  ASSERT_TRUE(added.ok() && backed.ok());
  const TransitionLayout& add_layout = added->joins.front().layout;
  const TransitionLayout& back_layout = backed->joins.front().layout;
  ASSERT_EQ(add_layout.a_pose_frame, back_layout.a_pose_frame);
  ASSERT_EQ(add_layout.b_pose_frame, back_layout.b_pose_frame);
  EXPECT_EQ(backed->joins.front().join.b_frame, added->joins.front().join.b_frame - add_layout.transition_frames);
  ASSERT_EQ(added->motion.frame_count, backed->motion.frame_count);
  EXPECT_EQ(added->motion.root_positions, backed->motion.root_positions);
  EXPECT_EQ(added->motion.local_rotations, backed->motion.local_rotations);
  EXPECT_EQ(added->motion.joint_translations, backed->motion.joint_translations);
  // With the paper's end-to-start join the policies differ: back replaces B's first h frames, add inserts h.
  add.join = back.join = JoinMode::End;
  auto added_end = compose_clips(a, b, add), backed_end = compose_clips(a, b, back);
  ASSERT_TRUE(added_end.ok() && backed_end.ok());
  EXPECT_EQ(added_end->motion.frame_count - backed_end->motion.frame_count, add_layout.transition_frames);
}

}  // namespace
}  // namespace mw

// Ranking what could follow a clip (`compose next`): every clip and clipless take that does not share the
// reference's frames, by the window distance of its best join, at most k, those too short skipped and those of
// another rig compared on the standard skeleton, as compose joins them.
#include "workflow/next_clips.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "workflow/clip_source.h"
#include "workflow/motion_encoding.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

std::vector<std::string> refs_of(const NextClips& next) {
  std::vector<std::string> refs;
  for (const RankedClip& ranked : next.ranked) refs.push_back(ranked.ref);
  return refs;
}

std::vector<std::string> sorted(std::vector<std::string> refs) {
  std::sort(refs.begin(), refs.end());
  return refs;
}

// 005_02 (562 frames) in three clips, 0-200, 150-350 (sharing 150-200 with the first) and 350-562; 005_06 whole,
// without clips; 005_11 as a 10-frame clip and the rest; 131_03 whole, of another rig (31 joints, 120 fps).
class NextClipsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("next_clips_suite");
    if (!library_) return;
    dance_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");
    other_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_06.bvh");
    short_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
    hop_ = mw::testing::import_data_file(*library_, "bvh/cmu131/131_03.bvh");
    if (dance_ == 0 || short_ == 0) return;
    first_ = library_->add_clip(dance_, {.begin_frame = 0, .end_frame = 200}).value();
    middle_ = library_->add_clip(dance_, {.begin_frame = 150, .end_frame = 350}).value();
    last_ = library_->add_clip(dance_, {.begin_frame = 350, .end_frame = 562}).value();
    tiny_ = library_->add_clip(short_, {.begin_frame = 0, .end_frame = 10}).value();
    rest_ = library_->add_clip(short_, {.begin_frame = 10, .end_frame = 296}).value();
  }
  static void TearDownTestSuite() { mw::testing::close_suite_library(library_, "next_clips_suite"); }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(other_, 0);
    ASSERT_GT(hop_, 0);
    ASSERT_GT(rest_, 0);
    access_ = [] { return static_cast<const Library*>(library_.get()); };
  }
  SourceClip source(const std::string& ref) {
    auto clip = resolve_clip_source(ref, access_);
    EXPECT_TRUE(clip.ok()) << (clip.ok() ? "" : clip.error().message);
    return clip.ok() ? std::move(*clip) : SourceClip{};
  }
  static JoinSettings quick() {
    JoinSettings settings;
    settings.search_window_s = 0.25;  // 15 frames of A's end and of B's start: a fast search
    return settings;
  }
  static std::string clip(int64_t id) { return "clip:" + std::to_string(id); }
  static std::string take(int64_t id) { return "take:" + std::to_string(id); }

  static std::unique_ptr<Library> library_;
  static int64_t dance_, other_, short_, hop_, first_, middle_, last_, tiny_, rest_;
  LibraryAccess access_;
};

std::unique_ptr<Library> NextClipsTest::library_;
int64_t NextClipsTest::dance_ = 0;
int64_t NextClipsTest::other_ = 0;
int64_t NextClipsTest::short_ = 0;
int64_t NextClipsTest::hop_ = 0;
int64_t NextClipsTest::first_ = 0;
int64_t NextClipsTest::middle_ = 0;
int64_t NextClipsTest::last_ = 0;
int64_t NextClipsTest::tiny_ = 0;
int64_t NextClipsTest::rest_ = 0;

TEST_F(NextClipsTest, RanksEveryCandidateByItsBestJoinLeavingOutWhatSharesItsFrames) {
  const SourceClip a = source(clip(first_));
  auto next = rank_next_clips(a, clip(first_), *library_, quick(), 10);
  ASSERT_TRUE(next.ok()) << next.error().message;
  // Neither the clip itself nor the middle clip (sharing frames 150-200); 131_03, of another rig, retargeted.
  EXPECT_EQ(sorted(refs_of(*next)), sorted({clip(last_), clip(tiny_), clip(rest_), take(other_), take(hop_)}));
  EXPECT_EQ(next->skipped, 0);
  JoinSettings best = quick();
  best.join = JoinMode::Best;
  for (size_t k = 0; k < next->ranked.size(); ++k) {
    const RankedClip& ranked = next->ranked[k];
    if (k > 0) {
      EXPECT_LE(next->ranked[k - 1].candidate.end_poses.distance_m2, ranked.candidate.end_poses.distance_m2);
    }
    // Each candidate is named by its take and label, and is the search's best join of it after A (both on the
    // standard skeleton for 131_03, another rig).
    EXPECT_EQ(ranked.retargeted, ranked.ref == take(hop_)) << ranked.ref;
    const bool of_short = ranked.ref == clip(tiny_) || ranked.ref == clip(rest_);
    const int64_t take_id = ranked.ref == take(hop_)     ? hop_
                            : ranked.ref == take(other_) ? other_
                            : of_short                   ? short_
                                                         : dance_;
    EXPECT_EQ(ranked.take_id, take_id) << ranked.ref;
    if (ranked.ref.rfind("take:", 0) == 0) {
      EXPECT_FALSE(ranked.label.empty()) << ranked.ref;
    }
    SourceClip b = source(ranked.ref);
    SourceClip joined_a = a;
    if (ranked.retargeted) {
      std::vector<SourceClip> pair{a, std::move(b)};
      ASSERT_TRUE(retarget_mixed_rigs(pair).ok());
      joined_a = pair[0];
      b = pair[1];
    }
    auto direct = find_best_join(joined_a, b, best);
    ASSERT_TRUE(direct.ok()) << ranked.ref << ": " << direct.error().message;
    EXPECT_EQ(ranked.candidate.join, direct->join) << ranked.ref;
    EXPECT_EQ(ranked.candidate.end_poses.distance_m2, direct->end_poses.distance_m2) << ranked.ref;
    EXPECT_GT(ranked.candidate.pairs_evaluated, 0) << ranked.ref;
    EXPECT_GE(ranked.candidate.join.a_frame, 185) << ranked.ref;  // in A's last quarter second (15 frames)
    EXPECT_LT(ranked.candidate.join.a_frame, 200) << ranked.ref;
  }
}

TEST_F(NextClipsTest, TheJoinIsAlwaysSearchedAndKBoundsTheList) {
  const SourceClip a = source(clip(middle_));
  auto searched = rank_next_clips(a, clip(middle_), *library_, quick(), 10);
  ASSERT_TRUE(searched.ok()) << searched.error().message;
  // The middle clip (150-350) shares frames with the first and the last starts where it ends.
  EXPECT_EQ(sorted(refs_of(*searched)), sorted({clip(last_), clip(tiny_), clip(rest_), take(other_), take(hop_)}));
  JoinSettings end = quick();
  end.join = JoinMode::End;  // forced to best: the same ranking
  auto at_end = rank_next_clips(a, clip(middle_), *library_, end, 10);
  ASSERT_TRUE(at_end.ok()) << at_end.error().message;
  EXPECT_EQ(refs_of(*at_end), refs_of(*searched));
  ASSERT_FALSE(at_end->ranked.empty());
  EXPECT_GT(at_end->ranked[0].candidate.pairs_evaluated, 1);

  auto one = rank_next_clips(a, clip(middle_), *library_, quick(), 1);
  ASSERT_TRUE(one.ok()) << one.error().message;
  ASSERT_EQ(one->ranked.size(), 1u);
  EXPECT_EQ(one->ranked[0].ref, searched->ranked[0].ref);
  EXPECT_EQ(one->skipped, searched->skipped);  // what was skipped is counted before the cut to k

  for (const int k : {0, -3}) {
    auto none = rank_next_clips(a, clip(middle_), *library_, quick(), k);
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.error().message, "the number of clips to list must be >= 1, not " + std::to_string(k));
  }
}

TEST_F(NextClipsTest, ACandidateTooShortForTheTransitionIsSkipped) {
  JoinSettings back = quick();
  back.policy = InterpolationPolicy::BackFrameMix;  // B must hold the 15 interpolation frames after its join
  const SourceClip a = source(clip(last_));
  auto next = rank_next_clips(a, clip(last_), *library_, back, 10);
  ASSERT_TRUE(next.ok()) << next.error().message;
  // The 10-frame clip is skipped; the first and middle clips may follow the last, and 131_03, retargeted.
  EXPECT_EQ(sorted(refs_of(*next)), sorted({clip(first_), clip(middle_), clip(rest_), take(other_), take(hop_)}));
  EXPECT_EQ(next->skipped, 1);
}

TEST_F(NextClipsTest, AFileSharesNoFramesAndABadReferenceFails) {
  auto file = read_skeleton_motion(mw::testing::data_path("bvh/cmu05/005_06.bvh"));
  ASSERT_TRUE(file.ok()) << file.error().message;
  SourceClip a;
  a.name = "005_06.bvh";
  a.skeleton = file->skeleton;
  a.motion = file->motion;
  auto next = rank_next_clips(a, "005_06.bvh", *library_, quick(), 3);
  ASSERT_TRUE(next.ok()) << next.error().message;
  EXPECT_EQ(next->ranked.size(), 3u);  // of the seven candidates, the best three
  EXPECT_EQ(next->skipped, 0);
  // The take the file was imported as is a candidate too: a file shares frames with nothing in the library.
  auto all = rank_next_clips(a, "005_06.bvh", *library_, quick(), 10);
  ASSERT_TRUE(all.ok()) << all.error().message;
  EXPECT_EQ(sorted(refs_of(*all)),
            sorted({clip(first_), clip(middle_), clip(last_), clip(tiny_), clip(rest_), take(other_), take(hop_)}));

  auto malformed = rank_next_clips(a, "clip:0", *library_, quick(), 3);
  ASSERT_FALSE(malformed.ok());
  EXPECT_NE(malformed.error().message.find("is not clip:ID, take:ID or take:ID:BEGIN-END"), std::string::npos)
      << malformed.error().message;
  auto missing = rank_next_clips(a, "clip:999", *library_, quick(), 3);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
  EXPECT_NE(missing.error().message.find("999"), std::string::npos) << missing.error().message;
}

}  // namespace
}  // namespace mw::workflow

// Laban queries over the library's stored scores: each moment once, in the take's time, with its take and clips.
#include "workflow/laban_search.h"

#include <gtest/gtest.h>

#include "laban/splice.h"
#include "workflow/library_item.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

Symbol arm_forward(double start_s, double duration_s) {
  Symbol symbol;
  symbol.part = BodyPart::ArmUpperRight;
  symbol.direction = Direction::Forward;
  symbol.level = Level::High;
  symbol.start_s = start_s;
  symbol.duration_s = duration_s;
  return symbol;
}

Score score_of(std::vector<Symbol> symbols) {
  Score score;
  score.symbols = std::move(symbols);
  score.normalize();
  return score;
}

class LabanSearchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(mw::testing::open_new_library("laban"));
    take_id_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");  // 562 frames at 60 fps
    ASSERT_GT(take_id_, 0);
  }
  Query query(const std::string& text) {
    auto parsed = parse_query(text);
    EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
    return parsed.ok() ? *parsed : Query{};
  }
  std::optional<Library> library_;
  int64_t take_id_ = 0;
};

// The take's score holds the sign at 2-3 s; clip A (frames 60-240, 1-4 s) has the slice of it (1-2 s in its own
// time), clip B (frames 240-420, 4-7 s) a hand-notated sign at 0.5-1 s of its own that the take's score lacks.
TEST_F(LabanSearchTest, AClipsSliceAndItsTakesScoreAreOneMomentInTheTakesTime) {
  const int64_t clip_a = library_->add_clip(take_id_, {.begin_frame = 60, .end_frame = 240}).value();
  const int64_t clip_b = library_->add_clip(take_id_, {.begin_frame = 240, .end_frame = 420}).value();
  const Score take_score = score_of({arm_forward(2.0, 1.0)});
  const int64_t take_score_id = library_->save_score({ScoreOwner::Kind::Take, take_id_}, take_score, "test").value();
  const int64_t slice_id =
      library_->save_score({ScoreOwner::Kind::Clip, clip_a}, trim_score(take_score, 1.0, 4.0), "slice").value();
  const int64_t hand_id =
      library_->save_score({ScoreOwner::Kind::Clip, clip_b}, score_of({arm_forward(0.5, 0.5)}), "hand").value();

  auto search = find_laban_moments(*library_, query("arm.upper.right:forward:high"), {}, 50);
  ASSERT_TRUE(search.ok()) << search.error().message;
  EXPECT_EQ(search->score_count, 3);
  EXPECT_EQ(search->match_count, 3);  // the take's, the slice's, the hand-notated one
  ASSERT_EQ(search->moments.size(), 2u);

  const LabanMoment& shared = search->moments[0];  // the longer one first (both have no gap)
  EXPECT_EQ(shared.take_id, take_id_);
  EXPECT_NEAR(shared.begin_s, 2.0, 1e-9);
  EXPECT_NEAR(shared.end_s, 3.0, 1e-9);
  EXPECT_EQ(shared.score_ids, (std::vector<int64_t>{take_score_id, slice_id}));
  EXPECT_EQ(shared.matches, 2);
  ASSERT_EQ(shared.clips.size(), 1u);
  EXPECT_EQ(shared.clips[0].clip_id, clip_a);
  EXPECT_NEAR(shared.clips[0].begin_s, 1.0, 1e-9);  // in clip A's own time
  EXPECT_NEAR(shared.clips[0].end_s, 2.0, 1e-9);
  EXPECT_EQ(shared.clip_id, clip_a);

  const LabanMoment& hand = search->moments[1];
  EXPECT_EQ(hand.take_id, take_id_);
  EXPECT_NEAR(hand.begin_s, 4.5, 1e-9);  // 240 / 60 + 0.5
  EXPECT_NEAR(hand.end_s, 5.0, 1e-9);
  EXPECT_EQ(hand.score_ids, (std::vector<int64_t>{hand_id}));
  EXPECT_EQ(hand.clip_id, clip_b);
  ASSERT_EQ(hand.clips.size(), 1u);
  EXPECT_NEAR(hand.clips[0].begin_s, 0.5, 1e-9);
}

// A moment across two clips' boundary is one moment, listed with both clips.
TEST_F(LabanSearchTest, AMomentAcrossAClipBoundaryIsOneMomentWithBothClips) {
  const int64_t first = library_->add_clip(take_id_, {.begin_frame = 0, .end_frame = 150}).value();
  const int64_t second = library_->add_clip(take_id_, {.begin_frame = 150, .end_frame = 300}).value();
  const Score take_score = score_of({arm_forward(2.0, 1.0)});  // 2-3 s, across 2.5 s
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Take, take_id_}, take_score, "test").ok());
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Clip, first}, trim_score(take_score, 0.0, 2.5), "s").ok());
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Clip, second}, trim_score(take_score, 2.5, 5.0), "s").ok());
  auto search = find_laban_moments(*library_, query("arm.right:forward"), {}, 50);
  ASSERT_TRUE(search.ok()) << search.error().message;
  EXPECT_EQ(search->match_count, 3);
  ASSERT_EQ(search->moments.size(), 1u);
  EXPECT_NEAR(search->moments[0].begin_s, 2.0, 1e-9);
  EXPECT_NEAR(search->moments[0].end_s, 3.0, 1e-9);
  EXPECT_EQ(search->moments[0].score_ids.size(), 3u);
  ASSERT_EQ(search->moments[0].clips.size(), 2u);
  EXPECT_EQ(search->moments[0].clips[0].clip_id, first);
  EXPECT_EQ(search->moments[0].clips[1].clip_id, second);
  // Each clip is given the part of the moment inside it, in its own time: the first clip 2.0-2.5 s of its 2.5 s,
  // the second (from 2.5 s) its first half second; the moment began before it, which names no frame of it.
  EXPECT_NEAR(search->moments[0].clips[0].begin_s, 2.0, 1e-9);
  EXPECT_NEAR(search->moments[0].clips[0].end_s, 2.5, 1e-9);
  EXPECT_NEAR(search->moments[0].clips[1].begin_s, 0.0, 1e-9);
  EXPECT_NEAR(search->moments[0].clips[1].end_s, 0.5, 1e-9);
  EXPECT_EQ(search->moments[0].clip_id, first);  // the clip whose score matched, first by id
}

// On a real generated score sliced into real clips: as many moments as the take's score alone has matches.
TEST_F(LabanSearchTest, AGeneratedScoreSlicedIntoClipsGivesEachMatchOnce) {
  auto take = find_library_item(*library_, {ScoreOwner::Kind::Take, take_id_});
  ASSERT_TRUE(take.ok());
  auto score = generate_item_score(*library_, *take, {});
  ASSERT_TRUE(score.ok()) << score.error().message;
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Take, take_id_}, *score, "generated").ok());
  for (const FrameRange range : {FrameRange{0, 200}, FrameRange{200, 380}, FrameRange{380, 562}}) {
    const int64_t clip = library_->add_clip(take_id_, {.begin_frame = range.begin, .end_frame = range.end}).value();
    ASSERT_TRUE(library_
                    ->save_score({ScoreOwner::Kind::Clip, clip},
                                 trim_score(*score, range.begin_s(60.0), range.end_s(60.0)), "slice")
                    .ok());
  }
  const Symbol& first_arm =
      *std::find_if(score->symbols.begin(), score->symbols.end(), [](const Symbol& s) { return is_arm(s.part); });
  const Query arm =
      query(std::string(body_part_name(first_arm.part)) + ":" + std::string(direction_name(first_arm.direction)));
  const size_t take_matches = match_query(arm, *score).size();
  ASSERT_GE(take_matches, 1u);
  auto search = find_laban_moments(*library_, arm, {}, 1000);
  ASSERT_TRUE(search.ok()) << search.error().message;
  EXPECT_GT(search->match_count, static_cast<int>(take_matches));  // the slices matched too
  EXPECT_EQ(search->moments.size(), take_matches);
  bool covers = false;
  for (const LabanMoment& moment : search->moments) {
    EXPECT_GE(moment.score_ids.size(), 2u);  // the take's score and at least one slice
    EXPECT_FALSE(moment.clips.empty());
    covers |= moment.begin_s <= first_arm.start_s + 1e-6 && moment.end_s >= first_arm.end_s() - 1e-6;
  }
  EXPECT_TRUE(covers);
  auto limited = find_laban_moments(*library_, arm, {}, 1);
  ASSERT_TRUE(limited.ok());
  EXPECT_EQ(limited->moments.size(), 1u);
}

}  // namespace
}  // namespace mw::workflow

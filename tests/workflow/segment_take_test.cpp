// Segmenting a take: its clips and their scores are one write.
#include "workflow/segment_take.h"

#include <gtest/gtest.h>

#include "db/db_test_support.h"
#include "laban/generate.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

class SegmentTakeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(mw::testing::open_new_library("segment"));
    take_id_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
    ASSERT_GT(take_id_, 0);
    parsed_ = library_->load_motion(take_id_).value();
    // The take's score, generated from its motion, as `laban generate take 1 --save` stores it.
    auto score = generate_score(parsed_.skeleton, parsed_.motion);
    ASSERT_TRUE(score.ok()) << score.error().message;
    ASSERT_FALSE(score->symbols.empty());
    ASSERT_TRUE(library_->save_score(ScoreOwner{ScoreOwner::Kind::Take, take_id_}, *score, "generated"));
  }

  Result<SegmentedTake> segment() {
    const TakeRecord take = library_->get_take(take_id_).value();
    return segment_take_into_clips(*library_, take, parsed_, default_segment_options(SegmentMethod::Energy), false);
  }

  std::optional<Library> library_;
  int64_t take_id_ = 0;
  ParsedMotion parsed_;
};

TEST_F(SegmentTakeTest, WritesTheClipsWithTheirSlicesOfTheTakesScore) {
  auto segmented = segment();
  ASSERT_TRUE(segmented.ok()) << segmented.error().message;
  ASSERT_GT(segmented->clip_ids.size(), 1u);
  EXPECT_EQ(segmented->scored, static_cast<int>(segmented->clip_ids.size()));
  EXPECT_EQ(segmented->replaced, 0);
  for (size_t i = 0; i < segmented->clip_ids.size(); ++i) {
    auto score = library_->load_score(ScoreOwner{ScoreOwner::Kind::Clip, segmented->clip_ids[i]});
    ASSERT_TRUE(score.ok()) << score.error().message;
    ASSERT_TRUE(score->has_value()) << "clip " << segmented->clip_ids[i] << " has no score";
    EXPECT_EQ((*score)->clip_id, segmented->clip_ids[i]);
  }
  auto again = segment();
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->replaced, static_cast<int>(segmented->clip_ids.size()));
}

TEST_F(SegmentTakeTest, AFailingScoreWriteHalfWayLeavesTheLibraryUnchanged) {
  auto first = segment();
  ASSERT_TRUE(first.ok()) << first.error().message;
  ASSERT_GT(first->clip_ids.size(), 2u);
  const std::filesystem::path path = library_->path();
  library_.reset();
  // The injected failure: SQLite refuses the score of the second new clip, after the old clips were deleted and
  // the first two new clips and the first new score were written.
  // The old clips' scores go with the old clips (ON DELETE CASCADE), so when the first new clip score is written
  // the count is 0 and when the second one is, 1.
  mw::test::raw_exec(path,
                     "CREATE TRIGGER fail_second_clip_score BEFORE INSERT ON score WHEN NEW.clip_id IS NOT NULL AND "
                     "(SELECT count(*) FROM score WHERE clip_id IS NOT NULL) >= 1 "
                     "BEGIN SELECT RAISE(ABORT, 'injected score failure'); END;");
  library_.emplace(Library::open(path, OpenMode::MustExist).value());
  const std::string before = library_->dump().value();
  const auto clips_before = library_->list_clips({.take_id = take_id_}).value();

  auto failed = segment();
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message.find("injected score failure"), std::string::npos) << failed.error().message;
  EXPECT_EQ(library_->dump().value(), before);
  const auto clips_after = library_->list_clips({.take_id = take_id_}).value();
  ASSERT_EQ(clips_after.size(), clips_before.size());
  for (size_t i = 0; i < clips_after.size(); ++i) {
    EXPECT_EQ(clips_after[i].id, clips_before[i].id);
    EXPECT_TRUE(library_->load_score(ScoreOwner{ScoreOwner::Kind::Clip, clips_after[i].id}).value().has_value());
  }
}

TEST_F(SegmentTakeTest, ADryRunWritesNothing) {
  const std::string before = library_->dump().value();
  const TakeRecord take = library_->get_take(take_id_).value();
  auto dry = segment_take_into_clips(*library_, take, parsed_, default_segment_options(SegmentMethod::Ppca), true);
  ASSERT_TRUE(dry.ok()) << dry.error().message;
  EXPECT_FALSE(dry->clips.empty());
  EXPECT_TRUE(dry->clip_ids.empty());
  EXPECT_EQ(library_->dump().value(), before);
}

}  // namespace
}  // namespace mw::workflow

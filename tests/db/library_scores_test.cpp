// Scores stored with takes and clips, their symbol rows, and compositions.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/library.h"
#include "db_test_support.h"

namespace mw {
namespace {

Score two_symbol_score() {
  Score score;
  score.title = "test";
  score.symbols.push_back({BodyPart::ArmUpperRight, Direction::Forward, Level::High, 0.0, 0.5});
  score.symbols.push_back({BodyPart::SupportLeft, Direction::Place, Level::Middle, 0.25, 1.0});
  return score;
}

class Scores : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_library_path();
    library_.emplace(test::create_library(path_));
    auto imported = library_->import_take({}, "a.bvh", "a", test::synthetic_motion(120, 3));
    ASSERT_TRUE(imported) << imported.error().message;
    take_ = imported->take_id;
    auto clip = library_->add_clip(take_, ClipSpec{10, 70, "phrase", std::string(kManualClipMethod), "{}"});
    ASSERT_TRUE(clip);
    clip_ = *clip;
  }
  std::filesystem::path path_;
  std::optional<Library> library_;
  int64_t take_ = 0;
  int64_t clip_ = 0;
};

TEST_F(Scores, SaveLoadAndReplace) {
  const ScoreOwner take{ScoreOwner::Kind::Take, take_};
  EXPECT_FALSE(library_->load_score(take).value().has_value());
  auto id = library_->save_score(take, two_symbol_score(), "generated");
  ASSERT_TRUE(id) << id.error().message;
  auto loaded = library_->load_score(take);
  ASSERT_TRUE(loaded && loaded->has_value());
  ASSERT_EQ((*loaded)->symbols.size(), 2u);
  for (const Symbol& symbol : (*loaded)->symbols) {
    if (symbol.part == BodyPart::ArmUpperRight) {
      EXPECT_EQ(symbol.direction, Direction::Forward);
      EXPECT_EQ(symbol.level, Level::High);
    } else {
      EXPECT_EQ(symbol.part, BodyPart::SupportLeft);
      EXPECT_DOUBLE_EQ(symbol.end_s(), 1.25);
    }
  }
  // Saving again replaces: still one score, with the new symbols.
  Score one = two_symbol_score();
  one.symbols.pop_back();
  ASSERT_TRUE(library_->save_score(take, one, "imported: x.json"));
  EXPECT_EQ(library_->load_score(take).value()->symbols.size(), 1u);
  EXPECT_EQ(library_->list_scores().value().size(), 1u);
  EXPECT_EQ(test::raw_sql_error(path_, "SELECT 1"), "");
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(Scores, AnInvalidScoreOrAMissingOwnerChangesNothing) {
  const std::string before = library_->dump().value();
  Score overlapping = two_symbol_score();
  overlapping.symbols.push_back({BodyPart::ArmUpperRight, Direction::Left, Level::Low, 0.25, 0.5});
  auto refused = library_->save_score({ScoreOwner::Kind::Take, take_}, overlapping, "x");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("overlap"), std::string::npos) << refused.error().message;
  EXPECT_FALSE(library_->save_score({ScoreOwner::Kind::Clip, 999}, two_symbol_score(), "x"));
  EXPECT_EQ(library_->dump().value(), before);
}

TEST_F(Scores, ClipScoresGoWithTheirClipAndListByTake) {
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Clip, clip_}, two_symbol_score(), "segmented"));
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Take, take_}, two_symbol_score(), "generated"));
  auto scores = library_->list_scores().value();
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_EQ(scores[0].owner.kind, ScoreOwner::Kind::Take);
  EXPECT_EQ(scores[1].owner.kind, ScoreOwner::Kind::Clip);
  EXPECT_EQ(scores[1].take_id, take_);
  ASSERT_TRUE(library_->remove_clip(clip_));
  EXPECT_EQ(library_->list_scores().value().size(), 1u);  // the clip's score went with it
}

TEST_F(Scores, CheckFindsSymbolRowsOutOfStep) {
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Take, take_}, two_symbol_score(), "generated"));
  test::raw_exec(path_, "DELETE FROM score_symbol WHERE id = (SELECT min(id) FROM score_symbol)");
  const auto problems = library_->check().value();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].what.find("2 symbols in the document, 2 recorded, 1 rows"), std::string::npos)
      << problems[0].what;
}

TEST_F(Scores, CompositionsKeepTheirRecipeUnderAUniqueName) {
  auto id = library_->save_composition("duet", R"({"clips": ["take:1", "clip:1"]})");
  ASSERT_TRUE(id) << id.error().message;
  EXPECT_EQ(library_->get_composition(*id).value().recipe_json, R"({"clips": ["take:1", "clip:1"]})");
  EXPECT_FALSE(library_->save_composition("Duet", "{}"));
  EXPECT_FALSE(library_->save_composition("other", "{not json"));
  EXPECT_EQ(library_->list_compositions().value().size(), 1u);
}

}  // namespace
}  // namespace mw

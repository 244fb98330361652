// Saved work in the library never silently changes: re-segmenting keeps hand-made clip scores and names the
// compositions it touches (refusing to orphan an unpinned one), deletions refuse while something refers to a row
// and cascade on request, edits change the catalogue only, and check reports dangling and changed references.
#include <gtest/gtest.h>

#include "db/library.h"
#include "db_test_support.h"
#include "motion/motion_ops.h"

namespace mw {
namespace {

Score one_symbol_score(std::string title) {
  Score score;
  score.title = std::move(title);
  score.symbols.push_back({BodyPart::ArmUpperRight, Direction::Forward, Level::High, 0.0, 0.5});
  return score;
}

std::vector<ClipSpec> energy_clips(std::vector<std::pair<int, int>> ranges) {
  std::vector<ClipSpec> clips;
  for (const auto& [begin, end] : ranges) clips.push_back({begin, end, "unit", "energy"});
  return clips;
}

class SavedWorkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_library_path();
    library_.emplace(test::create_library(path_));
    auto imported = library_->import_take({}, "a.bvh", "a", test::synthetic_motion(120, 3));
    ASSERT_TRUE(imported) << imported.error().message;
    take_ = imported->take_id;
    auto clips = library_->replace_clips_made_by(take_, "energy", energy_clips({{0, 40}, {40, 80}, {80, 120}}));
    ASSERT_TRUE(clips) << clips.error().message;
    clips_ = clips->ids;
  }
  // A pinned composition of the first two clips (what workflow::save_composed_recipe stores).
  int64_t save_pinned(const std::string& name) {
    const std::string recipe = R"({"format":"motionwave-recipe","version":2,"clips":[{"ref":"clip:)" +
                               std::to_string(clips_[0]) + R"("},{"ref":"clip:)" + std::to_string(clips_[1]) +
                               R"("}]})";
    const ParsedMotion parsed = library_->load_motion(take_).value();
    std::vector<CompositionSource> sources;
    for (int k = 0; k < 2; ++k) {
      CompositionSource source;
      source.position = k;
      source.ref = "clip:" + std::to_string(clips_[k]);
      source.take_id = take_;
      source.clip_id = clips_[k];
      source.begin_frame = 40 * k;
      source.end_frame = 40 * k + 40;
      const Motion cut = extract_frames(parsed.motion, source.begin_frame, source.end_frame).value();
      source.motion_sha256 = motion_content_sha256(parsed.skeleton, cut).value();
      sources.push_back(source);
    }
    return library_->save_composition(name, recipe, sources).value();
  }
  std::filesystem::path path_;
  std::optional<Library> library_;
  int64_t take_ = 0;
  std::vector<int64_t> clips_;
};

TEST_F(SavedWorkTest, AHandMadeScoreMovesToTheNewClipOfItsFramesOrStaysWithItsClip) {
  ASSERT_TRUE(
      library_->save_score({ScoreOwner::Kind::Clip, clips_[0]}, one_symbol_score("hand a"), "imported: a.json"));
  ASSERT_TRUE(
      library_->save_score({ScoreOwner::Kind::Clip, clips_[1]}, one_symbol_score("hand b"), "imported: b.json"));
  ASSERT_TRUE(
      library_->save_score({ScoreOwner::Kind::Clip, clips_[2]}, one_symbol_score("slice"), "segmented from take 1"));
  // Frames 0-40 come back as a clip; 40-80 do not.
  auto replaced = library_->replace_clips_made_by(take_, "energy", energy_clips({{0, 40}, {40, 60}, {60, 120}}));
  ASSERT_TRUE(replaced) << replaced.error().message;
  EXPECT_EQ(replaced->replaced, 2);  // clips_[1] is kept
  ASSERT_EQ(replaced->scores.size(), 2u);
  const ScoreMove& kept = replaced->scores[0];
  EXPECT_EQ(kept.from_clip, clips_[1]);
  EXPECT_FALSE(kept.to_clip.has_value());
  EXPECT_EQ(kept.source, "imported: b.json");
  EXPECT_EQ(library_->get_clip(clips_[1]).value().method, "manual");
  EXPECT_EQ(library_->load_score({ScoreOwner::Kind::Clip, clips_[1]}).value()->title, "hand b");
  const ScoreMove& moved = replaced->scores[1];
  EXPECT_EQ(moved.from_clip, clips_[0]);
  ASSERT_TRUE(moved.to_clip.has_value());
  EXPECT_EQ(*moved.to_clip, replaced->ids[0]);
  auto score = library_->load_score({ScoreOwner::Kind::Clip, replaced->ids[0]}).value();
  ASSERT_TRUE(score.has_value());
  EXPECT_EQ(score->title, "hand a");
  EXPECT_EQ(score->clip_id, replaced->ids[0]);
  // The segmenter's slice went with its clip; nothing else holds a score.
  EXPECT_EQ(library_->list_scores().value().size(), 2u);
  // New ids only.
  for (int64_t id : replaced->ids) EXPECT_GT(id, clips_.back());
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(SavedWorkTest, ReplacingRefusesToOrphanAnUnpinnedCompositionUnlessAllowed) {
  const std::string recipe =
      R"({"format":"motionwave-recipe","version":2,"clips":[{"ref":"clip:)" + std::to_string(clips_[1]) + R"("}]})";
  ASSERT_TRUE(library_->save_composition("old", recipe));
  const int64_t pinned = save_pinned("new");
  const std::string before = library_->dump().value();
  auto refused = library_->replace_clips_made_by(take_, "energy", energy_clips({{0, 120}}));
  ASSERT_FALSE(refused);
  EXPECT_NE(
      refused.error().message.find("would orphan composition 1 (old), which names clip:" + std::to_string(clips_[1])),
      std::string::npos)
      << refused.error().message;
  EXPECT_EQ(library_->dump().value(), before);
  auto forced = library_->replace_clips_made_by(take_, "energy", energy_clips({{0, 120}}), true);
  ASSERT_TRUE(forced) << forced.error().message;
  ASSERT_EQ(forced->compositions.size(), 3u);  // "old" names one clip, the pinned "new" two
  EXPECT_FALSE(forced->compositions[0].pinned);
  EXPECT_TRUE(forced->compositions[1].pinned);
  EXPECT_EQ(forced->compositions[1].composition_id, pinned);
  // check: the unpinned reference dangles; the pinned one is sound.
  const auto problems = library_->check().value();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].what, "composition 1 (old) names clip:" + std::to_string(clips_[1]) +
                                  ", which is gone (it was saved without a pin)");
}

TEST_F(SavedWorkTest, CheckReportsAChangedPin) {
  const int64_t id = save_pinned("phrase");
  EXPECT_TRUE(library_->check().value().empty());
  EXPECT_EQ(library_->composition_sources(id).value().size(), 2u);
  test::raw_exec(path_,
                 "UPDATE composition_source SET motion_sha256 = '" + std::string(64, 'a') + "' WHERE position = 1");
  const auto problems = library_->check().value();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].what, "composition 1 (phrase), step 2 (clip:" + std::to_string(clips_[1]) +
                                  "): frames 40-80 of take 1 changed since it was saved");
}

TEST_F(SavedWorkTest, CheckReportsAScoreWhoseClipIsGone) {
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Clip, clips_[0]}, one_symbol_score("hand"), "imported: a.json"));
  test::raw_exec(path_, "PRAGMA foreign_keys = OFF; DELETE FROM clip WHERE id = " + std::to_string(clips_[0]));
  const auto problems = library_->check().value();
  bool named = false;
  for (const CheckProblem& problem : problems) {
    named |=
        problem.what.find("the clip or take " + std::to_string(clips_[0]) + " it notates is gone") != std::string::npos;
  }
  EXPECT_TRUE(named) << (problems.empty() ? "no problem" : problems[0].what);
}

TEST_F(SavedWorkTest, DeletionsRefuseWhileReferencedAndCascadeListingWhatGoes) {
  const int64_t composition = save_pinned("phrase");
  ASSERT_TRUE(library_->save_score({ScoreOwner::Kind::Clip, clips_[2]}, one_symbol_score("hand"), "imported: c.json"));
  const std::string before = library_->dump().value();
  auto take = library_->delete_take(take_, false);
  ASSERT_FALSE(take);
  EXPECT_NE(take.error().message.find("take 1 is still referenced by 3 clips, 1 score and composition 1 (phrase)"),
            std::string::npos)
      << take.error().message;
  auto clip = library_->delete_clip(clips_[2], false);
  ASSERT_FALSE(clip);
  EXPECT_NE(clip.error().message.find("still referenced by 1 score"), std::string::npos) << clip.error().message;
  EXPECT_FALSE(library_->delete_clip(999, false));
  EXPECT_FALSE(library_->delete_score(999));
  EXPECT_EQ(library_->dump().value(), before);

  // A pinned composition does not hold the clip it named.
  auto first = library_->delete_clip(clips_[0], false);
  ASSERT_TRUE(first) << first.error().message;
  ASSERT_EQ(first->notes.size(), 1u);
  EXPECT_NE(first->notes[0].find("keeps its pin"), std::string::npos);
  EXPECT_TRUE(library_->check().value().empty());

  auto cascaded = library_->delete_take(take_, true);
  ASSERT_TRUE(cascaded) << cascaded.error().message;
  const std::vector<std::string> expected{"composition 1 (phrase)",
                                          "score 1 of clip " + std::to_string(clips_[2]) + " (imported: c.json)",
                                          "clip " + std::to_string(clips_[1]) + " [40, 80) of take 1",
                                          "clip " + std::to_string(clips_[2]) + " [80, 120) of take 1",
                                          "take 1 with its original files, skeleton and motion"};
  EXPECT_EQ(cascaded->removed, expected);
  EXPECT_FALSE(library_->get_composition(composition));
  EXPECT_TRUE(library_->list_takes().value().empty());
  EXPECT_TRUE(library_->check().value().empty());
  EXPECT_TRUE(library_->search("a").value().empty());
}

TEST_F(SavedWorkTest, EditChangesTheCatalogueInOneTransaction) {
  const std::string original = library_->original_bytes(take_).value();
  TakeEdit edit;
  edit.dance = "Bean Setting";
  edit.performers = std::vector<std::string>{"A. Dancer", "B. Dancer"};
  edit.place = "Leeds";
  edit.add_tags = {"morris", "Morris", "stick"};
  auto changes = library_->edit_take(take_, edit);
  ASSERT_TRUE(changes) << changes.error().message;
  EXPECT_EQ(*changes,
            (std::vector<std::string>{"dance: \"\" -> \"Bean Setting\"", "performers: \"\" -> \"A. Dancer, B. Dancer\"",
                                      "place: \"\" -> \"Leeds\"", "tag added: morris", "tag added: stick"}));
  const TakeRecord take = library_->get_take(take_).value();
  EXPECT_EQ(take.dance_title, "Bean Setting");
  EXPECT_EQ(take.tags, (std::vector<std::string>{"morris", "stick"}));
  EXPECT_EQ(library_->search("Leeds").value().size(), 1u);
  EXPECT_EQ(library_->search("Bean").value().size(), 2u);  // the dance and its take
  EXPECT_TRUE(library_->original_bytes(take_).value() == original);
  EXPECT_TRUE(library_->check().value().empty());

  const std::string before = library_->dump().value();
  TakeEdit bad;
  bad.place = "York";
  bad.remove_tags = {"absent"};
  auto refused = library_->edit_take(take_, bad);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("take 1 has no tag \"absent\""), std::string::npos);
  TakeEdit bad_date;
  bad_date.date = "2024-02-30";
  EXPECT_FALSE(library_->edit_take(take_, bad_date));
  EXPECT_FALSE(library_->edit_take(99, edit));
  EXPECT_EQ(library_->dump().value(), before);
  TakeEdit untag;
  untag.remove_tags = {"MORRIS"};
  EXPECT_EQ(library_->edit_take(take_, untag).value(), std::vector<std::string>{"tag removed: MORRIS"});
}

}  // namespace
}  // namespace mw

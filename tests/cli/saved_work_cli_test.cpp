// Issue 12, "Saved work must not change", through the command with files from data/: a composition saved before
// any re-segmenting, editing or deletion exports byte-identical afterwards, or is refused by name; re-segmenting
// keeps a hand-notated clip score; delete refuses while something refers to a row, cascades on request; edit
// changes the catalogue and nothing else; check reports dangling and changed references.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/library_cli_support.h"
#include "common/test_data.h"
#include "db/library.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using mw::testing::data_path;
using mw::testing::RunResult;

class SavedWork : public mw::testing::ArchiveCliTest {
 protected:
  void SetUp() override {
    ArchiveCliTest::SetUp();
    ASSERT_EQ(run({"import", data_path("bvh/cmu05/005_02.bvh").string()}).status, 0);
    ASSERT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
    const nlohmann::json segmented = run_json({"segment", "take", "1"});
    ASSERT_GE(segmented["clips"].size(), 3u) << segmented.dump();
    for (const auto& clip : segmented["clips"]) clips_.push_back(clip["id"].get<int64_t>());
  }
  void raw_sql(const std::string& sql) { mw::testing::raw_sql(library_, sql); }
  // Exports composition `id` as BVH and its score; returns both files' bytes, "" for a refused export.
  std::pair<std::string, std::string> export_composition(int id, const std::string& name, RunResult* result = nullptr) {
    const RunResult ran =
        run({"export", "composition", std::to_string(id), "--out", name + ".bvh", "--score-out", name + ".json"});
    if (result) *result = ran;
    if (ran.status != 0) return {};
    return {read(dir_ / (name + ".bvh")), read(dir_ / (name + ".json"))};
  }
  std::vector<int64_t> clips_;
};

TEST_F(SavedWork, ACompositionExportsTheSameAfterResegmentingEditingAndDeleting) {
  // A hand-notated score on the second clip, then a composition of the first two clips.
  const std::string clip_b = std::to_string(clips_[1]);
  ASSERT_EQ(run({"laban", "generate", "clip", clip_b, "--out", "hand.json"}).status, 0);
  ASSERT_EQ(run({"laban", "import", "hand.json", "--clip", clip_b}).status, 0);
  const RunResult saved =
      run({"compose", "clip:" + std::to_string(clips_[0]), "clip:" + clip_b, "--save", "phrase", "--out", "saved.bvh"});
  ASSERT_EQ(saved.status, 0) << saved.err;
  const auto before = export_composition(1, "before");
  ASSERT_FALSE(before.first.empty());
  ASSERT_FALSE(before.second.empty());

  // Re-segmenting replaces every clip: new ids, none reused; the composition is pinned, so it is only reported.
  const nlohmann::json again = run_json({"segment", "take", "1", "--min-length", "0.8"});
  for (const auto& clip : again["clips"]) {
    EXPECT_GT(clip["id"].get<int64_t>(), *std::max_element(clips_.begin(), clips_.end())) << again.dump();
  }
  ASSERT_GE(again["compositions"].size(), 1u) << again.dump();
  EXPECT_EQ(again["compositions"][0]["name"], "phrase");
  EXPECT_TRUE(again["compositions"][0]["pinned"].get<bool>());
  // The hand-notated score survived: moved to a new clip of the same frames, or kept with its clip.
  ASSERT_EQ(again["scores"].size(), 1u) << again.dump();
  EXPECT_EQ(again["scores"][0]["source"], "imported: hand.json");
  EXPECT_EQ(again["scores"][0]["from_clip"], clips_[1]);

  // Editing the take and deleting an unrelated take change nothing the composition read.
  ASSERT_EQ(run({"edit", "take", "1", "--place", "Pittsburgh", "--tag", "walk", "--notes", "corrected"}).status, 0);
  ASSERT_EQ(run({"import", data_path("bvh/cmu05/005_06.bvh").string()}).status, 0);
  const RunResult deleted = run({"delete", "take", "2"});
  EXPECT_EQ(deleted.status, 0) << deleted.err;

  const auto after = export_composition(1, "after");
  EXPECT_TRUE(after.first == before.first) << "the BVH changed";
  EXPECT_TRUE(after.second == before.second) << "the score changed";
  const RunResult check = run({"check"});
  EXPECT_EQ(check.status, 0) << check.out;

  // Changing what it read (the take's skeleton, behind the library's back) makes the export refuse by name.
  raw_sql(
      "UPDATE skeleton SET json = replace(json, '\"name\":\"CC_Base_Hip\"', '\"name\":\"Pelvis\"') WHERE take_id = 1");
  RunResult refused;
  EXPECT_TRUE(export_composition(1, "changed", &refused).first.empty());
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("composition 1 (phrase)"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("changed since it was saved"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  const RunResult checked = run({"check"});
  EXPECT_EQ(checked.status, 1);
  EXPECT_NE(checked.out.find("composition 1 (phrase), step 1"), std::string::npos) << checked.out;
}

TEST_F(SavedWork, DeleteRefusesWhileReferencedAndCascadesOnRequest) {
  ASSERT_EQ(
      run({"compose", "clip:" + std::to_string(clips_[0]), "clip:" + std::to_string(clips_[1]), "--save", "phrase"})
          .status,
      0);
  const std::string dumped = dump();
  const RunResult refused = run({"delete", "take", "1"});
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("still referenced"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("composition 1 (phrase)"), std::string::npos) << refused.err;
  // The library refuses as Referenced; the command adds the flag that lifts it.
  EXPECT_NE(refused.err.find("; --cascade deletes them with it, listing each"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_EQ(dump(), dumped);
  // A clip with a score is refused too; a pinned composition does not hold its clip.
  const RunResult clip = run({"delete", "clip", std::to_string(clips_[0])});
  EXPECT_EQ(clip.status, 1);
  EXPECT_NE(clip.err.find("score"), std::string::npos) << clip.err;
  EXPECT_EQ(dump(), dumped);
  EXPECT_EQ(run({"delete", "take", "x"}).status, 2);
  EXPECT_EQ(run({"delete", "take", "99"}).status, 1);
  EXPECT_EQ(dump(), dumped);

  const nlohmann::json cascaded = run_json({"delete", "take", "1", "--cascade"});
  const std::string removed = cascaded["removed"].dump();
  EXPECT_NE(removed.find("composition 1 (phrase)"), std::string::npos) << removed;
  EXPECT_NE(removed.find("clip " + std::to_string(clips_[0])), std::string::npos) << removed;
  EXPECT_NE(removed.find("take 1 with its original files"), std::string::npos) << removed;
  EXPECT_EQ(run_json({"list", "takes"}).size(), 0u);
  EXPECT_EQ(run({"check"}).status, 0);
  // Ids are never handed out again: the next take is 2.
  const nlohmann::json imported = run_json({"import", data_path("bvh/cmu05/005_02.bvh").string()});
  EXPECT_NE(imported.dump().find("\"take\":2"), std::string::npos) << imported.dump();
}

TEST_F(SavedWork, SegmentRefusesToOrphanAnUnpinnedCompositionWithoutForce) {
  // A composition as schema 3 stored one: a recipe naming a clip, no pin.
  raw_sql(
      "INSERT INTO composition (name, recipe) VALUES ('old', '{\"format\":\"motionwave-recipe\",\"version\":2,"
      "\"clips\":[{\"ref\":\"clip:" +
      std::to_string(clips_[0]) + "\"}]}')");
  const std::string dumped = dump();
  const RunResult refused = run({"segment", "take", "1", "--min-length", "0.8"});
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("would orphan composition 1 (old)"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("; --force replaces the clips anyway"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_EQ(dump(), dumped);
  const RunResult forced = run({"segment", "take", "1", "--min-length", "0.8", "--force"});
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_NE(forced.err.find("composition 1 (old)"), std::string::npos) << forced.err;
  const RunResult check = run({"check"});
  EXPECT_EQ(check.status, 1);
  EXPECT_NE(check.out.find("composition 1 (old) names clip:" + std::to_string(clips_[0]) + ", which is gone"),
            std::string::npos)
      << check.out;
}

TEST_F(SavedWork, EditChangesTheCatalogueOnly) {
  const auto original_of_take_one = [&] {
    auto library = Library::open(library_, OpenMode::ReadOnly);
    if (!library) {
      ADD_FAILURE() << library.error().message;
      return std::string("cannot open");
    }
    auto bytes = library->original_bytes(1);
    if (!bytes) ADD_FAILURE() << bytes.error().message;
    return bytes ? *bytes : bytes.error().message;
  };
  const std::string original = original_of_take_one();
  const nlohmann::json edited = run_json({"edit", "take", "1", "--dance", "Walk study", "--performer", "Subject 5",
                                          "--date", "2003-06", "--tag", "solo", "--tag", "study"});
  EXPECT_EQ(edited["changes"].size(), 5u) << edited.dump();
  const nlohmann::json shown = run_json({"show", "take", "1"});
  EXPECT_NE(shown.dump().find("Walk study"), std::string::npos) << shown.dump();
  EXPECT_NE(shown.dump().find("Subject 5"), std::string::npos) << shown.dump();
  EXPECT_EQ(run_json({"search", "Subject"}).size(), 1u);
  const std::string dumped = dump();
  // Bad input: one line, exit 1, nothing changed.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--date", "2003-13"}, std::vector<std::string>{"--untag", "absent"},
        std::vector<std::string>{"--tag", " "}}) {
    std::vector<std::string> args{"edit", "take", "1"};
    args.insert(args.end(), bad.begin(), bad.end());
    const RunResult result = run(args);
    EXPECT_EQ(result.status, 1) << bad[0];
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(dump(), dumped) << bad[0];
  }
  // A date of the right shape with a day its month lacks was called the wrong shape; now the day is named.
  const RunResult day = run({"edit", "take", "1", "--date", "2012-02-30"});
  EXPECT_EQ(day.status, 1) << day.err;
  EXPECT_NE(day.err.find("date: \"2012-02-30\": day 30 is not in that month (2012-02 has 29 days)"), std::string::npos)
      << day.err;
  EXPECT_EQ(day.err.find("YYYY-MM-DD"), std::string::npos) << day.err;
  EXPECT_EQ(std::count(day.err.begin(), day.err.end(), '\n'), 1) << day.err;
  EXPECT_EQ(dump(), dumped);
  EXPECT_EQ(run({"edit", "take", "7", "--place", "x"}).status, 1);
  auto library = Library::open(library_, OpenMode::ReadOnly);
  ASSERT_TRUE(library);
  EXPECT_TRUE(original_of_take_one() == original);
  EXPECT_EQ(library->get_take(1).value().tags, (std::vector<std::string>{"solo", "study"}));
  EXPECT_TRUE(library->check().value().empty());
}

}  // namespace
}  // namespace mw

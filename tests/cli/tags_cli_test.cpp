// Tags and notes of takes and clips on the command line: `import --take-tag` and the manifest's take_tags column,
// `edit clip`, and `list` and `show` that print them.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "common/test_data.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::RunResult;
using nlohmann::json;

class TagsCli : public mw::testing::LibraryCliTest {};

TEST_F(TagsCli, ImportTagsTheTakeAndTheDanceApartAndListAndShowPrintThem) {
  const RunResult imported = run({"import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walking study",
                                  "--tag", "study", "--take-tag", "rehearsal", "--take-tag", "first cast"});
  ASSERT_EQ(imported.status, 0) << imported.err;
  const json take = run_json({"show", "take", "1"});
  EXPECT_EQ(take["tags"], json::array({"rehearsal", "first cast"}));
  const json dances = run_json({"list", "dances"});
  ASSERT_EQ(dances.size(), 1u);
  EXPECT_EQ(dances[0]["tags"], json::array({"study"}));

  const RunResult listed = run({"list", "takes"});
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_NE(listed.out.find("Walking study  tags: rehearsal, first cast\n"), std::string::npos) << listed.out;
  const RunResult shown = run({"show", "take", "1"});
  EXPECT_NE(shown.out.find("tags: [\"rehearsal\",\"first cast\"]\n"), std::string::npos) << shown.out;

  // The take's own tag is found, and ranked above the dance; the dance's tag finds the dance first.
  const json rehearsal = run_json({"search", "rehearsal"});
  ASSERT_EQ(rehearsal.size(), 1u);
  EXPECT_EQ(rehearsal[0]["kind"], "take");
  const json study = run_json({"search", "study"});
  ASSERT_GE(study.size(), 1u);
  EXPECT_EQ(study[0]["kind"], "dance");
}

TEST_F(TagsCli, AManifestsTakeTagsColumnTagsEachTake) {
  const std::filesystem::path manifest = dir_ / "catalogue.csv";
  std::ofstream(manifest) << "path,dance,take_tags\n"
                          << data_path("bvh/wspr/walk.bvh").string() << ",Walks,solo; warm-up\n";
  const RunResult imported = run({"import", "--manifest", manifest.string()});
  ASSERT_EQ(imported.status, 0) << imported.err;
  EXPECT_EQ(run_json({"show", "take", "1"})["tags"], json::array({"solo", "warm-up"}));
}

TEST_F(TagsCli, EditClipChangesItsLabelNotesAndTagsAndRefusesATakesFields) {
  ASSERT_EQ(run({"import", data_path("bvh/cmu05/005_02.bvh").string()}).status, 0);
  const json segmented = run_json({"segment", "take", "1", "--method", "energy"});
  ASSERT_GE(segmented["clips"].size(), 1u);
  const std::string clip = std::to_string(run_json({"list", "clips"})[0]["id"].get<int>());

  const json edited =
      run_json({"edit", "clip", clip, "--label", "opening turn", "--notes", "as notated", "--tag", "turn"});
  EXPECT_EQ(edited["clip"].get<int>(), std::stoi(clip));
  EXPECT_EQ(edited["changes"].size(), 3u) << edited.dump();
  const json shown = run_json({"show", "clip", clip});
  EXPECT_EQ(shown["label"], "opening turn");
  EXPECT_EQ(shown["notes"], "as notated");
  EXPECT_EQ(shown["tags"], json::array({"turn"}));
  const RunResult listed = run({"list", "clips"});
  EXPECT_NE(listed.out.find("opening turn  [energy]  tags: turn\n"), std::string::npos) << listed.out;

  // A take's field on a clip, and a clip's on a take: one usage line, exit 2, nothing changed.
  const RunResult wrong = run({"edit", "clip", clip, "--place", "Leeds"});
  EXPECT_EQ(wrong.status, 2);
  EXPECT_EQ(wrong.err, "motionwave: edit clip: --place applies to takes only\n");
  const RunResult label_on_take = run({"edit", "take", "1", "--label", "x"});
  EXPECT_EQ(label_on_take.status, 2);
  EXPECT_EQ(label_on_take.err, "motionwave: edit take: --label applies to clips only\n");
  const RunResult absent = run({"edit", "clip", clip, "--untag", "absent"});
  EXPECT_EQ(absent.status, 1);
  EXPECT_EQ(absent.err.rfind("motionwave: edit clip " + clip + ": ", 0), 0u) << absent.err;
  EXPECT_TRUE(absent.err.ends_with(": clip " + clip + " has no tag \"absent\"\n")) << absent.err;
  EXPECT_EQ(std::count(absent.err.begin(), absent.err.end(), '\n'), 1) << absent.err;
  EXPECT_EQ(run_json({"show", "clip", clip})["tags"], json::array({"turn"}));
}

}  // namespace
}  // namespace mw

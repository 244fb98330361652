// Queries and commands that say what they mean: `query laban` each moment once, `compose next` never offering the
// reference's own frames, `list compositions`, `show composition`, `export clip`, on the sample data.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::RunResult;
using nlohmann::json;

class CatalogueCli : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override {
    LibraryCliTest::SetUp();
    const RunResult imported = run({"import", data_path("bvh/cmu05/005_02.bvh").string()});  // take 1, 562 frames
    ASSERT_EQ(imported.status, 0) << imported.err;
  }
  // Segments take 1 (after its score is stored, so that every clip gets its slice); returns the clips.
  json segment_scored_take() {
    EXPECT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
    const json segmented = run_json({"segment", "take", "1"});
    EXPECT_GE(segmented["clips"].size(), 2u);
    return run_json({"list", "clips", "--take", "1"});
  }
};

// With the take's score and every clip's slice of it stored, the same moment was reported once per score; now once,
// in the take's time, with the clips that hold it.
TEST_F(CatalogueCli, QueryLabanReportsEachMomentOnceWithTakeAndClips) {
  const json clips = segment_scored_take();
  const json all = run_json({"query", "laban", "arm.right:forward", "-k", "1000"});
  ASSERT_GE(all.size(), 1u);
  std::set<std::pair<double, double>> spans;
  int in_clips = 0;
  for (const json& moment : all) {
    EXPECT_EQ(moment["take"], 1);
    EXPECT_EQ(moment["time_base"], "take");
    EXPECT_TRUE(spans.emplace(moment["begin_s"].get<double>(), moment["end_s"].get<double>()).second)
        << "reported twice: " << moment.dump();
    if (moment["clips"].empty()) {
      EXPECT_TRUE(moment["clip"].is_null()) << moment.dump();
      continue;
    }
    ++in_clips;
    EXPECT_FALSE(moment["clip"].is_null()) << moment.dump();
    EXPECT_GE(moment["scores"].size(), 2u) << moment.dump();  // the take's score and a clip's slice: one moment
    // A clip's time is the take's less the clip's start, cut to the clip: never before its first frame (a negative
    // begin_s was reported for a moment that began in the clip before) nor after its last.
    for (const json& clip : moment["clips"]) {
      double clip_begin_s = -1, clip_end_s = -1;
      for (const json& listed : clips) {
        if (listed["id"] != clip["id"]) continue;
        clip_begin_s = listed["begin_s"].get<double>();
        clip_end_s = listed["end_s"].get<double>();
      }
      ASSERT_GE(clip_begin_s, 0.0) << clip.dump();
      const double begin_s = clip["begin_s"].get<double>(), end_s = clip["end_s"].get<double>();
      EXPECT_NEAR(begin_s, std::max(moment["begin_s"].get<double>(), clip_begin_s) - clip_begin_s, 1e-9);
      EXPECT_NEAR(end_s, std::min(moment["end_s"].get<double>(), clip_end_s) - clip_begin_s, 1e-9);
      EXPECT_GE(begin_s, 0.0) << clip.dump();
      EXPECT_LE(begin_s, end_s) << clip.dump();
      EXPECT_LE(end_s, clip_end_s - clip_begin_s + 1e-9) << clip.dump();
    }
  }
  EXPECT_GE(in_clips, 1);
  const RunResult text = run({"query", "laban", "arm.right:forward", "-k", "1000"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find(std::to_string(all.size()) + " moment"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("times from the take's first frame"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("  clip "), std::string::npos) << text.out;
  // Every span is "B..E s", so that no minus sign can be read as the separator ("clip 22 at -2.13-0.12 s").
  const std::regex line(R"(take \d+  \d+\.\d\d\.\.\d+\.\d\d s(  clip \d+ at \d+\.\d\d\.\.\d+\.\d\d s)"
                        R"((, clip \d+ at \d+\.\d\d\.\.\d+\.\d\d s)*)?)");
  std::istringstream lines(text.out);
  size_t moments = 0;
  for (std::string row; std::getline(lines, row);) {
    if (row.rfind("take ", 0) != 0) continue;
    ++moments;
    EXPECT_TRUE(std::regex_match(row, line)) << row;
    EXPECT_EQ(row.find('-'), std::string::npos) << row;
  }
  EXPECT_EQ(moments, all.size());
}

// `--performer` needed the full name; part of it, in any case, now finds the takes when no one has that name.
TEST_F(CatalogueCli, ListTakesByPartOfAPerformersName) {
  ASSERT_EQ(run({"import", data_path("bvh/cmu05/005_06.bvh").string(), "--performer", "CMU subject 5"}).status, 0);
  ASSERT_EQ(run({"import", data_path("bvh/wspr/walk.bvh").string(), "--performer", "CMU"}).status, 0);
  const json part = run_json({"list", "takes", "--performer", "SUBJECT 5"});
  ASSERT_EQ(part.size(), 1u) << part.dump();
  EXPECT_EQ(part[0]["id"], 2);
  const json exact = run_json({"list", "takes", "--performer", "cmu"});  // "CMU" has the name: only that take
  ASSERT_EQ(exact.size(), 1u) << exact.dump();
  EXPECT_EQ(exact[0]["id"], 3);
  EXPECT_TRUE(run_json({"list", "takes", "--performer", "subject 6"}).empty());
  const json clips = run_json({"list", "clips", "--performer", "subject"});
  EXPECT_TRUE(clips.is_array());
}

TEST_F(CatalogueCli, ComposeNextNeverOffersTheReferencesOwnFrames) {
  const json clips = segment_scored_take();
  ASSERT_GE(clips.size(), 3u);
  const json reference = clips[1];
  const json report = run_json({"compose", "next", "clip:" + std::to_string(reference["id"].get<int>()), "-k", "50"});
  ASSERT_GE(report["next"].size(), 1u);
  for (const json& next : report["next"]) {
    const std::string ref = next["ref"];
    EXPECT_NE(ref, "take:1");
    for (const json& clip : clips) {
      if (ref != "clip:" + std::to_string(clip["id"].get<int>())) continue;
      const bool overlaps = clip["begin_frame"].get<int>() < reference["end_frame"].get<int>() &&
                            reference["begin_frame"].get<int>() < clip["end_frame"].get<int>();
      EXPECT_FALSE(overlaps) << ref << " overlaps the reference " << reference.dump();
    }
  }
}

TEST_F(CatalogueCli, ListAndShowCompositions) {
  EXPECT_EQ(run_json({"list", "compositions"}).size(), 0u);
  const RunResult none = run({"list", "compositions"});
  EXPECT_NE(none.out.find("0 compositions"), std::string::npos) << none.out;
  const json saved = run_json({"compose", "take:1:0-240", "take:1:300-562", "--save", "two halves"});
  const int id = saved["composition"].get<int>();
  const json list = run_json({"list", "compositions"});
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], id);
  EXPECT_EQ(list[0]["name"], "two halves");
  EXPECT_EQ(list[0]["refs"], (json{"take:1:0-240", "take:1:300-562"}));
  const RunResult text = run({"list", "compositions"});
  EXPECT_NE(text.out.find("two halves  take:1:0-240 + take:1:300-562"), std::string::npos) << text.out;

  const json shown = run_json({"show", "composition", std::to_string(id)});
  EXPECT_EQ(shown["name"], "two halves");
  ASSERT_EQ(shown["clips"].size(), 2u);
  EXPECT_EQ(shown["clips"][0]["ref"], "take:1:0-240");
  EXPECT_EQ(shown["clips"][1]["join"]["join"], "fixed");  // stored pinned
  const RunResult shown_text = run({"show", "composition", std::to_string(id)});
  EXPECT_NE(shown_text.out.find("name: two halves"), std::string::npos) << shown_text.out;
  const RunResult missing = run({"show", "composition", "9"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("no composition with id 9"), std::string::npos) << missing.err;
}

TEST_F(CatalogueCli, ExportClipWritesItsFramesInEveryMotionFormat) {
  const json clips = segment_scored_take();
  const json clip = clips[0];
  const std::string id = std::to_string(clip["id"].get<int>());
  const int frames = clip["end_frame"].get<int>() - clip["begin_frame"].get<int>();
  const json bvh = run_json({"export", "clip", id, "--out", "clip.bvh"});
  EXPECT_EQ(bvh["frames"], frames);
  auto read = read_skeleton_motion(dir_ / "clip.bvh");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->motion.frame_count, frames);
  // --range counts from the clip's first frame.
  const json part = run_json({"export", "clip", id, "--out", "part.bvh", "--range", "5:15"});
  EXPECT_EQ(part["frames"], 10);
  const json standard = run_json({"export", "clip", id, "--skeleton", "standard", "--out", "std.bvh"});
  EXPECT_EQ(standard["frames"], frames);
  EXPECT_TRUE(standard["retargeted"].is_string());
  const json glb = run_json({"export", "clip", id, "--format", "glb", "--body", "stick", "--out", "clip.glb"});
  EXPECT_EQ(glb["frames"], frames);
  const RunResult past_end =
      run({"export", "clip", id, "--out", "x.bvh", "--range", "0:" + std::to_string(frames + 1)});
  EXPECT_EQ(past_end.status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.bvh"));
}

}  // namespace
}  // namespace mw

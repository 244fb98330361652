// The laban commands and `query laban`, end to end on the sample data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "laban/native_json.h"
#include "laban/score_file.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::run_motionwave;
using mw::testing::RunResult;
using nlohmann::json;

class LabanCli : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override {
    LibraryCliTest::SetUp();
    const RunResult imported = run({"import", data_path("bvh/cmu05/005_02.bvh").string(), "--json"});
    ASSERT_EQ(imported.status, 0) << imported.err;
  }
};

TEST_F(LabanCli, GeneratesAWholeBodyScoreFromARealTakeAndStoresIt) {
  const RunResult generated = run({"laban", "generate", "take", "1", "--save", "--json"});
  ASSERT_EQ(generated.status, 0) << generated.err;
  const json report = json::parse(generated.out);
  EXPECT_GT(report["symbols"].get<int>(), 20);
  EXPECT_NEAR(report["duration_s"].get<double>(), 562 / 60.0, 0.5);
  ASSERT_FALSE(report["score"].is_null());

  const std::filesystem::path out = dir_ / "take1.json";
  ASSERT_EQ(run({"laban", "export", "take", "1", "--out", out.string()}).status, 0);
  auto score = read_score_file(out);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_EQ(static_cast<int>(score->symbols.size()), report["symbols"].get<int>());
  bool has_support = false, has_arm = false, has_leg_or_body = false;
  for (const Symbol& symbol : score->symbols) {
    has_support |= is_support(symbol.part);
    has_arm |= is_arm(symbol.part);
    has_leg_or_body |= is_leg_gesture(symbol.part) || symbol.part == BodyPart::BodyLeft;
  }
  EXPECT_TRUE(has_support);
  EXPECT_TRUE(has_arm);
  EXPECT_TRUE(has_leg_or_body);

  // The same symbols can be found again through the symbol table.
  const Symbol& first_arm =
      *std::find_if(score->symbols.begin(), score->symbols.end(), [](const Symbol& s) { return is_arm(s.part); });
  const std::string term = std::string(body_part_name(first_arm.part)) + ":" +
                           std::string(direction_name(first_arm.direction)) + ":" +
                           std::string(level_name(first_arm.level));
  const RunResult found = run({"query", "laban", term, "--json"});
  ASSERT_EQ(found.status, 0) << found.err;
  const json hits = json::parse(found.out);
  ASSERT_GE(hits.size(), 1u);
  EXPECT_EQ(hits[0]["take"], 1);
  EXPECT_TRUE(hits[0]["clip"].is_null());
  bool covers = false;
  for (const json& hit : hits) {
    covers |= hit["begin_s"].get<double>() <= first_arm.start_s + 1e-6 &&
              hit["end_s"].get<double>() >= first_arm.end_s() - 1e-6;
  }
  EXPECT_TRUE(covers) << term;
}

TEST_F(LabanCli, ImportsExportsAndRendersAScore) {
  const std::string file = data_path("laban/labanotationsuite/scores/Ges01_wavehand.total.json").string();
  ASSERT_EQ(run({"laban", "import", file, "--take", "1"}).status, 0);
  const std::filesystem::path back = dir_ / "back.json";
  ASSERT_EQ(run({"laban", "export", "take", "1", "--out", back.string(), "--format", "labanotationsuite"}).status, 0);
  auto original = read_score_file(file);
  auto exported = read_score_file(back);
  ASSERT_TRUE(original.ok() && exported.ok());
  EXPECT_EQ(exported->symbols.size(), original->symbols.size());
  const std::filesystem::path svg = dir_ / "staff.svg";
  const RunResult rendered = run({"laban", "render", "take", "1", "--out", svg.string(), "--from", "0", "--to", "3"});
  ASSERT_EQ(rendered.status, 0) << rendered.err;
  const std::string text = *read_file_bytes(svg);
  EXPECT_EQ(text.rfind("<?xml", 0) == 0 || text.rfind("<svg", 0) == 0, true);
  EXPECT_NE(text.find("class=\"symbol\""), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
}

TEST_F(LabanCli, GeneratesLabanotationSuiteJsonFromAKinectCapture) {
  const std::filesystem::path out = dir_ / "ges01.json";
  const RunResult generated =
      run({"laban", "generate", "--file", data_path("laban/labanotationsuite/kinect/Ges01_wavehand.csv").string(),
           "--format", "labanotationsuite", "--out", out.string()});
  ASSERT_EQ(generated.status, 0) << generated.err;
  auto score = read_score_file(out);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_GT(score->symbols.size(), 10u);
}

TEST_F(LabanCli, ConvertsAnLedDuetAndSaysWhatWasDropped) {
  const std::string lbn = data_path("laban/lbn/mw_duet_turns.lbn").string();
  const std::filesystem::path native = dir_ / "duet.json", suite = dir_ / "duet.ls.json";
  const RunResult whole = run({"laban", "convert", lbn, "--out", native.string()});
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_NE(whole.out.find("nothing dropped"), std::string::npos) << whole.out;
  auto back = read_score_file(native);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->dancers.size(), 2u);
  EXPECT_EQ(back->title, "Duet with turns");
  const RunResult lossy =
      run({"laban", "convert", native.string(), "--out", suite.string(), "--format", "labanotationsuite", "--json"});
  ASSERT_EQ(lossy.status, 0) << lossy.err;
  const json report = json::parse(lossy.out);
  std::string dropped;
  for (const auto& line : report["dropped"]) dropped += line.get<std::string>() + "\n";
  EXPECT_NE(dropped.find("support.left symbols"), std::string::npos) << dropped;
  EXPECT_NE(dropped.find("dancers after the first"), std::string::npos) << dropped;
  EXPECT_NE(dropped.find("marks"), std::string::npos) << dropped;
  EXPECT_TRUE(read_score_file(suite).ok());
  const RunResult bad = run({"laban", "convert", lbn, "--out", suite.string(), "--format", "lbn"});
  EXPECT_EQ(bad.status, 2);
}

TEST_F(LabanCli, RenderCountsOnlyWhatItDrawsAndWritesPng) {
  const std::string lbn = data_path("laban/lbn/mw_duet_turns.lbn").string();
  const std::filesystem::path svg = dir_ / "duet.svg";
  const RunResult whole = run({"laban", "render", "--file", lbn, "--out", svg.string(), "--json"});
  ASSERT_EQ(whole.status, 0) << whole.err;
  const int all = json::parse(whole.out)["symbols"].get<int>();
  EXPECT_GT(all, 5);
  const RunResult part =
      run({"laban", "render", "--file", lbn, "--out", svg.string(), "--from", "0", "--to", "1", "--json", "--force"});
  ASSERT_EQ(part.status, 0) << part.err;
  EXPECT_LT(json::parse(part.out)["symbols"].get<int>(), all);
  if (std::system("command -v rsvg-convert > /dev/null 2>&1") != 0) GTEST_SKIP() << "rsvg-convert not installed";
  const std::filesystem::path png = dir_ / "duet.png";
  const RunResult picture = run({"laban", "render", "--file", lbn, "--out", png.string()});
  ASSERT_EQ(picture.status, 0) << picture.err;
  const std::string bytes = *read_file_bytes(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

// Past the end of the score there is nothing to draw: an empty staff was written with exit 0. Now one line naming
// the score's length, and no file.
TEST_F(LabanCli, RenderFromPastTheEndIsRefusedNamingTheScoresLength) {
  const std::string lbn = data_path("laban/lbn/mw_duet_turns.lbn").string();
  const std::filesystem::path svg = dir_ / "late.svg";
  const RunResult late = run({"laban", "render", "--file", lbn, "--out", svg.string(), "--from", "100"});
  EXPECT_EQ(late.status, 1) << late.err;
  EXPECT_NE(late.err.find("--from 100 s is at or past the end of the score, which lasts "), std::string::npos)
      << late.err;
  EXPECT_EQ(std::count(late.err.begin(), late.err.end(), '\n'), 1) << late.err;
  EXPECT_FALSE(std::filesystem::exists(svg));
  ASSERT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
  const RunResult stored = run({"laban", "render", "take", "1", "--out", svg.string(), "--from", "9.5"});
  EXPECT_EQ(stored.status, 1) << stored.err;  // the take lasts 562 / 60 = 9.37 s, its score no longer
  EXPECT_NE(stored.err.find("--from 9.5 s is at or past the end of the score, which lasts "), std::string::npos)
      << stored.err;
  EXPECT_FALSE(std::filesystem::exists(svg));
}

// `--every 0` was accepted and ignored (key poses at limb rests, as without it); a count of frames must be >= 1.
TEST_F(LabanCli, GenerateEveryMustBeAPositiveNumberOfFrames) {
  for (const char* every : {"0", "-3"}) {
    const RunResult refused = run({"laban", "generate", "take", "1", "--every", every, "--save"});
    EXPECT_EQ(refused.status, 2) << every << ": " << refused.err;
    EXPECT_NE(refused.err.find(std::string("--every ") + every + ": give a whole number of frames >= 1"),
              std::string::npos)
        << refused.err;
  }
  EXPECT_EQ(run({"laban", "export", "take", "1", "--out", (dir_ / "none.json").string()}).status, 1);  // not saved
  const RunResult every_30 = run({"laban", "generate", "take", "1", "--every", "30", "--json"});
  EXPECT_EQ(every_30.status, 0) << every_30.err;
}

// Segmenting a take with a score gives every clip its slice of the score.
TEST_F(LabanCli, SegmentedClipsGetTheirSliceOfTheTakesScore) {
  ASSERT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
  const RunResult segmented = run({"segment", "take", "1", "--json"});
  ASSERT_EQ(segmented.status, 0) << segmented.err;
  const json report = json::parse(segmented.out);
  ASSERT_GE(report["clips"].size(), 2u);
  EXPECT_EQ(report["scored"].get<size_t>(), report["clips"].size());
  const json clip = report["clips"][1];
  const std::filesystem::path out = dir_ / "clip.json";
  const std::string id = std::to_string(clip["id"].get<int64_t>());
  ASSERT_EQ(run({"laban", "export", "clip", id, "--out", out.string()}).status, 0);
  auto slice = read_score_file(out);
  ASSERT_TRUE(slice.ok()) << slice.error().message;
  const double clip_s = (clip["end_frame"].get<int>() - clip["begin_frame"].get<int>()) / 60.0;
  ASSERT_FALSE(slice->symbols.empty());
  for (const Symbol& symbol : slice->symbols) {
    EXPECT_GE(symbol.start_s, 0.0);
    EXPECT_LE(symbol.end_s(), clip_s + 1e-6);
  }
}

TEST_F(LabanCli, BadInputGetsOneClearMessage) {
  const RunResult no_score = run({"laban", "export", "take", "1", "--out", (dir_ / "x.json").string()});
  EXPECT_EQ(no_score.status, 1);
  EXPECT_NE(no_score.err.find("take 1 has no score"), std::string::npos) << no_score.err;
  const RunResult bad_query = run({"query", "laban", "arm.right:fwd"});
  EXPECT_EQ(bad_query.status, 2);
  EXPECT_NE(bad_query.err.find("query:1:11: unknown direction 'fwd'"), std::string::npos) << bad_query.err;
  const RunResult no_target = run({"laban", "generate"});
  EXPECT_EQ(no_target.status, 2);
  const RunResult missing_take = run({"laban", "generate", "take", "9"});
  EXPECT_EQ(missing_take.status, 1);
  const std::filesystem::path broken = dir_ / "broken.json";
  std::ofstream(broken) << "{\"format\": \"motionwave-laban\", \"version\": 1, \"symbols\": [";
  const RunResult bad_file = run({"laban", "import", broken.string(), "--take", "1"});
  EXPECT_EQ(bad_file.status, 1);
  EXPECT_NE(bad_file.err.find("broken.json"), std::string::npos) << bad_file.err;
}

// The hardening issue: the viewer drew a clip's staff cut from its take's score while `laban render clip ID` and
// `laban export clip ID` said "clip ID has no score" for every clip made before its take's score. One rule for both
// (workflow::find_item_score): the clip's own score, else its take's cut to the clip, which a note says.
TEST_F(LabanCli, AClipMadeBeforeItsTakesScoreIsGivenTheTakesScoreCut) {
  const RunResult segmented = run({"segment", "take", "1", "--json"});
  ASSERT_EQ(segmented.status, 0) << segmented.err;
  const json clips = json::parse(segmented.out)["clips"];
  ASSERT_GE(clips.size(), 2u);
  const std::string id = std::to_string(clips[1]["id"].get<int64_t>());
  const RunResult none = run({"laban", "export", "clip", id, "--out", (dir_ / "none.json").string()});
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("clip " + id + " has no score, nor has its take 1"), std::string::npos) << none.err;

  ASSERT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
  const std::filesystem::path cut = dir_ / "cut.json";
  const RunResult exported = run({"laban", "export", "clip", id, "--out", cut.string()});
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_NE(exported.err.find("note: clip " + id + " has no score of its own; this is its take 1's score cut"),
            std::string::npos)
      << exported.err;
  const RunResult rendered = run({"laban", "render", "clip", id, "--out", (dir_ / "cut.svg").string()});
  ASSERT_EQ(rendered.status, 0) << rendered.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "cut.svg"));

  // The cut is the slice segmenting a scored take stores for the same clip.
  const RunResult again = run({"segment", "take", "1", "--force", "--json"});
  ASSERT_EQ(again.status, 0) << again.err;
  const json new_clips = json::parse(again.out)["clips"];
  ASSERT_EQ(new_clips.size(), clips.size());
  ASSERT_EQ(new_clips[1]["begin_frame"], clips[1]["begin_frame"]);
  const std::filesystem::path slice_file = dir_ / "slice.json";
  const std::string new_id = std::to_string(new_clips[1]["id"].get<int64_t>());
  const RunResult own = run({"laban", "export", "clip", new_id, "--out", slice_file.string()});
  ASSERT_EQ(own.status, 0) << own.err;
  EXPECT_EQ(own.err.find("note:"), std::string::npos) << own.err;
  auto from_cut = read_score_file(cut);
  auto from_slice = read_score_file(slice_file);
  ASSERT_TRUE(from_cut.ok() && from_slice.ok());
  ASSERT_FALSE(from_cut->symbols.empty());
  ASSERT_EQ(from_cut->symbols.size(), from_slice->symbols.size());
  for (size_t k = 0; k < from_cut->symbols.size(); ++k) {
    EXPECT_NEAR(from_cut->symbols[k].start_s, from_slice->symbols[k].start_s, 1e-6) << k;
    EXPECT_EQ(from_cut->symbols[k].part, from_slice->symbols[k].part) << k;
  }
}

// A 100,000-bar score to PNG held 981 MB for 22 s and then failed with rsvg-convert's three lines: now the
// picture's size is checked from the layout first, and a part of the same score still renders.
TEST_F(LabanCli, AScoreTooLongForOnePngIsRefusedBeforeItIsDrawn) {
  auto score = read_score_file(data_path("laban/lbn/mw_duet_turns.lbn"));
  ASSERT_TRUE(score.ok()) << score.error().message;
  ASSERT_FALSE(score->symbols.empty());
  // 40,000 bars more (a score lasts at most 24 hours; these bars are 1 s): 5,000 columns of 8 bars side by side.
  score->symbols.back().start_s += 40000 * score->bar_duration_s();
  const std::filesystem::path long_score = dir_ / "long.json";
  std::ofstream(long_score) << write_native_json(*score);
  const std::filesystem::path png = dir_ / "long.png";
  const RunResult refused = run({"laban", "render", "--file", long_score.string(), "--out", png.string()});
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("laban render: the staff would be a "), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("a PNG is at most 32767 px a side"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(png));
  const RunResult part =
      run({"laban", "render", "--file", long_score.string(), "--out", png.string(), "--from", "0", "--to", "20"});
  EXPECT_EQ(part.status, 0) << part.err;
  EXPECT_TRUE(std::filesystem::exists(png));
  // As SVG the whole of it is written.
  EXPECT_EQ(run({"laban", "render", "--file", long_score.string(), "--out", (dir_ / "long.svg").string()}).status, 0);
}

}  // namespace
}  // namespace mw

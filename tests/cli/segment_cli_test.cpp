// `motionwave segment`, `motionwave segment evaluate` and `motionwave import --segment`, run as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "db/library.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::run_motionwave;
using mw::testing::RunResult;
using nlohmann::json;

class SegmentCli : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override { LibraryCliTest::SetUp(); }
  void import(const std::string& relative) {
    const RunResult result = run({"import", data_path(relative).string()});
    ASSERT_EQ(result.status, 0) << result.err;
  }
  std::vector<ClipRecord> clips(int64_t take) {
    auto library = Library::open(library_, OpenMode::MustExist);
    EXPECT_TRUE(library.ok());
    if (!library) return {};
    ClipFilter filter;
    filter.take_id = take;
    auto list = library->list_clips(filter);
    EXPECT_TRUE(list.ok());
    return list.ok() ? *list : std::vector<ClipRecord>{};
  }
  std::string dump() {
    auto library = Library::open(library_, OpenMode::MustExist);
    if (!library) return {};
    auto text = library->dump();
    return text.ok() ? *text : std::string();
  }
};

TEST_F(SegmentCli, WritesClipsThatCoverTheTake) {
  import("bvh/cmu05/005_02.bvh");
  const json report = run_json({"segment", "take", "1"});
  EXPECT_EQ(report["take"], 1);
  EXPECT_EQ(report["method"], "energy");
  ASSERT_FALSE(report["boundaries"].empty());
  ASSERT_EQ(report["clips"].size(), report["boundaries"].size() + 1);
  int begin = 0;
  for (size_t i = 0; i < report["clips"].size(); ++i) {
    const json& clip = report["clips"][i];
    EXPECT_TRUE(clip["id"].is_number_integer());
    EXPECT_EQ(clip["begin_frame"], begin);
    if (i < report["boundaries"].size()) {
      EXPECT_EQ(clip["end_frame"], report["boundaries"][i]["frame"]);
      EXPECT_NEAR(report["boundaries"][i]["time_s"].get<double>(), clip["end_frame"].get<int>() / 60.0, 1e-9);
    }
    begin = clip["end_frame"];
  }
  EXPECT_EQ(begin, 562);
  const auto stored = clips(1);
  ASSERT_EQ(stored.size(), report["clips"].size());
  EXPECT_EQ(stored[0].label, "005_02 #1");
  EXPECT_EQ(stored[0].method, "energy");
  const json parameters = json::parse(stored[0].parameters_json);
  EXPECT_EQ(parameters["method"], "energy");
  EXPECT_EQ(parameters["min_length_s"], 0.4);
}

TEST_F(SegmentCli, ResegmentingReplacesItsOwnClipsAndKeepsManualOnes) {
  import("bvh/cmu05/005_06.bvh");
  {
    auto library = Library::open(library_, OpenMode::MustExist);
    ASSERT_TRUE(library.ok());
    ClipSpec manual;
    manual.begin_frame = 10;
    manual.end_frame = 200;
    manual.label = "cartwheel, by hand";
    ASSERT_TRUE(library->add_clip(1, manual).ok());
  }
  const json first = run_json({"segment", "take", "1"});
  auto ranges = [&] {
    std::vector<std::tuple<int, int, std::string, std::string>> out;
    for (const ClipRecord& clip : clips(1)) out.emplace_back(clip.begin_frame, clip.end_frame, clip.label, clip.method);
    return out;
  };
  const auto after_first = ranges();
  ASSERT_EQ(after_first.size(), first["clips"].size() + 1);
  const json second = run_json({"segment", "take", "1"});
  EXPECT_EQ(second["replaced"], first["clips"].size());
  EXPECT_EQ(second["boundaries"], first["boundaries"]);
  EXPECT_EQ(ranges(), after_first);  // same clips, not twice as many
  // The other method's clips come beside them; the manual clip stays through all of it.
  const json ppca = run_json({"segment", "take", "1", "--method", "ppca"});
  EXPECT_EQ(ppca["replaced"], 0);
  EXPECT_EQ(clips(1).size(), after_first.size() + ppca["clips"].size());
  int manual = 0;
  for (const ClipRecord& clip : clips(1)) manual += clip.method == "manual" && clip.label == "cartwheel, by hand";
  EXPECT_EQ(manual, 1);
}

TEST_F(SegmentCli, DryRunWritesNothing) {
  import("bvh/cmu05/005_11.bvh");
  const std::string before = dump();
  const json report =
      run_json({"segment", "take", "1", "--dry-run", "--method", "ppca", "--min-length", "1", "--max-length", "2.5"});
  EXPECT_EQ(report["dry_run"], true);
  EXPECT_EQ(report["parameters"]["max_length_s"], 2.5);
  ASSERT_GE(report["clips"].size(), 2u);  // 4.9 s in units of at most 2.5 s
  for (const json& clip : report["clips"]) {
    EXPECT_TRUE(clip["id"].is_null());
    EXPECT_LE(clip["end_frame"].get<int>() - clip["begin_frame"].get<int>(), 150);
    EXPECT_GE(clip["end_frame"].get<int>() - clip["begin_frame"].get<int>(), 60);
  }
  EXPECT_EQ(dump(), before);
  const RunResult text = run({"segment", "take", "1", "--dry-run"});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("dry run: nothing written"), std::string::npos) << text.out;
}

TEST_F(SegmentCli, EvaluatesCmu86_01AgainstItsLabels) {
  import("amc/cmu86/86_01.amc");
  const std::string labels = data_path("amc/cmu86/86_01.segments.csv").string();
  const json score = run_json({"segment", "evaluate", "take", "1", "--labels", labels, "--method", "ppca"});
  EXPECT_EQ(score["labelled"], 6);
  EXPECT_GE(score["f1"].get<double>(), 0.85);
  ASSERT_EQ(score["matches"].size(), 6u);
  EXPECT_EQ(score["matches"][0]["band"], json({500, 600}));
  const RunResult text = run({"segment", "evaluate", "take", "1", "--labels", labels, "--method", "ppca"});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("precision"), std::string::npos);
  EXPECT_TRUE(clips(1).empty());  // evaluation writes nothing
}

// A labels file of two trials, each the take of its name: CMU 86_01's labels and 131_03 labelled as one unit.
TEST_F(SegmentCli, EvaluatesEveryTrialOfALabelsFile) {
  import("amc/cmu86/86_01.amc");
  import("bvh/cmu131/131_03.bvh");
  const std::filesystem::path labels = dir_ / "two_trials.csv";
  std::ofstream(labels) << mw::testing::read_data_file("amc/cmu86/86_01.segments.csv")
                        << "131_03,1,start-hop-stop,1,1102,1102,1102\n";
  const json report = run_json({"segment", "evaluate", "trials", "--labels", labels.string(), "--method", "ppca"});
  ASSERT_EQ(report["trials"].size(), 2u);
  EXPECT_EQ(report["trials"][0]["trial"], "86_01");
  EXPECT_EQ(report["trials"][0]["take"], 1);
  EXPECT_EQ(report["trials"][0]["labelled"], 6);
  EXPECT_EQ(report["trials"][1]["trial"], "131_03");
  EXPECT_EQ(report["trials"][1]["take"], 2);
  EXPECT_EQ(report["trials"][1]["labelled"], 0);
  const json& overall = report["overall"];
  EXPECT_EQ(overall["trials"], 2);
  EXPECT_EQ(overall["labelled"], 6);
  EXPECT_EQ(overall["detected"].get<int>(),
            report["trials"][0]["detected"].get<int>() + report["trials"][1]["detected"].get<int>());
  EXPECT_EQ(overall["hits"], report["trials"][0]["hits"]);
  EXPECT_GE(report["trials"][0]["f1"].get<double>(), 0.9);
  const RunResult text = run({"segment", "evaluate", "trials", "--labels", labels.string(), "--method", "ppca"});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("trial 131_03"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("overall (2 trials)"), std::string::npos) << text.out;

  // One take of a file of several trials: the trial of its name.
  const json one = run_json({"segment", "evaluate", "take", "1", "--labels", labels.string(), "--method", "ppca"});
  EXPECT_EQ(one["trial"], "86_01");
  EXPECT_EQ(one["labelled"], 6);

  const std::filesystem::path unknown = dir_ / "unknown.csv";
  std::ofstream(unknown) << "trial,segment,label,start_frame,end_frame\nnobody,1,walk,1,100\n";
  const RunResult missing = run({"segment", "evaluate", "trials", "--labels", unknown.string()});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("no take named 'nobody'"), std::string::npos) << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  EXPECT_EQ(run({"segment", "evaluate", "trials", "3", "--labels", labels.string()}).status, 2);
}

// A trial whose take is not in the library stopped the evaluation there, giving no figures for the trials after
// it; now the others are evaluated and the missing ones are listed at the end, exit 1.
TEST_F(SegmentCli, EvaluatingTrialsListsTheMissingOnesAfterTheOthersFigures) {
  import("amc/cmu86/86_01.amc");
  import("bvh/cmu131/131_03.bvh");
  const std::filesystem::path labels = dir_ / "three_trials.csv";
  std::ofstream(labels) << mw::testing::read_data_file("amc/cmu86/86_01.segments.csv")
                        << "not_imported,1,walk,1,100,100,100\n"
                        << "131_03,1,start-hop-stop,1,1102,1102,1102\n";
  const RunResult result =
      run({"segment", "evaluate", "trials", "--labels", labels.string(), "--method", "ppca", "--json"});
  EXPECT_EQ(result.status, 1) << result.err;
  const json report = json::parse(result.out);
  ASSERT_EQ(report["trials"].size(), 2u) << report.dump();
  EXPECT_EQ(report["trials"][0]["trial"], "86_01");
  EXPECT_EQ(report["trials"][1]["trial"], "131_03");  // after the missing one
  EXPECT_EQ(report["missing"], json::array({"not_imported"}));
  EXPECT_EQ(report["overall"]["trials"], 2);
  EXPECT_NE(result.err.find("no take named 'not_imported'"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("1 of 3 trials not evaluated"), std::string::npos) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;

  const RunResult text = run({"segment", "evaluate", "trials", "--labels", labels.string(), "--method", "ppca"});
  EXPECT_EQ(text.status, 1) << text.err;
  EXPECT_NE(text.out.find("trial 86_01"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("trial 131_03"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("overall (2 trials)"), std::string::npos) << text.out;
  EXPECT_NE(text.err.find("no take named 'not_imported'"), std::string::npos) << text.err;
}

TEST_F(SegmentCli, ImportSegmentsEachTake) {
  const json report = run_json({"import", data_path("amc/cmu86/86_01.amc").string(), "--segment", "ppca"});
  ASSERT_EQ(report["imported"].size(), 1u);
  EXPECT_EQ(report["imported"][0]["clips"], 7);
  const auto stored = clips(1);
  ASSERT_EQ(stored.size(), 7u);
  EXPECT_EQ(stored[0].method, "ppca");
  EXPECT_EQ(run({"import", data_path("amc/cmu86/86_01.amc").string(), "--segment", "kmeans"}).status, 2);
}

TEST_F(SegmentCli, BadInputGivesOneClearLine) {
  import("bvh/cmu05/005_02.bvh");
  RunResult result = run({"segment", "take", "9"});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("no take"), std::string::npos) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_NE(result.err.find("9"), std::string::npos) << result.err;

  result = run({"segment", "take", "1", "--min-length", "2", "--max-length", "3"});
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.err.find("--max-length"), std::string::npos) << result.err;

  const std::filesystem::path bad = dir_ / "bad.csv";
  std::ofstream(bad) << "trial,segment,label,start_frame,end_frame\n86_01,1,walk,1,550\n86_01,2,jump,551,five\n";
  result = run({"segment", "evaluate", "take", "1", "--labels", bad.string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("bad.csv:3:"), std::string::npos) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;

  result = run({"segment", "evaluate", "take", "1", "--labels", data_path("amc/cmu86/86_01.segments.csv").string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("4579 frames"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("562"), std::string::npos) << result.err;

  EXPECT_EQ(run({"segment", "evaluate", "take", "1"}).status, 2);  // --labels is required
  EXPECT_EQ(run({"segment", "clip", "1"}).status, 2);
  EXPECT_EQ(run({"segment"}).status, 2);
}

}  // namespace
}  // namespace mw

// Importing marker files (data/c3d: Qualisys, Vicon, the truncated Optotrak; a Qualisys TSV export) as marker takes:
// the original kept byte for byte, gaps filled and marked (or kept with --no-fill), the summary line, show's
// markers, gaps, events and derivation links, list's mark; bad files and options refused with one line.
#include <gtest/gtest.h>

#include "cli/library_cli_support.h"
#include "motion/bvh.h"
#include "motion/c3d.h"

namespace mw::testing {
namespace {

class MarkerImportCliTest : public ArchiveCliTest {
 protected:
  nlohmann::json import_json(const std::vector<std::string>& args) {
    std::vector<std::string> command = {"import"};
    command.insert(command.end(), args.begin(), args.end());
    const nlohmann::json document = run_json(command);
    EXPECT_EQ(document["imported"].size(), 1u) << document.dump();
    return document["imported"].empty() ? nlohmann::json() : document["imported"][0];
  }
  // Sums of every marker's missing and filled frames in show take ID --json.
  std::pair<int, int> missing_and_filled(const nlohmann::json& shown) {
    int missing = 0, filled = 0;
    for (const auto& marker : shown["marker_list"]) {
      missing += marker["missing_frames"].get<int>();
      filled += marker["filled_frames"].get<int>();
    }
    return {missing, filled};
  }
};

TEST_F(MarkerImportCliTest, QualisysBecomesAMarkerTakeWithItsOriginalAndEvents) {
  const RunResult imported = run({"import", data_path("c3d/Qualisys.c3d").string(), "--dance", "Gait study"});
  ASSERT_EQ(imported.status, 0) << imported.err;
  EXPECT_NE(imported.out.find("imported marker take 1: Qualisys.c3d (C3D, 55 markers, 340 frames at 200 fps; gaps: "
                              "0 filled, 0 left"),
            std::string::npos)
      << imported.out;
  const nlohmann::json shown = run_json({"show", "take", "1"});
  EXPECT_EQ(shown["kind"], "marker");
  EXPECT_EQ(shown["markers"], 55);
  EXPECT_EQ(shown["joints"], 0);
  EXPECT_EQ(shown["frames"], 340);
  EXPECT_EQ(shown["frame_rate"], 200.0);
  EXPECT_EQ(shown["format"], "c3d");
  EXPECT_EQ(shown["marker_format"], "C3D");
  EXPECT_EQ(shown["dance"], "Gait study");
  ASSERT_EQ(shown["events"].size(), 7u);
  EXPECT_EQ(shown["events"][0]["label"], "LHS");
  EXPECT_NEAR(shown["events"][0]["time_s"].get<double>(), 3.59 - 704.0 / 200.0, 1e-6);
  ASSERT_EQ(shown["marker_list"].size(), 55u);
  EXPECT_EQ(shown["marker_list"][0]["name"], "L_IAS");
  EXPECT_EQ(missing_and_filled(shown), std::make_pair(0, 0));  // every sample of the file is measured
  EXPECT_TRUE(shown["derived_from"].is_null());
  const RunResult original = run({"export", "take", "1", "--format", "original", "--out", (dir_ / "q.c3d").string()});
  ASSERT_EQ(original.status, 0) << original.err;
  EXPECT_TRUE(read(dir_ / "q.c3d") == read_data_file("c3d/Qualisys.c3d"));
  // The same bytes again are skipped; the list marks the marker take.
  const nlohmann::json again = run_json({"import", data_path("c3d/Qualisys.c3d").string()});
  EXPECT_EQ(again["skipped"].size(), 1u);
  const RunResult list = run({"list", "takes"});
  EXPECT_NE(list.out.find("[marker take: C3D, 55 markers]"), std::string::npos) << list.out;
  const RunResult check = run({"check"});
  EXPECT_EQ(check.status, 0) << check.out << check.err;
}

TEST_F(MarkerImportCliTest, ViconsGapsAreFilledAndMarkedFilledOrKeptWithNoFill) {
  const nlohmann::json filled = import_json({data_path("c3d/Vicon.c3d").string()});
  EXPECT_EQ(filled["kind"], "marker");
  EXPECT_EQ(filled["markers"], 51);
  EXPECT_EQ(filled["frames"], 580);
  const nlohmann::json& fill = filled["gap_fill"];
  EXPECT_TRUE(fill["filled"].get<bool>());
  EXPECT_EQ(fill["max_spline_gap_s"], 0.25);
  EXPECT_GT(fill["gaps_filled"].get<int>(), 0);
  EXPECT_EQ(fill["gaps_filled"].get<int>() + fill["gaps_left"].get<int>(), fill["gaps"].get<int>());
  const nlohmann::json shown = run_json({"show", "take", "1"});
  const auto [missing, filled_frames] = missing_and_filled(shown);
  // The reader finds 305 missing samples: each is now filled or still missing, none passed off as measured.
  EXPECT_EQ(missing + filled_frames, 305);
  EXPECT_EQ(filled_frames, fill["spline_samples"].get<int>() + fill["cluster_samples"].get<int>());
  EXPECT_EQ(missing, fill["missing_samples"].get<int>());
  EXPECT_GT(filled_frames, 0);
  // Daphnee:LASTC misses frames 118 to 120 (0.03 s): a short gap between measured frames, filled by the spline.
  const auto& lastc = shown["marker_list"][48];
  EXPECT_EQ(lastc["name"], "Daphnee:LASTC");
  EXPECT_GE(lastc["filled_frames"].get<int>(), 3);

  // With --no-fill, in another library, every gap stays missing.
  library_ = (dir_ / "kept.db").string();
  const nlohmann::json kept = import_json({data_path("c3d/Vicon.c3d").string(), "--no-fill"});
  EXPECT_FALSE(kept["gap_fill"]["filled"].get<bool>());
  EXPECT_EQ(kept["gap_fill"]["gaps_left"], fill["gaps"]);
  EXPECT_EQ(kept["gap_fill"]["missing_samples"], 305);
  EXPECT_EQ(missing_and_filled(run_json({"show", "take", "1"})), std::make_pair(305, 0));
  const RunResult text = run({"import", data_path("c3d/Qualisys.c3d").string(), "--no-fill"});
  EXPECT_NE(text.out.find("gaps: 0 kept (--no-fill)"), std::string::npos) << text.out;
}

TEST_F(MarkerImportCliTest, AQualisysTsvExportIsAMarkerTakeToo) {
  const nlohmann::json imported =
      import_json({(std::filesystem::path(MW_TESTS_DIR) / "corpus/qualisys_tsv/qualisys_first40.tsv").string()});
  EXPECT_EQ(imported["format"], "Qualisys TSV");
  EXPECT_EQ(imported["markers"], 55);
  EXPECT_EQ(imported["frames"], 40);
  const nlohmann::json shown = run_json({"show", "take", "1"});
  EXPECT_EQ(shown["format"], "tsv");
  EXPECT_EQ(shown["marker_list"][0]["name"], "L_IAS");
}

TEST_F(MarkerImportCliTest, BadFilesAndOptionsAreRefusedWithOneLineAndChangeNothing) {
  ASSERT_EQ(run({"import", data_path("c3d/Qualisys.c3d").string()}).status, 0);
  before_ = dump();
  expect_one_line_refusal(run({"import", data_path("c3d/Optotrak.c3d").string()}), {"Optotrak.c3d", "offset"});
  expect_one_line_refusal(run({"import", data_path("c3d/Vicon.c3d").string(), "--markerset", "no-such-set"}),
                          {"no-such-set", "neither a shipped set"});
  const RunResult both = run({"import", data_path("c3d/Vicon.c3d").string(), "--no-fill", "--max-gap", "0.1"});
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--no-fill keeps every gap"), std::string::npos) << both.err;
  const RunResult negative = run({"import", data_path("c3d/Vicon.c3d").string(), "--max-gap", "-1"});
  EXPECT_EQ(negative.status, 2) << negative.err;
  EXPECT_EQ(dump(), before_);
}

TEST_F(MarkerImportCliTest, ABagKeepsAMarkerTakeAndItsGapFilling) {
  ASSERT_EQ(run({"import", data_path("c3d/Vicon.c3d").string(), "--max-gap", "0.1"}).status, 0);
  const nlohmann::json shown = run_json({"show", "take", "1"});
  const RunResult exported = run({"export", "bag", "take", "1", "--out", (dir_ / "vicon-bag").string()});
  ASSERT_EQ(exported.status, 0) << exported.err;
  library_ = (dir_ / "restored.db").string();
  ASSERT_EQ(run_motionwave({"--library", library_, "init"}, dir_).status, 0);
  const RunResult restored = run({"import", "bag", (dir_ / "vicon-bag").string()});
  ASSERT_EQ(restored.status, 0) << restored.err;
  const nlohmann::json again = run_json({"show", "take", "1"});
  EXPECT_EQ(again["kind"], "marker");
  EXPECT_EQ(again["sha256"], shown["sha256"]);
  EXPECT_EQ(again["gap_fill"], shown["gap_fill"]);
  EXPECT_EQ(again["gap_fill"]["max_spline_gap_s"], 0.1);
  EXPECT_EQ(again["marker_list"], shown["marker_list"]);
  EXPECT_EQ(run({"check"}).status, 0);
}

TEST_F(MarkerImportCliTest, ShowNamesTheDerivationEitherWay) {
  ASSERT_EQ(run({"init"}).status, 0);
  {
    // The marker take as import stores it, and a solved take standing in for the solver (`solve`): any skeleton
    // motion, derived through the library.
    auto library = Library::open(library_, OpenMode::MustExist);
    ASSERT_TRUE(library) << library.error().message;
    const std::string qualisys = read_data_file("c3d/Qualisys.c3d");
    auto capture = read_c3d(qualisys, "Qualisys.c3d");
    ASSERT_TRUE(capture) << capture.error().message;
    ASSERT_TRUE(library->import_marker_take({}, "Qualisys.c3d", qualisys, *capture, {"C3D", "{}"}));
    auto motion = read_bvh(read_data_file("bvh/cmu05/005_02.bvh"), "005_02.bvh");
    ASSERT_TRUE(motion) << motion.error().message;
    auto derived = library->add_derived_take(1, *motion, R"({"marker_set":"cast"})", R"({"rms_mm":9.5})");
    ASSERT_TRUE(derived) << derived.error().message;
    ASSERT_EQ(derived->take_id, 2);
  }
  const RunResult source = run({"show", "take", "1"});
  EXPECT_NE(source.out.find("\nsolved as take 2\n"), std::string::npos) << source.out;
  const RunResult solved = run({"show", "take", "2"});
  EXPECT_NE(solved.out.find("\nsolved from marker take 1\n"), std::string::npos) << solved.out;
  const nlohmann::json shown = run_json({"show", "take", "2"});
  EXPECT_EQ(shown["kind"], "skeleton");
  EXPECT_EQ(shown["name"], "Qualisys.solved.bvh");
  EXPECT_EQ(shown["derived_from"]["take"], 1);
  EXPECT_EQ(shown["derived_from"]["method"], "marker-solve");
  EXPECT_EQ(shown["derived_from"]["parameters"]["marker_set"], "cast");
  EXPECT_EQ(run_json({"show", "take", "1"})["derived_takes"][0]["take"], 2);
}

}  // namespace
}  // namespace mw::testing

// The motionwave command end to end, on the sample data: what a user sees and what the library then holds.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/library_cli_support.h"
#include "common/test_data.h"
#include "db/library.h"
#include "motion/bvh.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::run_motionwave;
using mw::testing::RunResult;
using nlohmann::json;

class Cli : public mw::testing::ArchiveCliTest {};

TEST_F(Cli, ImportsFoldersAndReportsEachTake) {
  const json report = run_json({"import", data_path("bvh/cmu05").string(), "--dance", "Modern dance study", "--genre",
                                "modern", "--performer", "CMU subject 5", "--tag", "pirouette"});
  ASSERT_EQ(report["imported"].size(), 3u);
  EXPECT_TRUE(report["skipped"].empty());
  EXPECT_TRUE(report["failed"].empty());
  for (const json& take : report["imported"]) {
    EXPECT_EQ(take["frame_rate"].get<double>(), 60.0);
    EXPECT_EQ(take["joints"].get<int>(), 100);
  }
  EXPECT_EQ(report["imported"][0]["name"], "005_02.bvh");
  EXPECT_EQ(report["imported"][0]["frames"], 562);

  const json takes = run_json({"list", "takes"});
  ASSERT_EQ(takes.size(), 3u);
  for (const char* key :
       {"id", "name", "dance", "frames", "frame_rate", "duration_s", "joints", "height_m", "sha256"}) {
    EXPECT_TRUE(takes[0].contains(key)) << key;
  }
  EXPECT_EQ(takes[0]["dance"], "Modern dance study");
  EXPECT_NEAR(takes[0]["duration_s"].get<double>(), 562 / 60.0, 1e-9);
  EXPECT_EQ(run_json({"list", "takes", "--genre", "ballet"}).size(), 0u);
  EXPECT_EQ(run_json({"list", "takes", "--performer", "CMU subject 5"}).size(), 3u);
}

TEST_F(Cli, ReimportOfTheSameBytesIsSkipped) {
  const std::string walk = data_path("bvh/wspr/walk.bvh").string();
  ASSERT_EQ(run_json({"import", walk})["imported"].size(), 1u);
  const std::string before = dump();
  const json again = run_json({"import", walk});
  EXPECT_TRUE(again["imported"].empty());
  ASSERT_EQ(again["skipped"].size(), 1u);
  EXPECT_NE(again["skipped"][0]["reason"].get<std::string>().find("same bytes as take 1"), std::string::npos);
  EXPECT_EQ(dump(), before);
}

TEST_F(Cli, GlobalOptionsWorkAfterTheCommandAndFromTheEnvironment) {
  ASSERT_EQ(run({"init"}).status, 0);
  const RunResult after = run_motionwave({"list", "takes", "--json", "--library", library_}, dir_);
  EXPECT_EQ(after.status, 0) << after.err;
  EXPECT_EQ(json::parse(after.out).size(), 0u);
  const RunResult from_env =
      run_motionwave({"list", "takes"}, dir_, "MOTIONWAVE_LIBRARY=" + mw::testing::shell_quote(library_));
  EXPECT_EQ(from_env.status, 0) << from_env.err;
  EXPECT_NE(from_env.out.find("0 takes"), std::string::npos);
}

TEST_F(Cli, ABrokenFileFailsWithItsLineAndChangesNothing) {
  ASSERT_EQ(run_json({"import", data_path("bvh/wspr/walk.bvh").string()})["imported"].size(), 1u);
  const std::string before = dump();
  const std::filesystem::path corpus = std::filesystem::path(MW_TESTS_DIR) / "corpus/bvh";
  for (const char* name : {"truncated_motion.bvh", "nan_value.bvh", "missing_brace.bvh", "binary.bvh", "empty.bvh"}) {
    const json report = run_json({"import", (corpus / name).string()}, 1);
    ASSERT_EQ(report["failed"].size(), 1u) << name;
    const std::string error = report["failed"][0]["error"];
    EXPECT_NE(error.find(name), std::string::npos) << error;
    EXPECT_TRUE(report["imported"].empty());
    EXPECT_EQ(dump(), before) << name;
  }
  // Text mode: one line on standard error naming file and line.
  const RunResult text = run({"import", (corpus / "non_numeric.bvh").string()});
  EXPECT_EQ(text.status, 1);
  EXPECT_NE(text.err.find("non_numeric.bvh:189:"), std::string::npos) << text.err;
  EXPECT_EQ(dump(), before);
}

TEST_F(Cli, GoodFilesAreImportedBesideAFailingOne) {
  const std::filesystem::path folder = dir_ / "mixed";
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(data_path("bvh/wspr/walk.bvh"), folder / "a_walk.bvh");
  std::filesystem::copy_file(std::filesystem::path(MW_TESTS_DIR) / "corpus/bvh/fewer_frames.bvh", folder / "b_bad.bvh");
  std::filesystem::copy_file(data_path("bvh/cmu131/131_03.bvh"), folder / "c_hop.bvh");
  const json report = run_json({"import", folder.string()}, 1);
  EXPECT_EQ(report["imported"].size(), 2u);
  ASSERT_EQ(report["failed"].size(), 1u);
  EXPECT_NE(report["failed"][0]["error"].get<std::string>().find("'Frames:' says 6 frames, found 4"),
            std::string::npos);
}

// Files of other kinds are named as such (not read as BVH), and a folder that yields nothing is a failure.
TEST_F(Cli, FilesOfUnknownKindsAreNamedAndAnEmptyFolderFails) {
  const std::filesystem::path folder = dir_ / "others";
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(data_path("bvh/wspr/walk.bvh"), folder / "walk.trc");
  std::filesystem::copy_file(data_path("laban/labanotationsuite/kinect/Ges01_wavehand.csv"), folder / "wave.csv");
  for (const char* name : {"walk.trc", "wave.csv"}) {
    const RunResult single = run({"import", (folder / name).string()});
    EXPECT_EQ(single.status, 1) << name;
    EXPECT_EQ(single.err.find("HIERARCHY"), std::string::npos) << single.err;
    EXPECT_NE(single.err.find("BVH (.bvh)"), std::string::npos) << single.err;
  }
  EXPECT_NE(run({"import", (folder / "wave.csv").string()}).err.find("joint positions only"), std::string::npos);
  const RunResult whole = run({"import", folder.string()});
  EXPECT_EQ(whole.status, 1) << whole.out;
  EXPECT_NE(whole.err.find("no motion file to import (2 file(s) of other kinds"), std::string::npos) << whole.err;
  EXPECT_NE(whole.out.find("0 imported, 0 skipped, 1 failed"), std::string::npos) << whole.out;
}

TEST_F(Cli, ExportOriginalGivesTheBytesBackAndBvhTheMotion) {
  const std::filesystem::path amc = data_path("amc/cmu86/86_01.amc");
  const json report = run_json({"import", amc.string(), "--performer", "CMU subject 86"});
  ASSERT_EQ(report["imported"].size(), 1u);
  const std::string id = std::to_string(report["imported"][0]["take"].get<int64_t>());
  const std::filesystem::path original = dir_ / "copy.amc";
  ASSERT_EQ(run({"export", "take", id, "--out", original.string(), "--format", "original"}).status, 0);
  EXPECT_EQ(*read_file_bytes(original), *read_file_bytes(amc));

  const std::filesystem::path bvh = dir_ / "86_01.bvh";
  const RunResult exported = run({"export", "take", id, "--out", bvh.string(), "--range", "100:220"});
  ASSERT_EQ(exported.status, 0) << exported.err;
  auto parsed = read_skeleton_motion(bvh);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->motion.frame_count, 120);
  EXPECT_DOUBLE_EQ(parsed->motion.frame_rate, 120.0);
  EXPECT_EQ(parsed->skeleton.joint_count(), report["imported"][0]["joints"].get<int>());

  EXPECT_EQ(run({"export", "take", id, "--out", bvh.string(), "--range", "300:200"}).status, 1);
  EXPECT_EQ(run({"export", "take", "99", "--out", bvh.string()}).status, 1);
  EXPECT_EQ(run({"export", "take", "x", "--out", bvh.string()}).status, 2);
}

TEST_F(Cli, SearchFindsByTitleTagAndPerformerAndSurvivesHostileText) {
  ASSERT_EQ(run_json({"import", data_path("bvh/cmu05/005_11.bvh").string(), "--dance", "Sideways steps", "--tag",
                      "pirouette", "--performer", "Subject Five"})["imported"]
                .size(),
            1u);
  ASSERT_EQ(run_json({"import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk"})["imported"].size(), 1u);
  EXPECT_GE(run_json({"search", "pirouette"}).size(), 1u);
  EXPECT_GE(run_json({"search", "Five"}).size(), 1u);
  const json walk = run_json({"search", "walk"});
  ASSERT_GE(walk.size(), 1u);
  for (const json& hit : walk) EXPECT_NE(hit["title"], "Sideways steps");
  EXPECT_EQ(run_json({"search", "pirou\"ette AND (OR"}).size(), 0u);
  EXPECT_GE(run_json({"search", "pirou*"}).size(), 1u);
}

TEST_F(Cli, CheckFindsACorruptedMotionBlob) {
  ASSERT_EQ(run_json({"import", data_path("bvh/wspr/walk.bvh").string()})["imported"].size(), 1u);
  const json sound = run_json({"check"});
  EXPECT_TRUE(sound["ok"].get<bool>());
  // Corrupt the stored motion behind the library's back.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(library_.c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  const int rc =
      sqlite3_exec(db, "UPDATE motion SET data = substr(data, 1, length(data) - 16)", nullptr, nullptr, &message);
  EXPECT_EQ(rc, SQLITE_OK) << (message ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
  const json broken = run_json({"check"}, 1);
  EXPECT_FALSE(broken["ok"].get<bool>());
  ASSERT_GE(broken["problems"].size(), 1u);
  EXPECT_EQ(broken["problems"][0]["take"], 1);
  // Each problem line names its subject once: it read "take 1: take 1 (walk.bvh): ...".
  const RunResult text = run({"check"});
  EXPECT_EQ(text.status, 1);
  std::istringstream lines(text.out);
  size_t problem_lines = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" problem") != std::string::npos && line.find(" found") != std::string::npos) continue;
    if (line.rfind("fixity: ", 0) == 0) continue;  // the fixity summary that ends every check
    ++problem_lines;
    EXPECT_EQ(line.rfind("take 1 (walk.bvh): ", 0), 0u) << line;
    EXPECT_EQ(line.find("take 1", 1), std::string::npos) << line;
  }
  EXPECT_EQ(problem_lines, broken["problems"].size()) << text.out;
}

// A take's text damaged into invalid UTF-8 behind the library's back (issue 29): check names the row and column,
// and `--json list takes`, which died with "internal error: [json.exception.type_error.316] invalid UTF-8 byte",
// writes the bad byte as U+FFFD and exits 0.
TEST_F(Cli, TextDamagedIntoInvalidUtf8IsNamedByCheckAndStillListed) {
  ASSERT_EQ(run_json({"import", data_path("bvh/wspr/walk.bvh").string(), "--place", "Osaka"})["imported"].size(), 1u);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(library_.c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, "UPDATE take SET place = CAST(x'4f73616bff61' AS TEXT) WHERE id = 1", nullptr,
                              nullptr, &message);
  EXPECT_EQ(rc, SQLITE_OK) << (message ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
  const RunResult listed = run({"--json", "list", "takes"});
  EXPECT_EQ(listed.status, 0) << listed.err;
  EXPECT_EQ(listed.err, "");
  const json takes = json::parse(listed.out, nullptr, false);
  ASSERT_TRUE(takes.is_array()) << listed.out;
  ASSERT_EQ(takes.size(), 1u);
  EXPECT_EQ(takes[0]["place"],
            "Osak\xEF\xBF\xBD"
            "a");
  const json checked = run_json({"check"}, 1);
  const json expected = {{"take", 1}, {"problem", "take 1: place is not valid UTF-8 (byte 4)"}};
  EXPECT_NE(std::find(checked["problems"].begin(), checked["problems"].end(), expected), checked["problems"].end())
      << checked.dump();
}

TEST_F(Cli, ImportsAManifestWithPerRowFields) {
  const std::filesystem::path manifest = dir_ / "catalogue.csv";
  std::ofstream(manifest) << "path,dance,genre,performer,date,tags,unit\n"
                          << mw::testing::data_path("bvh/wspr/walk.bvh").string()
                          << ",\"Walk, slow\",gait,Anna;Ben,2004-05-06,walk;demo,cmu\n"
                          << mw::testing::data_path("bvh/cmu131/131_03.bvh").string() << ",Hop,,,,,\n";
  const json report = run_json({"import", "--manifest", manifest.string(), "--licence", "CMU terms"});
  ASSERT_EQ(report["imported"].size(), 2u) << report.dump();
  const json takes = run_json({"list", "takes"});
  ASSERT_EQ(takes.size(), 2u);
  EXPECT_EQ(takes[0]["dance"], "Walk, slow");
  EXPECT_EQ(takes[0]["performers"], json::array({"Anna", "Ben"}));
  EXPECT_EQ(takes[0]["date"], "2004-05-06");
  EXPECT_EQ(takes[0]["licence"], "CMU terms");
  EXPECT_EQ(takes[1]["dance"], "Hop");
  const json dances = run_json({"list", "dances"});
  ASSERT_EQ(dances.size(), 2u);

  // A column that looks like a misspelt known one is refused; any other is a local field (docs/archival.md).
  std::ofstream(dir_ / "bad.csv") << "path,perfomer\nx.bvh,red\n";
  const RunResult bad = run({"import", "--manifest", (dir_ / "bad.csv").string()});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("bad.csv:1: unknown column 'perfomer': did you mean 'performer'?"), std::string::npos)
      << bad.err;
}

TEST_F(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run({"import", "--unit", "furlong", data_path("bvh/wspr/walk.bvh").string()}).status, 2);
  EXPECT_EQ(run({"show", "take", "-3"}).status, 2);
  EXPECT_EQ(run({"list", "everything"}).status, 2);
  const RunResult missing = run({"import", (dir_ / "nope.bvh").string()});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("no such file or folder"), std::string::npos);
}

}  // namespace
}  // namespace mw

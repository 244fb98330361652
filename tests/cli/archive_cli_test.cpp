// Issue 12, as a user meets it on the command line: the crash reproductions of the mutation runs, manifests from
// spreadsheets, and a mistyped --library.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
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

class ArchiveCli : public mw::testing::ArchiveCliTest {
 protected:
  void SetUp() override {
    ArchiveCliTest::SetUp();
    ASSERT_EQ(run({"import", data_path("bvh/wspr/walk.bvh").string()}).status, 0);
    before_ = dump();
  }
};

// The mutation runs' first crash: a BVH whose Frame Time is tiny or huge made `laban generate --file` overflow an
// int in the key-pose windows (SIGSEGV) or run out of memory.
TEST_F(ArchiveCli, LabanGenerateOnAMutatedFrameTimeIsOneLine) {
  const std::string walk = read(data_path("bvh/wspr/walk.bvh"));
  const size_t at = walk.find("Frame Time:");
  ASSERT_NE(at, std::string::npos);
  // The error names the file and the Frame Time line.
  const std::string where =
      "mutated.bvh:" + std::to_string(1 + std::count(walk.begin(), walk.begin() + static_cast<long>(at), '\n')) + ":";
  for (const std::string value : {"1e-12", "0.00000001", "1e12", "4294967296", "-0.0083", "0"}) {
    std::string text = walk;
    text.replace(at, text.find('\n', at) - at, "Frame Time: " + value);
    write(dir_ / "mutated.bvh", text);
    const RunResult result = run({"laban", "generate", "--file", "mutated.bvh", "--out", "score.json"});
    SCOPED_TRACE(value);
    expect_one_line_refusal(result, {where, "frame"});
    EXPECT_FALSE(fs::exists(dir_ / "score.json"));
  }
}

// The second: an AMC frame number near 2^31 overflowed a signed int while importing (UBSan caught it).
TEST_F(ArchiveCli, AnAmcFrameNumberNearTwoToThe31IsOneLineOnImport) {
  std::string amc = read(data_path("amc/cmu86/86_01.amc"));
  amc.erase(std::remove(amc.begin(), amc.end(), '\r'), amc.end());  // CMU writes CRLF; the reader takes either
  // Keep the header and the first two frames, renumbered 2147483647 and 2147483648.
  const size_t first = amc.find("\n1\n");
  const size_t third = amc.find("\n3\n");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(third, std::string::npos);
  std::string text = amc.substr(0, third + 1);
  text.replace(text.find("\n2\n", first), 3, "\n2147483648\n");
  text.replace(first, 3, "\n2147483647\n");
  write(dir_ / "86_near.amc", text);
  fs::copy_file(data_path("amc/cmu86/86.asf"), dir_ / "86.asf");
  const RunResult result = run({"import", "86_near.amc"});
  expect_one_line_refusal(result, {"86_near.amc", "frame number"});
}

// The third: a LabanotationSuite score with a huge start time made `laban render --file` run past 30 s and 1.6 GB.
// The span is bounded (24 hours) before anything is drawn.
TEST_F(ArchiveCli, AHugeStartTimeIsRefusedBeforeDrawing) {
  std::string text = read(data_path("laban/labanotationsuite/library/go.json"));
  const std::string needle = "\"start time\": [\n                \"";
  size_t at = text.rfind(needle);
  ASSERT_NE(at, std::string::npos) << text.substr(0, 400);
  at += needle.size();
  text.replace(at, text.find('"', at) - at, "99999999999999");
  write(dir_ / "huge start.json", text);
  const auto started = std::chrono::steady_clock::now();
  const RunResult result = run({"laban", "render", "--file", "huge start.json", "--out", "staff.svg"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  expect_one_line_refusal(result, {"huge start.json", "24 hours"});
  EXPECT_FALSE(fs::exists(dir_ / "staff.svg"));
  EXPECT_LT(seconds, 20.0);  // refused after reading, not after drawing: about 0.1 s; generous for loaded machines
}

// A manifest saved by a spreadsheet as "CSV UTF-8": a byte order mark, and headers as the archivist typed them.
TEST_F(ArchiveCli, AManifestWithAByteOrderMarkAndCapitalisedHeadersImports) {
  fs::copy_file(data_path("bvh/cmu131/131_03.bvh"), dir_ / "hop.bvh");
  write(dir_ / "catalogue.csv",
        "\xEF\xBB\xBFPath,Dance,PERFORMER,Licence\r\nhop.bvh,Start hop stop,CMU subject 131,CMU\r\n");
  const RunResult result = run({"import", "--manifest", "catalogue.csv", "--json"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto takes = run_json({"list", "takes"});
  ASSERT_TRUE(takes.is_array());
  bool found = false;
  for (const auto& take : takes) {
    if (take.dump().find("Start hop stop") != std::string::npos) {
      found = true;
      EXPECT_NE(take.dump().find("CMU subject 131"), std::string::npos) << take.dump();
    }
  }
  EXPECT_TRUE(found) << takes.dump();
}

// An AMC take exports whole: the .amc and the .asf it was read with, under their own names.
TEST_F(ArchiveCli, AnAmcTakeExportsWholeIntoAFolder) {
  const fs::path amc = data_path("amc/cmu86/86_01.amc");
  const auto report = run_json({"import", amc.string()});
  ASSERT_EQ(report["imported"].size(), 1u) << report.dump();
  const std::string id = std::to_string(report["imported"][0]["take"].get<int64_t>());
  before_ = dump();
  fs::create_directories(dir_ / "out");
  const RunResult whole = run({"export", "take", id, "--format", "original", "--out", (dir_ / "out").string() + "/"});
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_EQ(read(dir_ / "out/86_01.amc"), read(amc));
  EXPECT_EQ(read(dir_ / "out/86.asf"), read(data_path("amc/cmu86/86.asf")));
  // Again: the files exist, so --force is needed, and nothing is half-written without it.
  EXPECT_EQ(run({"export", "take", id, "--format", "original", "--out", (dir_ / "out").string()}).status, 1);
  EXPECT_EQ(run({"export", "take", id, "--format", "original", "--out", (dir_ / "out").string(), "--force"}).status, 0);
  // A single file named as the other format is refused, not an .amc written under an ASF's name.
  const RunResult asf = run({"export", "take", id, "--format", "original", "--out", "x.asf"});
  expect_one_line_refusal(asf, {"x.asf", "give a folder (--out DIR/)"});
  EXPECT_FALSE(fs::exists(dir_ / "x.asf"));
  // So is a name of another export format: this is not a BVH.
  const RunResult bvh = run({"export", "take", id, "--format", "original", "--out", "x.bvh"});
  expect_one_line_refusal(bvh, {"x.bvh", "names another format"});
  EXPECT_FALSE(fs::exists(dir_ / "x.bvh"));
  // A folder that is not there was refused ("create it first"); now it is made, one level of it.
  const RunResult made = run({"export", "take", id, "--format", "original", "--out", "new/"});
  ASSERT_EQ(made.status, 0) << made.err;
  EXPECT_EQ(read(dir_ / "new/86_01.amc"), read(amc));
  EXPECT_EQ(read(dir_ / "new/86.asf"), read(data_path("amc/cmu86/86.asf")));
  const RunResult deep = run({"export", "take", id, "--format", "original", "--out", "no/such/"});
  expect_one_line_refusal(deep, {"no/such/", "only the last folder is created"});
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  // A failed export leaves no folder it made.
  const RunResult absent = run({"export", "take", "99", "--format", "original", "--out", "later/"});
  expect_one_line_refusal(absent, {"99"});
  EXPECT_FALSE(fs::exists(dir_ / "later"));
}

// An original may be written under any name (it was refused as "names another format" unless it kept the
// original's extension); only a name of another export format is a mistake.
TEST_F(ArchiveCli, AnOriginalExportsUnderAnyNameButAnotherFormats) {
  const std::string walk = read(data_path("bvh/wspr/walk.bvh"));
  for (const std::string name : {"x.bin", "walk-2004", "copy.BVH"}) {
    const RunResult written = run({"export", "take", "1", "--format", "original", "--out", name});
    ASSERT_EQ(written.status, 0) << name << ": " << written.err;
    EXPECT_TRUE(read(dir_ / name) == walk) << name;
  }
  const RunResult glb = run({"export", "take", "1", "--format", "original", "--out", "x.glb"});
  expect_one_line_refusal(glb, {"x.glb", "names another format"});
  EXPECT_FALSE(fs::exists(dir_ / "x.glb"));
}

// A mistyped --library is an error for every command but init, and no file appears.
TEST_F(ArchiveCli, AMistypedLibraryIsAnErrorForEveryCommandButInit) {
  const fs::path typo = dir_ / "libary.db";
  const std::string walk = data_path("bvh/wspr/walk.bvh").string();
  const std::vector<std::vector<std::string>> commands = {{"import", walk},
                                                          {"list", "takes"},
                                                          {"show", "take", "1"},
                                                          {"search", "walk"},
                                                          {"check"},
                                                          {"export", "take", "1", "--out", "x.bvh"},
                                                          {"segment", "take", "1"},
                                                          {"index", "build"},
                                                          {"laban", "export", "take", "1", "--out", "s.json"},
                                                          {"body", "list"},
                                                          {"compose", "take:1", "take:1"},
                                                          {"compose", "next", "clip:1"}};
  for (std::vector<std::string> args : commands) {
    SCOPED_TRACE(args[0]);
    args.insert(args.begin(), {"--library", typo.string()});
    const RunResult result = mw::testing::run_motionwave(args, dir_);
    EXPECT_EQ(result.status, 1) << result.err;
    EXPECT_NE(result.err.find("motionwave: no library at " + typo.string() + "; create one with motionwave init"),
              std::string::npos)
        << result.err;
    EXPECT_FALSE(fs::exists(typo));
  }
  const RunResult init = mw::testing::run_motionwave({"--library", typo.string(), "init"}, dir_);
  EXPECT_EQ(init.status, 0) << init.err;
  EXPECT_TRUE(fs::exists(typo));
}

// An AMC without its ASF beside it: the library says what it lacks (MissingInput), the command which option gives
// it; nothing is imported.
TEST_F(ArchiveCli, AnAmcWithoutItsAsfSaysWhichOptionGivesIt) {
  const fs::path lonely = dir_ / "lonely";
  fs::create_directories(lonely);
  fs::copy_file(data_path("amc/cmu86/86_01.amc"), lonely / "86_01.amc");
  const nlohmann::json report = run_json({"import", (lonely / "86_01.amc").string()}, 1);
  ASSERT_EQ(report["failed"].size(), 1u) << report.dump();
  const std::string error = report["failed"][0]["error"].get<std::string>();
  EXPECT_NE(error.find("no ASF skeleton found beside it"), std::string::npos) << error;
  EXPECT_NE(error.find("(give it with --asf)"), std::string::npos) << error;
  EXPECT_EQ(dump(), before_);
}

}  // namespace
}  // namespace mw

// `motionwave index ...` and `motionwave query ...` run as a user runs them, on a library of the sample data.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "index/index_test_support.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::read_data_motion;
using mw::testing::run_motionwave;
using mw::testing::RunResult;
using nlohmann::json;

class IndexCli : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override {
    LibraryCliTest::SetUp();
    ASSERT_EQ(run({"init"}).status, 0);
    const RunResult imported =
        run({"import", data_path("bvh/cmu05").string(), data_path("amc/cmu86/86_01.amc").string()});
    ASSERT_EQ(imported.status, 0) << imported.err;
  }
};

TEST_F(IndexCli, BuildAndStatusDescribeTheIndex) {
  const json missing = run_json({"index", "status"});
  EXPECT_EQ(missing["exists"], false);
  EXPECT_EQ(missing["stale"], true);
  EXPECT_EQ(missing["state"], "missing");

  const json built = run_json({"index", "build"});
  EXPECT_EQ(built["frames"], 562 + 443 + 296 + 4579);
  EXPECT_EQ(built["takes"], 4);
  EXPECT_EQ(built["features"], 55);
  EXPECT_EQ(built["algorithm"], "kmeans");
  EXPECT_TRUE(built["skipped"].empty());
  EXPECT_TRUE(std::filesystem::exists(dir_ / "lib.db.poseindex"));

  const json status = run_json({"index", "status"});
  for (const char* key :
       {"frames", "takes", "features", "built_for_generation", "library_generation", "stale", "size_bytes", "path"}) {
    EXPECT_TRUE(status.contains(key)) << key;
  }
  EXPECT_EQ(status["frames"], built["frames"]);
  EXPECT_EQ(status["takes"], 4);
  EXPECT_EQ(status["features"], 55);
  EXPECT_EQ(status["stale"], false);
  EXPECT_EQ(status["built_for_generation"], status["library_generation"]);
  EXPECT_EQ(status["size_bytes"].get<uintmax_t>(), std::filesystem::file_size(dir_ / "lib.db.poseindex"));

  const RunResult text = run({"index", "status"});
  EXPECT_NE(text.out.find("state: current"), std::string::npos) << text.out;
}

// A cleanly finished command leaves no -wal or -shm beside the library (issue 29): index build, index status and the
// other reading commands opened it with a read-only connection, which cannot checkpoint and remove them on close.
TEST_F(IndexCli, ReadingCommandsLeaveNoWalOrShmBehind) {
  const auto leftovers = [&] {
    std::string found;
    for (const char* suffix : {"-wal", "-shm", "-journal"}) {
      if (std::filesystem::exists(library_ + suffix))
        found += std::string(found.empty() ? "" : " ") + "lib.db" + suffix;
    }
    return found;
  };
  ASSERT_EQ(leftovers(), "");  // init and import leave none
  const std::vector<std::vector<std::string>> commands = {{"index", "build"},
                                                          {"index", "status"},
                                                          {"query", "pose", "--take", "2", "--frame", "120"},
                                                          {"body", "list"},
                                                          {"--json", "index", "build", "--algorithm", "linear"}};
  for (const std::vector<std::string>& command : commands) {
    const RunResult result = run(command);
    EXPECT_EQ(result.status, 0) << command[0] << " " << command[1] << ": " << result.err;
    EXPECT_EQ(leftovers(), "") << "after " << command[0] << " " << command[1];
  }
}

TEST_F(IndexCli, QueryPoseAnswersInTheIssuesShape) {
  const json matches = run_json({"query", "pose", "--take", "2", "--frame", "120", "-k", "5"});
  ASSERT_TRUE(matches.is_array());
  ASSERT_EQ(matches.size(), 5u);
  for (const json& match : matches) {
    ASSERT_EQ(match.size(), 5u) << match.dump();
    for (const char* key : {"take", "clip", "frame", "time_s", "distance"}) EXPECT_TRUE(match.contains(key)) << key;
  }
  EXPECT_EQ(matches[0]["take"], 2);
  EXPECT_EQ(matches[0]["frame"], 120);
  EXPECT_TRUE(matches[0]["clip"].is_null());
  EXPECT_DOUBLE_EQ(matches[0]["time_s"].get<double>(), 2.0);
  EXPECT_EQ(matches[0]["distance"].get<double>(), 0.0);
  for (size_t i = 1; i < matches.size(); ++i) {
    EXPECT_LE(matches[i - 1]["distance"].get<double>(), matches[i]["distance"].get<double>());
  }
  const json others = run_json({"query", "pose", "--take", "2", "--frame", "120", "--exclude-take", "2"});
  for (const json& match : others) EXPECT_NE(match["take"], 2);
}

TEST_F(IndexCli, QueryPoseReportsTheClipOfAMatch) {
  {
    auto library = Library::open(library_, OpenMode::MustExist);
    ASSERT_TRUE(library.ok());
    ClipSpec clip;
    clip.begin_frame = 100;
    clip.end_frame = 200;
    clip.label = "turn";
    ASSERT_TRUE(library->add_clip(1, clip).ok());
  }
  const json matches = run_json({"query", "pose", "--take", "1", "--frame", "150", "-k", "1"});
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_TRUE(matches[0]["clip"].is_number()) << matches.dump();
}

TEST_F(IndexCli, QueryFromAFileNeedsNoImport) {
  const json matches =
      run_json({"query", "pose", "--file", data_path("bvh/cmu05/005_06.bvh").string(), "--frame", "300", "-k", "3"});
  ASSERT_FALSE(matches.empty());
  EXPECT_EQ(matches[0]["take"], 2);  // 005_06.bvh is take 2
  EXPECT_EQ(matches[0]["frame"], 300);
  EXPECT_LT(matches[0]["distance"].get<double>(), 1e-3);
  const json takes = run_json({"list", "takes"});
  EXPECT_EQ(takes.size(), 4u);  // nothing imported
}

TEST_F(IndexCli, AStaleIndexIsRebuiltOrRefused) {
  ASSERT_EQ(run({"index", "build"}).status, 0);
  ASSERT_EQ(run({"import", data_path("bvh/wspr/walk.bvh").string()}).status, 0);
  EXPECT_EQ(run_json({"index", "status"})["stale"], true);

  const RunResult refused = run({"query", "pose", "--take", "1", "--frame", "10", "--no-rebuild"});
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("stale"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("must be rebuilt"), std::string::npos) << refused.err;  // the library's words
  EXPECT_NE(refused.err.find("run 'motionwave index build' (refused under --no-rebuild)"), std::string::npos)
      << refused.err;  // the command's advice
  EXPECT_TRUE(refused.out.empty());

  const RunResult rebuilt = run({"query", "pose", "--take", "5", "--frame", "10", "--json"});
  EXPECT_EQ(rebuilt.status, 0) << rebuilt.err;
  EXPECT_NE(rebuilt.err.find("stale"), std::string::npos) << rebuilt.err;
  const json matches = json::parse(rebuilt.out);
  EXPECT_EQ(matches[0]["take"], 5);  // the new take is found: the index was rebuilt
  EXPECT_EQ(run_json({"index", "status"})["stale"], false);
}

TEST_F(IndexCli, AMissingIndexIsBuiltOnFirstQuery) {
  const RunResult result = run({"query", "clip", "--take", "1", "--range", "100:220", "--json"});
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "lib.db.poseindex"));
  const json matches = json::parse(result.out);
  ASSERT_FALSE(matches.empty());
  for (const json& match : matches) {
    ASSERT_EQ(match.size(), 4u) << match.dump();
    for (const char* key : {"take", "begin_frame", "end_frame", "distance"}) EXPECT_TRUE(match.contains(key)) << key;
  }
  EXPECT_EQ(matches[0]["take"], 1);
  EXPECT_EQ(matches[0]["begin_frame"], 100);
  EXPECT_EQ(matches[0]["end_frame"], 220);
}

TEST_F(IndexCli, AStretchedPhraseIsFoundByQueryClipAtItsTruePlace) {
  // 86_01 frames 2400:2760 (3 s at 120 fps), played 20% slower: 3.6 s.
  ParsedMotion parsed = read_data_motion("amc/cmu86/86_01.amc");
  auto part = extract_frames(parsed.motion, 2400, 2760);
  ASSERT_TRUE(part.ok());
  parsed.motion = std::move(*part);
  ParsedMotion slower = mw::testing::parsed_resampled(parsed, 120.0 * 1.2);
  slower.motion.frame_rate = 120.0;
  ASSERT_EQ(slower.motion.frame_count, 431);  // (359 / 120 s) x 144 fps, + 1
  const auto file = dir_ / "phrase.bvh";
  std::ofstream(file) << write_bvh(slower.skeleton, slower.motion, {false, 6});

  const json matches = run_json({"query", "clip", "--file", file.string(), "-k", "3"});
  ASSERT_FALSE(matches.empty());
  EXPECT_EQ(matches[0]["take"], 4);
  EXPECT_NEAR(matches[0]["begin_frame"].get<int>(), 2400, 12);
  EXPECT_NEAR(matches[0]["end_frame"].get<int>(), 2760, 12);
}

TEST_F(IndexCli, AnUnmappableTakeIsNamedAndLeftOut) {
  const auto file = dir_ / "anonymous-rig.bvh";
  ParsedMotion odd = read_data_motion("bvh/cmu131/131_03.bvh");
  for (size_t j = 0; j < odd.skeleton.joints.size(); ++j) odd.skeleton.joints[j].name = "J" + std::to_string(j);
  std::ofstream(file) << write_bvh(odd.skeleton, odd.motion);
  ASSERT_EQ(run({"import", file.string()}).status, 0);

  const RunResult built = run({"index", "build"});
  EXPECT_EQ(built.status, 0) << built.err;
  EXPECT_NE(built.err.find("anonymous-rig.bvh"), std::string::npos) << built.err;
  EXPECT_NE(built.err.find("no joint for"), std::string::npos) << built.err;
  const json status = run_json({"index", "status"});
  ASSERT_EQ(status["skipped"].size(), 1u);
  EXPECT_EQ(status["skipped"][0]["name"], "anonymous-rig.bvh");
  EXPECT_EQ(status["takes"], 4);
  EXPECT_EQ(status["stale"], false);

  const RunResult query = run({"query", "pose", "--take", "5", "--frame", "0"});
  EXPECT_EQ(query.status, 1);
  EXPECT_NE(query.err.find("not in the pose index"), std::string::npos) << query.err;
}

TEST_F(IndexCli, BadRequestsFailWithOneClearLine) {
  ASSERT_EQ(run({"index", "build"}).status, 0);
  struct Case {
    std::vector<std::string> args;
    int status;
    const char* says;
  };
  for (const Case& c : {Case{{"query", "pose", "--frame", "3"}, 2, "either --take"},
                        Case{{"query", "pose", "--take", "1", "--file", "x.bvh", "--frame", "3"}, 2, "either --take"},
                        Case{{"query", "pose", "--take", "1", "--frame", "99999"}, 1, "no frame 99999"},
                        Case{{"query", "pose", "--take", "77", "--frame", "0"}, 1, "no take 77"},
                        Case{{"query", "pose", "--take", "x", "--frame", "0"}, 2, "not a take id"},
                        Case{{"query", "clip", "--take", "1"}, 2, "--range"},
                        Case{{"query", "clip", "--take", "1", "--range", "50:20"}, 2, "--range"},
                        Case{{"query", "clip", "--file", "absent.bvh"}, 1, "absent.bvh"}}) {
    const RunResult result = run(c.args);
    EXPECT_EQ(result.status, c.status) << c.args[1] << " " << result.err;
    EXPECT_NE(result.err.find(c.says), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
}

}  // namespace
}  // namespace mw

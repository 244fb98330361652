// Every BVH the tool writes, read by three.js' BVHLoader (tools/node/bvh_threejs.mjs) in Node, stands where
// MotionWave puts it: the root's path and the head's height agree within 1 cm (issue 12). The files are the takes,
// a clip, a standard-skeleton export and a composition this test exports, and every other BVH the test suite has
// exported into the test folder by the time it runs. Skipped (with the reason) when Node or three is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "motion/bvh.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using mw::testing::data_path;
using mw::testing::RunResult;
using nlohmann::json;

constexpr float kToleranceM = 0.01f;

// Up to 40 frames spread over the take.
std::vector<int> sample_frames(int frame_count) {
  std::vector<int> frames;
  const int samples = std::min(frame_count, 40);
  for (int s = 0; s < samples; ++s) frames.push_back(samples == 1 ? 0 : s * (frame_count - 1) / (samples - 1));
  return frames;
}

struct OurReading {
  fs::path file;
  ParsedMotion parsed;
  std::string head;
  std::vector<int> frames;
};

class ThreeJsBvh : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override {
    LibraryCliTest::SetUp();
    if (std::system("command -v node >/dev/null 2>&1") != 0) GTEST_SKIP() << "node is not installed";
    script_ = fs::path(MW_TESTS_DIR).parent_path() / "tools/node/bvh_threejs.mjs";
    if (!fs::exists(fs::path(MW_TESTS_DIR).parent_path() / "tools/node/node_modules/three")) {
      GTEST_SKIP() << "three is not installed in tools/node (run scripts/install-deps.sh)";
    }
  }
  // The files' root and head positions as three.js reads them, in file units.
  json read_with_threejs(const std::vector<OurReading>& readings) {
    json request = json::array();
    for (const OurReading& r : readings)
      request.push_back({{"file", r.file.string()}, {"bone", r.head}, {"frames", r.frames}});
    std::ofstream(dir_ / "request.json") << request.dump();
    const std::string command = "node " + mw::testing::shell_quote(script_.string()) + " " +
                                mw::testing::shell_quote((dir_ / "request.json").string()) + " >" +
                                mw::testing::shell_quote((dir_ / "answer.json").string());
    const int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << command;
    std::ifstream in(dir_ / "answer.json");
    return json::parse(in, nullptr, false);
  }
  fs::path script_;
};

std::optional<OurReading> read_ours(const fs::path& file) {
  auto bytes = read_file_bytes(file);
  if (!bytes) return std::nullopt;
  auto parsed = read_bvh(*bytes, file.string());
  if (!parsed || parsed->motion.frame_count == 0) return std::nullopt;
  const int head = map_joint_roles(parsed->skeleton)[JointRole::Head];
  if (head < 0) return std::nullopt;
  OurReading reading{file, std::move(*parsed), {}, {}};
  reading.head = reading.parsed.skeleton.joints[head].name;
  reading.frames = sample_frames(reading.parsed.motion.frame_count);
  return reading;
}

TEST_F(ThreeJsBvh, EveryExportedBvhStandsWhereWePutIt) {
  const std::vector<std::string> sources = {"bvh/cmu05/005_02.bvh", "bvh/wspr/walk.bvh", "bvh/cmu131/131_03.bvh",
                                            "amc/cmu86/86_01.amc"};
  for (const std::string& source : sources) ASSERT_EQ(run({"import", data_path(source).string()}).status, 0);
  const fs::path out = dir_ / "exports";
  fs::create_directories(out);
  for (size_t t = 1; t <= sources.size(); ++t) {
    const std::string id = std::to_string(t);
    ASSERT_EQ(run({"export", "take", id, "--out", (out / ("take" + id + ".bvh")).string()}).status, 0);
  }
  ASSERT_EQ(
      run({"export", "take", "1", "--skeleton", "standard", "--out", (out / "take1_standard.bvh").string()}).status, 0);
  ASSERT_EQ(run({"segment", "take", "1"}).status, 0);
  ASSERT_EQ(run({"export", "clip", "2", "--out", (out / "clip2.bvh").string()}).status, 0);
  const RunResult composed = run({"compose", "take:3", "take:2", "--out", (out / "composed.bvh").string()});
  ASSERT_EQ(composed.status, 0) << composed.err;

  // Ours: this test's exports, and every BVH other tests exported into the test folder (the inputs they
  // mutated on purpose are whatever read_bvh refuses or has no head).
  std::vector<OurReading> readings;
  std::vector<fs::path> files;
  // Other tests leave symbolic-link loops and special files there on purpose: only plain .bvh files are read.
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(MW_TEST_TMP, fs::directory_options::skip_permission_denied, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    std::error_code ignored;
    if (it->is_symlink(ignored) || !it->is_regular_file(ignored) || it->path().extension() != ".bvh") continue;
    if (it->file_size(ignored) < (64u << 20)) files.push_back(it->path());
  }
  ASSERT_FALSE(error) << error.message();
  std::sort(files.begin(), files.end());
  int own = 0;
  for (const fs::path& file : files) {
    auto reading = read_ours(file);
    if (!reading) continue;
    own += file.parent_path() == out;
    readings.push_back(std::move(*reading));
  }
  ASSERT_EQ(own, 7);  // four takes, the standard-skeleton export, the clip and the composition
  const json answer = read_with_threejs(readings);
  ASSERT_TRUE(answer.is_array() && answer.size() == readings.size()) << answer.dump().substr(0, 400);

  for (size_t i = 0; i < readings.size(); ++i) {
    const OurReading& r = readings[i];
    SCOPED_TRACE(r.file.string());
    const float scale = static_cast<float>(r.parsed.skeleton.unit_scale);
    const int head = map_joint_roles(r.parsed.skeleton)[JointRole::Head];
    std::vector<float> pose(static_cast<size_t>(r.parsed.motion.joint_count) * 3);
    std::vector<float> rotations(static_cast<size_t>(r.parsed.motion.joint_count) * 4);
    for (size_t k = 0; k < r.frames.size(); ++k) {
      frame_global_pose(r.parsed.skeleton, r.parsed.motion, r.frames[k], pose.data(), rotations.data());
      const json& root = answer[i]["root"][k];
      const json& bone = answer[i]["bone"][k];
      const Eigen::Vector3f their_root(root[0].get<float>(), root[1].get<float>(), root[2].get<float>());
      const Eigen::Vector3f our_root(pose[0], pose[1], pose[2]);
      ASSERT_LT((their_root * scale - our_root).norm(), kToleranceM) << "root, frame " << r.frames[k];
      ASSERT_NEAR(bone[1].get<float>() * scale, pose[3 * head + 1], kToleranceM)
          << "head height, frame " << r.frames[k];
    }
  }
  std::cout << "three.js agreed on " << readings.size() << " BVH files (" << own << " exported here)\n";
}

// The exports themselves stand where the original takes stood: our reading of take1.bvh is the source's.
TEST_F(ThreeJsBvh, AnExportedTakeKeepsTheSourcesRootPath) {
  ASSERT_EQ(run({"import", data_path("bvh/cmu05/005_02.bvh").string()}).status, 0);
  ASSERT_EQ(run({"export", "take", "1", "--out", (dir_ / "take1.bvh").string()}).status, 0);
  auto source = read_skeleton_motion(data_path("bvh/cmu05/005_02.bvh"));
  auto exported = read_ours(dir_ / "take1.bvh");
  ASSERT_TRUE(source.ok());
  ASSERT_TRUE(exported.has_value());
  for (int f : exported->frames) {
    ASSERT_LT((exported->parsed.motion.root_position(f) - source->motion.root_position(f)).norm(), kToleranceM)
        << "frame " << f;
  }
  const json answer = read_with_threejs({*exported});
  ASSERT_TRUE(answer.is_array() && answer.size() == 1);
  const float scale = static_cast<float>(exported->parsed.skeleton.unit_scale);
  for (size_t k = 0; k < exported->frames.size(); ++k) {
    const json& root = answer[0]["root"][k];
    const Eigen::Vector3f theirs(root[0].get<float>(), root[1].get<float>(), root[2].get<float>());
    ASSERT_LT((theirs * scale - source->motion.root_position(exported->frames[k])).norm(), kToleranceM);
  }
}

}  // namespace
}  // namespace mw

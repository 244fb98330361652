// `motionwave performance create|list|show|edit|delete`, the manifest's performance column, and `export
// performance --format glb`, run as a user runs them on real takes of two frame rates (data/bvh/wspr/walk.bvh at
// 120 fps, data/bvh/cmu05/005_11.bvh and 005_06.bvh at 60 fps). Refusals print one line and change nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "body/impl/gltf_io.h"
#include "cli/library_cli_support.h"
#include "laban/native_json.h"
#include "laban/score_file.h"

namespace mw::testing {
namespace {

class PerformanceCliTest : public ArchiveCliTest {
 protected:
  void SetUp() override {
    ArchiveCliTest::SetUp();
    for (const char* file : {"bvh/wspr/walk.bvh", "bvh/cmu05/005_11.bvh", "bvh/cmu05/005_06.bvh"}) {
      const RunResult imported = run({"import", data_path(file).string(), "--performer", std::string("P ") + file});
      ASSERT_EQ(imported.status, 0) << imported.err;
    }
  }
};

TEST_F(PerformanceCliTest, CreatesShowsListsEditsAndDeletes) {
  const nlohmann::json created = run_json({"performance", "create", "trio", "take:1", "take:2", "3", "--offset",
                                           "take:2=500ms", "--offset", "take:3=12f", "--notes", "studio B"});
  EXPECT_EQ(created["kind"], "performance");
  EXPECT_EQ(created["id"], 1);
  ASSERT_EQ(created["dancers"].size(), 3u);
  EXPECT_EQ(created["dancers"][0]["ref"], "take:1");
  EXPECT_EQ(created["dancers"][0]["title"], "walk.bvh");
  EXPECT_EQ(created["dancers"][0]["frames"], 344);
  EXPECT_NEAR(created["dancers"][0]["frame_rate"].get<double>(), 120.0, 1e-3);
  EXPECT_DOUBLE_EQ(created["dancers"][1]["offset_s"].get<double>(), 0.5);
  EXPECT_NEAR(created["dancers"][2]["offset_s"].get<double>(), 12 / 60.0, 1e-4);  // 12 frames at 60 fps
  EXPECT_EQ(created["dancers"][2]["performers"], nlohmann::json::array({"P bvh/cmu05/005_06.bvh"}));
  const double longest = std::max({344 / 120.0, 0.5 + 296 / 60.0, 0.2 + 443 / 60.0});
  EXPECT_NEAR(created["duration_s"].get<double>(), longest, 1e-3);

  const RunResult shown = run({"performance", "show", "TRIO"});
  ASSERT_EQ(shown.status, 0) << shown.err;
  EXPECT_NE(shown.out.find("performance 1: trio"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("3 dancers"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("005_11.bvh"), std::string::npos) << shown.out;
  const nlohmann::json list = run_json({"performance", "list"});
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "trio");
  EXPECT_EQ(list[0]["dancers"], 3);

  const nlohmann::json edited =
      run_json({"performance", "edit", "1", "--name", "duet", "--remove", "take:1", "--offset", "take:2=0.25s"});
  EXPECT_EQ(edited["changes"],
            nlohmann::json::array({"removed take 1", "take 2 offset: 0.5 s -> 0.25 s", "name: \"trio\" -> \"duet\""}));
  const nlohmann::json duet = run_json({"performance", "show", "duet"});
  ASSERT_EQ(duet["dancers"].size(), 2u);
  EXPECT_EQ(duet["dancers"][0]["take"], 2);

  // Deleting a take takes it out of its performance.
  const RunResult take_gone = run({"delete", "take", "3"});
  ASSERT_EQ(take_gone.status, 0) << take_gone.err;
  EXPECT_NE(take_gone.out.find("removed take 3 from performance 1 (duet)"), std::string::npos) << take_gone.out;
  EXPECT_EQ(run_json({"performance", "show", "1"})["dancers"].size(), 1u);
  const RunResult gone = run({"performance", "delete", "duet"});
  ASSERT_EQ(gone.status, 0) << gone.err;
  EXPECT_NE(gone.out.find("removed performance 1 (duet)"), std::string::npos) << gone.out;
  EXPECT_TRUE(run_json({"performance", "list"}).empty());
  EXPECT_EQ(run_json({"list", "takes"}).size(), 2u);
  EXPECT_EQ(run({"check"}).status, 0);
}

TEST_F(PerformanceCliTest, RefusesBadInputWithOneLineAndNoChange) {
  ASSERT_EQ(run({"performance", "create", "duet", "take:1", "take:2"}).status, 0);
  before_ = dump();
  expect_one_line_refusal(run({"performance", "create", "solo", "take:9"}),
                          {"performance create", "no take with id 9"});
  expect_one_line_refusal(run({"performance", "create", "solo", "take:3", "take:3"}), {"take 3 is listed twice"});
  expect_one_line_refusal(run({"performance", "create", "", "take:3"}), {"name is empty"});
  expect_one_line_refusal(run({"performance", "create", "Duet", "take:3"}), {"taken by performance 1 (duet)"});
  expect_one_line_refusal(run({"performance", "create", "late", "take:1"}), {"take 1 is already in performance 1"});
  expect_one_line_refusal(run({"performance", "create", "solo", "take:3", "--offset", "take:2=1s"}),
                          {"--offset names take 2"});
  expect_one_line_refusal(run({"performance", "edit", "duet", "--remove", "take:3"}), {"take 3 is not in"});
  expect_one_line_refusal(run({"performance", "show", "nobody"}), {"no performance named \"nobody\""});
  // A malformed time or take is a wrong command line: exit 2, nothing opened.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"performance", "create", "solo", "take:3", "--offset", "take:3=soon"},
        {"performance", "create", "solo", "take:3", "--offset", "take:3=-1s"},
        {"performance", "create", "solo", "clip:3"},
        {"performance", "edit", "1", "--add", "take:x"}}) {
    const RunResult result = run(args);
    EXPECT_EQ(result.status, 2) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(dump(), before_);
  }
}

TEST_F(PerformanceCliTest, TheManifestGroupsTakesIntoPerformances) {
  write(dir_ / "catalogue.csv", "path,performer,performance,performance_offset\n" +
                                    data_path("bvh/cmu05/005_02.bvh").string() + ",A,study,0\n" +
                                    data_path("bvh/cmu131/131_03.bvh").string() + ",B,study,250ms\n" +
                                    data_path("bvh/wspr/walk.bvh").string() + ",C,study,1.5\n");
  const RunResult imported = run({"import", "--manifest", (dir_ / "catalogue.csv").string()});
  ASSERT_EQ(imported.status, 0) << imported.err;
  const nlohmann::json study = run_json({"performance", "show", "study"});
  ASSERT_EQ(study["dancers"].size(), 3u);
  EXPECT_EQ(study["dancers"][0]["title"], "005_02.bvh");
  EXPECT_DOUBLE_EQ(study["dancers"][1]["offset_s"].get<double>(), 0.25);
  EXPECT_EQ(study["dancers"][2]["take"], 1);  // walk.bvh was imported before: skipped, and it joins all the same
  EXPECT_DOUBLE_EQ(study["dancers"][2]["offset_s"].get<double>(), 1.5);
  // Again: every file is skipped and the performance stays as it is.
  ASSERT_EQ(run({"import", "--manifest", (dir_ / "catalogue.csv").string()}).status, 0);
  EXPECT_EQ(run_json({"performance", "show", "study"}), study);
  // A bad offset fails its row, naming the line.
  write(dir_ / "bad.csv",
        "path,performance,performance_offset\n" + data_path("bvh/cmu05/005_06.bvh").string() + ",other,soon\n");
  const RunResult bad = run({"import", "--manifest", (dir_ / "bad.csv").string()});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("bad.csv:2"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("performance_offset \"soon\""), std::string::npos) << bad.err;
  // The flags: --performance groups every file given; an offset without a performance names both flags.
  const RunResult flags = run(
      {"import", data_path("bvh/cmu05/005_06.bvh").string(), "--performance", "solo", "--performance-offset", "2s"});
  ASSERT_EQ(flags.status, 0) << flags.err;
  const nlohmann::json solo = run_json({"performance", "show", "solo"});
  ASSERT_EQ(solo["dancers"].size(), 1u);
  EXPECT_DOUBLE_EQ(solo["dancers"][0]["offset_s"].get<double>(), 2.0);
  const RunResult alone = run({"import", data_path("bvh/cmu05/005_11.bvh").string(), "--performance-offset", "1s"});
  EXPECT_EQ(alone.status, 1);
  EXPECT_NE(alone.err.find("without a performance (--performance)"), std::string::npos) << alone.err;
}

TEST_F(PerformanceCliTest, ExportsOneGlbWithAFigurePerDancerInOneAnimation) {
  ASSERT_EQ(run({"performance", "create", "trio", "take:1", "take:2", "take:3", "--offset", "take:2=0.5s", "--offset",
                 "take:3=1s"})
                .status,
            0);
  const nlohmann::json written =
      run_json({"export", "performance", "trio", "--format", "glb", "--body", "stick", "--out", "trio.glb"});
  EXPECT_EQ(written["figures"], 3);
  const double expected = std::max({343 / 120.0, 0.5 + 295 / 60.0, 1.0 + 442 / 60.0});
  EXPECT_NEAR(written["duration_s"].get<double>(), expected, 1e-3);
  auto model = parse_glb(read(dir_ / "trio.glb"), "trio.glb");
  ASSERT_TRUE(model) << model.error().message;
  ASSERT_EQ(model->scenes.size(), 1u);
  // The scene: each figure's root node (its joints below it), then its skinned meshes.
  std::vector<int> roots;
  for (int n : model->scenes[0].nodes) {
    if (model->nodes[n].name.rfind("dancer ", 0) == 0) roots.push_back(n);
  }
  ASSERT_EQ(roots.size(), 3u);
  ASSERT_EQ(model->skins.size() % 3, 0u);
  ASSERT_GE(model->skins.size(), 3u);
  std::vector<std::set<int>> figure_nodes(3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(model->nodes[roots[k]].name, "dancer " + std::to_string(k + 1) + " (take " + std::to_string(k + 1) + ")");
    std::vector<int> stack = {roots[k]};
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      figure_nodes[k].insert(n);
      for (int child : model->nodes[n].children) stack.push_back(child);
    }
  }
  // Every skinned mesh node's skin moves the joints of one figure, and each figure has as many skins as the body.
  std::vector<int> skins_of(3, 0);
  for (const tinygltf::Node& node : model->nodes) {
    if (node.skin < 0) continue;
    int owner = -1;
    for (int k = 0; k < 3; ++k) {
      if (figure_nodes[k].count(model->skins[node.skin].joints.front())) owner = k;
    }
    ASSERT_GE(owner, 0) << node.name;
    for (int joint : model->skins[node.skin].joints) EXPECT_TRUE(figure_nodes[owner].count(joint)) << node.name;
    ++skins_of[owner];
  }
  EXPECT_EQ(skins_of[0], skins_of[1]);
  EXPECT_EQ(skins_of[1], skins_of[2]);
  EXPECT_GE(skins_of[0], 1);
  // One animation whose channels drive every figure: 1 translation + 29 rotations each, times from its offset.
  ASSERT_EQ(model->animations.size(), 1u);
  const tinygltf::Animation& animation = model->animations[0];
  ASSERT_EQ(animation.channels.size(), 3u * 30u);
  const double offsets[3] = {0.0, 0.5, 1.0};
  double end = 0.0;
  for (int k = 0; k < 3; ++k) {
    for (size_t c = 30 * size_t(k); c < 30 * size_t(k + 1); ++c) {
      EXPECT_TRUE(figure_nodes[k].count(animation.channels[c].target_node)) << "channel " << c;
      const tinygltf::Accessor& times = model->accessors[animation.samplers[animation.channels[c].sampler].input];
      EXPECT_NEAR(times.minValues[0], offsets[k], 1e-6);
      end = std::max(end, times.maxValues[0]);
    }
  }
  EXPECT_NEAR(end, expected, 1e-3);
  // Only GLB, and on a body.
  const RunResult bvh = run({"export", "performance", "1", "--out", "trio.bvh"});
  EXPECT_EQ(bvh.status, 2);
  EXPECT_NE(bvh.err.find("--format glb --body NAME"), std::string::npos) << bvh.err;
}

// An LED score of two staves (data/laban/lbn/mw_duet_turns.lbn) given to a duet: staff k becomes dancer k's take's
// score, on the take's time (the staff's time less the dancer's offset); a score whose staves do not match the
// dancers changes nothing.
TEST_F(PerformanceCliTest, AScoreOfTwoStavesGivesEachDancerItsStaff) {
  const std::string lbn = data_path("laban/lbn/mw_duet_turns.lbn").string();
  ASSERT_EQ(run({"performance", "create", "duet", "take:1", "take:2", "--offset", "take:2=0.25s"}).status, 0);
  ASSERT_EQ(run({"performance", "create", "trio", "take:3"}).status, 0);
  before_ = dump();
  expect_one_line_refusal(run({"performance", "score", "trio", lbn}), {"has 2 staves", "has 1 dancer:"});
  const nlohmann::json saved = run_json({"performance", "score", "duet", lbn});
  ASSERT_EQ(saved["scores"].size(), 2u);
  const Score file = read_score_file(lbn).value();
  const double offsets[2] = {0.0, 0.25};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE("dancer " + std::to_string(k + 1));
    EXPECT_EQ(saved["scores"][k]["take"], k + 1);
    ASSERT_EQ(run({"laban", "export", "take", std::to_string(k + 1), "--out", "staff.json", "--force"}).status, 0);
    const Score stored = read_native_json(read(dir_ / "staff.json"), "staff.json").value();
    std::vector<std::pair<double, double>> expected;  // the staff's symbols on the take's time
    for (const Symbol& symbol : file.symbols) {
      if (symbol.dancer != k || symbol.end_s() - offsets[k] <= 0) continue;
      expected.emplace_back(std::max(0.0, symbol.start_s - offsets[k]), symbol.end_s() - offsets[k]);
    }
    ASSERT_FALSE(expected.empty());
    ASSERT_EQ(stored.symbols.size(), expected.size());
    EXPECT_EQ(saved["scores"][k]["symbols"], expected.size());
    std::vector<std::pair<double, double>> got;
    for (const Symbol& symbol : stored.symbols) got.emplace_back(symbol.start_s, symbol.end_s());
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_NEAR(got[i].first, expected[i].first, 1e-6);
      EXPECT_NEAR(got[i].second, expected[i].second, 1e-6);
    }
    EXPECT_TRUE(stored.dancers.empty());
  }
  const nlohmann::json duet = run_json({"performance", "show", "duet"});
  EXPECT_EQ(duet["dancers"][0]["has_score"], true);
  EXPECT_EQ(duet["dancers"][1]["has_score"], true);
  EXPECT_EQ(run({"check"}).status, 0);
}

}  // namespace
}  // namespace mw::testing

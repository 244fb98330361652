// `motionwave compose`, `compose --recipe` and `compose next`, run as a user runs them.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "compose/compose_test_support.h"
#include "motion/bvh.h"

namespace mw {
namespace {

using mw::testing::cut_or_die;
using mw::testing::data_path;
using mw::testing::load_sample;
using mw::testing::run_motionwave;
using mw::testing::RunResult;
using nlohmann::json;

class ComposeCli : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override {
    LibraryCliTest::SetUp();
    a_ = data_path("bvh/cmu05/005_02.bvh").string();
    b_ = data_path("bvh/cmu05/005_06.bvh").string();
  }
  void write(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }
  std::string a_, b_;
};

TEST_F(ComposeCli, ReportsTheJoinInTheIssuesShape) {
  const json report = run_json({"compose", a_, b_, "--policy", "add", "--frames", "12", "--join", "end"});
  EXPECT_EQ(report["policy"], "add");
  EXPECT_EQ(report["frames"], 12);
  EXPECT_EQ(report["join"]["a_frame"], 561);  // the paper: A's end to B's start
  EXPECT_EQ(report["join"]["b_frame"], 0);
  for (const char* key : {"yaw_rad", "dx_m", "dz_m", "cost_closed_form", "cost_refined"}) {
    EXPECT_TRUE(report["alignment"][key].is_number()) << key;
  }
  EXPECT_LE(report["alignment"]["cost_refined"].get<double>(), report["alignment"]["cost_closed_form"].get<double>());
  EXPECT_EQ(report["output_frames"], 562 + 12 + 443);  // AddFrameMix: n + h + m
  EXPECT_EQ(report["transition"]["begin_frame"], 562);
  EXPECT_EQ(report["transition"]["end_frame"], 574);
}

TEST_F(ComposeCli, BlendAndFeetOptionsAndTheSeamReport) {
  const json paper = run_json({"compose", a_, b_, "--blend", "linear", "--feet", "free", "--report"});
  const json smooth = run_json({"compose", a_, b_, "--report"});  // defaults: hermite, feet kept
  EXPECT_EQ(paper["blend"], "linear");
  EXPECT_EQ(paper["feet"]["policy"], "free");
  EXPECT_EQ(smooth["blend"], "hermite");
  EXPECT_EQ(smooth["feet"]["policy"], "keep");
  for (const json* report : {&paper, &smooth}) {
    for (const char* key : {"velocity_jump_ratio", "foot_sliding_m", "root_spin_rad", "joint_acceleration_peak_rad_s2",
                            "source_joint_acceleration_p95_rad_s2"}) {
      EXPECT_TRUE((*report)["seam"][key].is_number()) << key;
    }
    EXPECT_LT((*report)["seam"]["root_spin_rad"].get<double>(), 0.01);
  }
  // The same frame arithmetic either way; the velocity-continuous blend lowers the jump at the seams.
  EXPECT_EQ(paper["output_frames"], smooth["output_frames"]);
  EXPECT_LT(smooth["seam"]["velocity_jump_ratio"].get<double>(), paper["seam"]["velocity_jump_ratio"].get<double>());
  const RunResult bad = run({"compose", a_, b_, "--blend", "cubic"});
  EXPECT_NE(bad.status, 0);
}

TEST_F(ComposeCli, FrameCountsOfTheThreePolicies) {
  for (const std::string policy : {"add", "front", "back"}) {
    const json report = run_json({"compose", a_, b_, "--policy", policy, "--frames", "10", "--search-window", "0.5"});
    const int n = report["join"]["a_frame"].get<int>() + 1, m = 443 - report["join"]["b_frame"].get<int>();
    EXPECT_EQ(report["output_frames"].get<int>(), policy == "add" ? n + 10 + m : n + m) << policy;
    EXPECT_GE(report["join"]["a_frame"].get<int>(), 562 - 30);
    EXPECT_LT(report["join"]["b_frame"].get<int>(), 30);
  }
}

TEST_F(ComposeCli, WritesTheMotionAndTheScore) {
  const RunResult result = run({"compose", a_, b_, "--out", "dance.bvh", "--score-out", "dance.json", "--report"});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("root spin"), std::string::npos) << result.out;
  auto motion = read_skeleton_motion(dir_ / "dance.bvh");
  ASSERT_TRUE(motion.ok()) << motion.error().message;
  EXPECT_GT(motion->motion.frame_count, 500);
  std::ifstream score(dir_ / "dance.json");
  const json document = json::parse(score, nullptr, false);
  ASSERT_FALSE(document.is_discarded());
  EXPECT_EQ(document["format"], "motionwave-laban");
}

TEST_F(ComposeCli, FindsAShiftedTurnedCopy) {
  const ParsedMotion source = load_sample("bvh/cmu05/005_02.bvh");
  const Motion a = cut_or_die(source.motion, 0, 400);
  const Motion b = mw::testing::transformed(cut_or_die(source.motion, 350, 562), {1.3, 2.0, 0.5});
  write(dir_ / "a.bvh", write_bvh(source.skeleton, a));
  write(dir_ / "b.bvh", write_bvh(source.skeleton, b));
  const json report = run_json({"compose", "a.bvh", "b.bvh", "--report"});
  EXPECT_NEAR(report["join"]["a_frame"].get<int>() - report["join"]["b_frame"].get<int>(), 350, 1);
  EXPECT_NEAR(report["alignment"]["yaw_rad"].get<double>(), -1.3, 2e-3);
  EXPECT_LT(report["seam"]["root_spin_rad"].get<double>(), 1e-5);
}

TEST_F(ComposeCli, ComposesARecipeAndPinsIt) {
  write(dir_ / "phrase.json", R"({"format": "motionwave-recipe", "version": 1, "title": "Phrase", "clips": [
    {"ref": ")" + a_ + R"("},
    {"ref": ")" + b_ + R"(", "join": {"policy": "back", "frames": 8}},
    {"ref": ")" + data_path("bvh/cmu05/005_11.bvh").string() +
                                  R"(", "join": {"policy": "front", "join": "end"}}]})");
  const json report = run_json({"compose", "--recipe", "phrase.json", "--out", "phrase.bvh"});
  EXPECT_EQ(report["clips"], 3);
  ASSERT_EQ(report["joins"].size(), 2u);
  EXPECT_EQ(report["joins"][0]["policy"], "back");
  EXPECT_EQ(report["joins"][1]["policy"], "front");
  // The pinned recipe composes the same motion again.
  write(dir_ / "pinned.json", report["pinned_recipe"].dump());
  const json again = run_json({"compose", "--recipe", "pinned.json", "--out", "again.bvh"});
  EXPECT_EQ(again["output_frames"], report["output_frames"]);
  auto first = read_file_bytes(dir_ / "phrase.bvh"), second = read_file_bytes(dir_ / "again.bvh");
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(*first, *second);
}

// `compose REF REF REF REF`: every reference joined to the one before with the command's settings, as the recipe of
// those four steps composes them.
TEST_F(ComposeCli, ComposesFourReferencesInOrderAsTheirRecipeDoes) {
  const std::string c = data_path("bvh/cmu05/005_11.bvh").string();
  const json report =
      run_json({"compose", a_, b_, c, a_, "--policy", "front", "--frames", "8", "--report", "--out", "four.bvh"});
  EXPECT_EQ(report["clips"], 4);
  ASSERT_EQ(report["joins"].size(), 3u);
  for (const json& join : report["joins"]) {
    EXPECT_EQ(join["policy"], "front") << join.dump();
    EXPECT_EQ(join["frames"], 8) << join.dump();
    ASSERT_TRUE(join["seam"]["over_targets"].is_array()) << join.dump();
  }
  EXPECT_EQ(report["joins"][1]["clip"], "005_11.bvh");
  write(dir_ / "four.json", R"({"format": "motionwave-recipe", "version": 2, "clips": [{"ref": ")" + a_ +
                                R"("}, {"ref": ")" + b_ + R"(", "join": {"policy": "front", "frames": 8}}, {"ref": ")" +
                                c + R"(", "join": {"policy": "front", "frames": 8}}, {"ref": ")" + a_ +
                                R"(", "join": {"policy": "front", "frames": 8}}]})");
  const json recipe = run_json({"compose", "--recipe", "four.json", "--out", "recipe.bvh"});
  EXPECT_EQ(recipe["output_frames"], report["output_frames"]);
  auto from_refs = read_file_bytes(dir_ / "four.bvh"), from_recipe = read_file_bytes(dir_ / "recipe.bvh");
  ASSERT_TRUE(from_refs.ok() && from_recipe.ok());
  EXPECT_EQ(*from_refs, *from_recipe);
  const RunResult text = run({"compose", a_, b_, c, "--report"});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("join 2: add policy"), std::string::npos) << text.out;
}

TEST_F(ComposeCli, NextRanksTheLibrarysClips) {
  ASSERT_EQ(run({"init"}).status, 0);
  ASSERT_EQ(run({"import", data_path("bvh/cmu05").string()}).status, 0);
  ASSERT_EQ(run({"import", data_path("bvh/wspr/walk.bvh").string()}).status, 0);
  const json report = run_json({"compose", "next", "take:1", "-k", "2"});
  ASSERT_EQ(report["next"].size(), 2u);
  EXPECT_EQ(report["skipped"], 0);  // walk.bvh, another skeleton, is offered too, retargeted
  for (const json& next : report["next"]) {
    EXPECT_GT(next["take"].get<int>(), 1) << next.dump();
    EXPECT_FALSE(next["label"].get<std::string>().empty()) << next.dump();
  }
  const json every = run_json({"compose", "next", "take:1", "-k", "50"});
  const auto walk = std::find_if(every["next"].begin(), every["next"].end(),
                                 [](const json& next) { return next["label"] == "walk.bvh"; });
  ASSERT_NE(walk, every["next"].end()) << every.dump();
  EXPECT_TRUE((*walk)["retargeted"].get<bool>());
  const RunResult text = run({"compose", "next", "take:1", "-k", "50"});
  EXPECT_NE(text.out.find("walk.bvh (retargeted)"), std::string::npos) << text.out;
  EXPECT_LE(report["next"][0]["distance_m2"].get<double>(), report["next"][1]["distance_m2"].get<double>());
  EXPECT_NE(report["next"][0]["ref"], "take:1");
  const RunResult take_range = run({"compose", "take:1:0-200", "take:2", "--join", "end"});
  EXPECT_EQ(take_range.status, 0) << take_range.err;
}

TEST_F(ComposeCli, FailsWithOneClearLine) {
  auto expect_failure = [&](std::vector<std::string> args, int status, const std::string& message) {
    const RunResult result = run(args);
    EXPECT_EQ(result.status, status) << result.err;
    EXPECT_NE(result.err.find(message), std::string::npos) << result.err;
  };
  expect_failure({"compose", a_}, 2, "needs two or more references");
  expect_failure({"compose", a_, b_, "--policy", "mix"}, 2, "policy");
  expect_failure({"compose", a_, "missing.bvh"}, 1, "missing.bvh");
  // Two rigs are no longer an error: both are retargeted onto the standard skeleton, and the user is told.
  const RunResult mixed = run({"compose", a_, data_path("bvh/wspr/walk.bvh").string()});
  EXPECT_EQ(mixed.status, 0) << mixed.err;
  EXPECT_NE(mixed.err.find("retargeted onto the standard skeleton"), std::string::npos) << mixed.err;
  expect_failure({"compose", a_, b_, "--save", "phrase"}, 2, "is a file; import it");
  expect_failure({"compose", "clip:x", b_}, 1, "is not clip:ID");
  expect_failure({"compose", "--recipe", "absent.json"}, 1, "absent.json");
}

// --save stores the pinned recipe; export composition re-makes the same motion and score from it.
TEST_F(ComposeCli, ASavedCompositionExportsExactlyWhatWasComposed) {
  ASSERT_EQ(run({"import", a_, b_}).status, 0);
  ASSERT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
  const std::filesystem::path first = dir_ / "first.bvh", first_score = dir_ / "first.json";
  const json report = run_json({"compose", "take:1:0-300", "take:2", "--policy", "back", "--frames", "10", "--out",
                                first.string(), "--score-out", first_score.string(), "--save", "duet"});
  ASSERT_TRUE(report.contains("composition")) << report.dump();
  const std::string id = std::to_string(report["composition"].get<int64_t>());
  const std::filesystem::path again = dir_ / "again.bvh", again_score = dir_ / "again.json";
  const RunResult exported =
      run({"export", "composition", id, "--out", again.string(), "--score-out", again_score.string()});
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_EQ(*read_file_bytes(again), *read_file_bytes(first));
  EXPECT_EQ(*read_file_bytes(again_score), *read_file_bytes(first_score));
  // The name is taken now.
  const RunResult twice = run({"compose", "take:1", "take:2", "--save", "duet"});
  EXPECT_EQ(twice.status, 1);
  EXPECT_NE(twice.err.find("exists"), std::string::npos) << twice.err;
  EXPECT_EQ(run({"export", "composition", "99", "--out", again.string()}).status, 1);
}

}  // namespace
}  // namespace mw

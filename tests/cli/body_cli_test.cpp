// `motionwave body ...`, `export ... --format glb|--skeleton standard` and compose across rigs, run as a user would.
#include <gtest/gtest.h>

#include <fstream>

#include "body/impl/gltf_io.h"
#include "cli_support.h"
#include "motion/bvh.h"

namespace mw::testing {
namespace {

using nlohmann::json;

class BodyCli : public LibraryCliTest {
 protected:
  std::string file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
  }
};

TEST_F(BodyCli, InitAddsTheFourShippedBodies) {
  ASSERT_EQ(run({"init"}).status, 0);
  const json list = run_json({"body", "list"});
  ASSERT_EQ(list["bodies"].size(), 4u);
  EXPECT_EQ(list["bodies"][0]["name"], "female");
  EXPECT_EQ(list["bodies"][2]["name"], "skeleton");
  EXPECT_EQ(list["bodies"][2]["licence"], "CC BY 3.0");
  const RunResult show = run({"body", "show", "skeleton"});
  ASSERT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("credit: Skeleton bone meshes: OpenSim"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("LeftHandFinger1"), std::string::npos);
  // body export writes the stored bytes.
  ASSERT_EQ(run({"body", "export", "stick", "--out", "stick.glb"}).status, 0);
  EXPECT_EQ(file_bytes(dir_ / "stick.glb"), file_bytes(data_path("bodies/stickfigure_cmu31_tpose.glb")));
}

TEST_F(BodyCli, ImportChecksTheSkinAndLeavesTheLibraryUnchangedOnBadInput) {
  ASSERT_EQ(run({"init"}).status, 0);
  const std::string mascot = data_path("bodies/mascot_procedural_cmu31_tpose.glb").string();
  const json added = run_json({"body", "import", mascot, "--name", "mascot2", "--licence", "CC0 1.0"});
  EXPECT_EQ(added["joints"], 31);
  EXPECT_EQ(run_json({"body", "list"})["bodies"].size(), 5u);

  // Truncated, not a GLB, other joint names, no skin: one line naming the file, exit 1, nothing added.
  const std::string bytes = file_bytes(mascot);
  std::ofstream(dir_ / "half.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  std::ofstream(dir_ / "walk.glb", std::ios::binary) << file_bytes(data_path("bvh/wspr/walk.bvh"));
  auto model = parse_glb(bytes, "mascot");
  ASSERT_TRUE(model.ok());
  tinygltf::Model renamed = *model;
  renamed.nodes[find_node(renamed, "Head")].name = "head";
  std::ofstream(dir_ / "renamed.glb", std::ios::binary) << write_glb(renamed);
  tinygltf::Model unskinned = *model;
  unskinned.skins.clear();
  for (auto& node : unskinned.nodes) node.skin = -1;
  std::ofstream(dir_ / "unskinned.glb", std::ios::binary) << write_glb(unskinned);
  for (const char* file : {"half.glb", "walk.glb", "renamed.glb", "unskinned.glb"}) {
    const RunResult refused = run({"body", "import", file, "--name", "bad", "--licence", "CC0 1.0"});
    EXPECT_EQ(refused.status, 1) << file;
    EXPECT_EQ(refused.err.rfind(std::string("motionwave: ") + file + ": ", 0), 0u) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  }
  EXPECT_NE(run({"body", "import", "renamed.glb", "--name", "bad", "--licence", "x"})
                .err.find("lacks the standard joints Head"),
            std::string::npos);
  EXPECT_EQ(run_json({"body", "list"})["bodies"].size(), 5u);
  const RunResult duplicate = run({"body", "import", mascot, "--name", "MASCOT", "--licence", "CC0 1.0"});
  EXPECT_EQ(duplicate.status, 1);
  EXPECT_NE(duplicate.err.find("exists"), std::string::npos);
}

TEST_F(BodyCli, ExportTakeAndClipAsGlbAndStandardBvh) {
  ASSERT_EQ(run_json({"import", data_path("bvh/cmu131/131_03.bvh").string()})["imported"].size(), 1u);
  const json glb = run_json({"export", "take", "1", "--format", "glb", "--body", "skeleton", "--out", "t1.glb"});
  EXPECT_EQ(glb["frames"], 1102);
  EXPECT_NE(glb["retargeted"].get<std::string>().find("biovision: 20 roles mapped"), std::string::npos);
  EXPECT_NE(glb["credit"].get<std::string>().find("OpenSim"), std::string::npos);
  auto model = parse_glb(file_bytes(dir_ / "t1.glb"), "t1.glb");
  ASSERT_TRUE(model.ok());
  ASSERT_EQ(model->animations.size(), 1u);
  EXPECT_GE(find_node(*model, "LeftForeArm"), 0);

  const RunResult text = run({"export", "take", "1", "--format", "glb", "--body", "female", "--out", "f.glb"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("retargeted onto the standard skeleton: biovision"), std::string::npos) << text.out;

  const json bvh = run_json({"export", "take", "1", "--skeleton", "standard", "--out", "std.bvh"});
  EXPECT_EQ(bvh["frames"], 1102);
  auto parsed = read_bvh(file_bytes(dir_ / "std.bvh"), "std.bvh");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->skeleton.joint_count(), 29);
  EXPECT_EQ(parsed->skeleton.joints[0].name, "Hips");

  // A clip: its take's frame range.
  ASSERT_EQ(run({"segment", "take", "1", "--json"}).status, 0);
  const json clip = run_json({"export", "clip", "1", "--format", "glb", "--body", "stick", "--out", "c1.glb"});
  EXPECT_GT(clip["frames"].get<int>(), 0);
  EXPECT_LT(clip["frames"].get<int>(), 1102);

  // Usage errors.
  EXPECT_EQ(run({"export", "take", "1", "--format", "glb", "--out", "x.glb"}).status, 2);
  const RunResult no_body = run({"export", "take", "1", "--format", "glb", "--body", "robot", "--out", "x.glb"});
  EXPECT_EQ(no_body.status, 1);
  EXPECT_NE(no_body.err.find("no body named \"robot\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.glb"));
}

TEST_F(BodyCli, ComposeRetargetsTwoRigsOntoTheStandardSkeletonAndSaysSo) {
  const RunResult composed = run({"compose", data_path("bvh/cmu131/131_03.bvh").string(),
                                  data_path("bvh/cmu05/005_02.bvh").string(), "--out", "mixed.bvh", "--join", "end"});
  ASSERT_EQ(composed.status, 0) << composed.err;
  EXPECT_NE(composed.err.find("different skeletons: retargeted onto the standard skeleton"), std::string::npos)
      << composed.err;
  auto parsed = read_bvh(file_bytes(dir_ / "mixed.bvh"), "mixed.bvh");
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(parsed->skeleton.joint_count(), 29);
  EXPECT_GT(parsed->motion.frame_count, 1102);
}

}  // namespace
}  // namespace mw::testing

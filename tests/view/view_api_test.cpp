// The viewer's HTTP API, served by a real ViewServer on a free loopback port over a library made by the
// motionwave command from data/bvh/wspr/walk.bvh: routes, errors as JSON 400/404, and path traversal.
#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "cli/cli_support.h"
#include "compose/composition.h"
#include "db/library.h"
#include "motion/kinematics.h"
#include "view/http_get.h"
#include "view/server.h"
#include "view/suite_server.h"

namespace mw::testing {
namespace {

class ViewApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_.start("ViewApiTest", {{"init"},
                                 {"import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk"},
                                 {"laban", "generate", "take", "1", "--save"},
                                 {"index", "build"}});
  }
  static void TearDownTestSuite() { suite_.stop(); }
  static HttpReply get(const std::string& target) { return http_get(suite_.port(), target); }
  static nlohmann::json json_of(const HttpReply& reply) {
    nlohmann::json document = nlohmann::json::parse(reply.body, nullptr, false);
    EXPECT_FALSE(document.is_discarded()) << "not JSON: " << reply.body.substr(0, 200);
    return document;
  }
  // An error reply: the status, JSON {"error": "..."} with a message, and nothing of a file outside the root.
  static void expect_error(const std::string& target, int status) {
    SCOPED_TRACE(target);
    const HttpReply reply = get(target);
    EXPECT_EQ(reply.status, status);
    EXPECT_EQ(reply.header("content-type"), "application/json");
    const nlohmann::json document = json_of(reply);
    ASSERT_TRUE(document.is_object());
    ASSERT_TRUE(document.contains("error"));
    EXPECT_FALSE(document["error"].get<std::string>().empty());
    EXPECT_EQ(reply.body.find("root:"), std::string::npos);
    EXPECT_EQ(reply.body.find("cmake_minimum_required"), std::string::npos);
  }
  static SuiteServer suite_;
};

SuiteServer ViewApiTest::suite_;

TEST_F(ViewApiTest, ListsTakesWithTheirShape) {
  const HttpReply reply = get("/api/takes");
  ASSERT_EQ(reply.status, 200);
  const nlohmann::json document = json_of(reply);
  ASSERT_EQ(document["takes"].size(), 1u);
  EXPECT_EQ(document["takes"][0]["frames"], 344);
  EXPECT_NEAR(document["takes"][0]["frame_rate"].get<double>(), 120.0, 0.01);
  const nlohmann::json take = json_of(get("/api/takes/1"));
  EXPECT_EQ(take["name"], "walk.bvh");
  EXPECT_EQ(take["has_score"], true);
  EXPECT_EQ(json_of(get("/api/dances"))["dances"][0]["title"], "Walk");
  EXPECT_EQ(json_of(get("/api/library"))["takes"], 1);
}

TEST_F(ViewApiTest, ServesTheScoreAsJsonAndSvg) {
  const HttpReply json = get("/api/takes/1/score.json");
  ASSERT_EQ(json.status, 200) << json.body;
  EXPECT_FALSE(json_of(json)["symbols"].empty());
  const HttpReply svg = get("/api/takes/1/score.svg");
  ASSERT_EQ(svg.status, 200) << svg.body;
  EXPECT_EQ(svg.header("content-type"), "image/svg+xml");
  EXPECT_NE(svg.body.find("<svg"), std::string::npos);
  // One column: exactly one staff, so that time runs straight up.
  size_t staves = 0;
  for (size_t at = svg.body.find("class=\"staff\""); at != std::string::npos;
       at = svg.body.find("class=\"staff\"", at + 1)) {
    ++staves;
  }
  EXPECT_EQ(staves, 1u);
}

TEST_F(ViewApiTest, ServesTheMotionAsGlbOnEachBody) {
  const nlohmann::json bodies = json_of(get("/api/bodies"));
  ASSERT_EQ(bodies["bodies"].size(), 4u);
  for (const auto& body : bodies["bodies"]) {
    const std::string name = body["name"];
    SCOPED_TRACE(name);
    const HttpReply glb = get("/api/takes/1/motion.glb?body=" + name);
    ASSERT_EQ(glb.status, 200) << glb.body.substr(0, 200);
    EXPECT_EQ(glb.header("content-type"), "model/gltf-binary");
    ASSERT_GT(glb.body.size(), 12u);
    EXPECT_EQ(glb.body.substr(0, 4), "glTF");
    uint32_t length = 0;
    std::memcpy(&length, glb.body.data() + 8, 4);
    EXPECT_EQ(length, glb.body.size());
  }
  EXPECT_FALSE(json_of(get("/api/bodies/skeleton"))["credit"].get<std::string>().empty());
  EXPECT_EQ(get("/api/bodies/stick/glb").body.substr(0, 4), "glTF");
}

TEST_F(ViewApiTest, ServesJointPositionsAsFloats) {
  const HttpReply frames = get("/api/takes/1/frames");
  ASSERT_EQ(frames.status, 200) << frames.body.substr(0, 200);
  EXPECT_EQ(frames.header("x-motionwave-frames"), "344");
  EXPECT_EQ(frames.header("x-motionwave-joints"), "29");
  ASSERT_EQ(frames.body.size(), 344u * 29 * 3 * sizeof(float));
  float hips_y = 0;
  std::memcpy(&hips_y, frames.body.data() + sizeof(float), sizeof(float));
  EXPECT_GT(hips_y, 0.5f);  // the hips stand about a metre above the floor
  EXPECT_LT(hips_y, 1.5f);
}

// The GLB the server sends is the command's: byte for byte what `motionwave export take 1 --format glb --body NAME`
// writes, on every body, both when it is made and when it comes from the server's cache.
TEST_F(ViewApiTest, SendsTheCommandsGlbBytesMadeOrKept) {
  for (const std::string name : {"female", "mascot", "skeleton", "stick"}) {
    SCOPED_TRACE(name);
    const std::filesystem::path out = suite_.dir() / ("export-" + name + ".glb");
    const RunResult exported = run_motionwave({"--library", (suite_.dir() / "lib.db").string(), "export", "take", "1",
                                               "--format", "glb", "--body", name, "--out", out.string()},
                                              suite_.dir());
    ASSERT_EQ(exported.status, 0) << exported.err;
    std::ifstream file(out, std::ios::binary);
    const std::string command_bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    ASSERT_GT(command_bytes.size(), 1000u);
    const HttpReply made = get("/api/takes/1/motion.glb?body=" + name);
    const HttpReply kept = get("/api/takes/1/motion.glb?body=" + name);
    ASSERT_EQ(made.status, 200);
    ASSERT_EQ(kept.status, 200);
    EXPECT_EQ(made.body.size(), command_bytes.size());
    EXPECT_TRUE(made.body == command_bytes);
    EXPECT_TRUE(kept.body == command_bytes);
  }
  expect_error("/api/takes/7/motion.glb?body=female", 404);
  expect_error("/api/takes/1/motion.glb?body=nobody", 404);
}

// The joint positions are the standard skeleton's forward kinematics of the retargeted take, as the route computed
// them before it kept them: retarget_to_standard (partial rigs allowed), then global_positions, as float32.
TEST_F(ViewApiTest, SendsTheJointPositionsOfTheRetargetedTakeMadeOrKept) {
  auto library = Library::open(suite_.dir() / "lib.db", OpenMode::MustExist);
  ASSERT_TRUE(library.ok()) << library.error().message;
  auto parsed = library->load_motion(1);
  ASSERT_TRUE(parsed.ok());
  RetargetOptions options;
  options.allow_partial = true;
  auto retargeted = retarget_to_standard(parsed->skeleton, parsed->motion, options);
  ASSERT_TRUE(retargeted.ok());
  const std::vector<float> positions = global_positions(standard_skeleton(), retargeted->motion);
  const std::string expected(reinterpret_cast<const char*>(positions.data()), positions.size() * sizeof(float));
  for (int round = 0; round < 2; ++round) {
    const HttpReply frames = get("/api/takes/1/frames");
    ASSERT_EQ(frames.status, 200);
    EXPECT_TRUE(frames.body == expected) << "round " << round;
    EXPECT_EQ(frames.header("x-motionwave-frames"), "344");
  }
}

TEST_F(ViewApiTest, FindsMomentsLikeAPose) {
  const HttpReply reply = get("/api/query/pose?take=1&frame=100&k=3");
  ASSERT_EQ(reply.status, 200) << reply.body;
  const nlohmann::json matches = json_of(reply)["matches"];
  ASSERT_FALSE(matches.empty());
  // The pose itself is its own nearest moment.
  EXPECT_EQ(matches[0]["take"], 1);
  EXPECT_EQ(matches[0]["frame"], 100);
  EXPECT_NEAR(matches[0]["distance"].get<double>(), 0.0, 1e-4);
  EXPECT_LE(matches.size(), 3u);
  expect_error("/api/query/pose?take=1", 400);
  expect_error("/api/query/pose?take=1&frame=abc", 400);
  expect_error("/api/query/pose?take=1&frame=100&k=0", 400);
  expect_error("/api/query/pose?take=9&frame=1", 404);
  expect_error("/api/query/pose?take=1&frame=344", 404);
}

TEST_F(ViewApiTest, AnswersLabanQueries) {
  const nlohmann::json score = json_of(get("/api/takes/1/score.json"));
  ASSERT_FALSE(score["symbols"].empty());
  // A query for a symbol the score holds finds it, where the score has it.
  const nlohmann::json& symbol = score["symbols"][0];
  const std::string query = symbol["part"].get<std::string>() + ":" + symbol["direction"].get<std::string>();
  const HttpReply reply = get("/api/query/laban?q=" + query);
  ASSERT_EQ(reply.status, 200) << reply.body;
  const nlohmann::json document = json_of(reply);
  EXPECT_EQ(document["scores"], 1);
  ASSERT_FALSE(document["matches"].empty()) << query;
  bool found = false;
  for (const auto& match : document["matches"]) {
    found = found || std::abs(match["begin_s"].get<double>() - symbol["start_s"].get<double>()) < 1e-6;
    EXPECT_EQ(match["take"], 1);
    EXPECT_LE(match["begin_s"].get<double>(), match["end_s"].get<double>());
    EXPECT_TRUE(match.contains("clip")) << match.dump();  // the moment's clip, as the command reports it
  }
  // Each moment once: the moments of the take never overlap (workflow::find_laban_moments merges them).
  for (size_t i = 1; i < document["matches"].size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      const auto& a = document["matches"][i];
      const auto& b = document["matches"][j];
      EXPECT_FALSE(a["begin_s"].get<double>() < b["end_s"].get<double>() &&
                   b["begin_s"].get<double>() < a["end_s"].get<double>())
          << a.dump() << " overlaps " << b.dump();
    }
  }
  EXPECT_TRUE(found) << query << " at " << symbol["start_s"];
  expect_error("/api/query/laban?q=arm.nowhere:up", 400);
  expect_error("/api/query/laban", 400);
}

TEST_F(ViewApiTest, ComposesWithoutSavingAndTitlesTheScore) {
  const std::string request = R"({"a": "take:1:0-150", "b": "take:1:180-344", "policy": "front", "frames": 20})";
  const HttpReply reply = http_request(suite_.port(), "POST", "/api/compose", request,
                                       page_headers(suite_.port(), suite_.server().token()));
  ASSERT_EQ(reply.status, 200) << reply.body;
  const nlohmann::json result = json_of(reply);
  EXPECT_EQ(result["kind"], "result");
  EXPECT_TRUE(result["saved_composition"].is_null());
  ASSERT_EQ(result["marks"].size(), 3u);
  EXPECT_EQ(result["marks"][1]["kind"], "transition");
  EXPECT_EQ(json_of(get("/api/compositions"))["compositions"].size(), 0u);  // not saved unless asked
  // The spliced score says what it is, not A's title.
  const std::string id = std::to_string(result["id"].get<int>());
  const nlohmann::json score = json_of(get("/api/results/" + id + "/score.json"));
  EXPECT_EQ(score["title"], "composition: take:1:0-150 + take:1:180-344");
  expect_error("/api/results/" + id + "/score.png", 404);
}

// {"clips": [...]}: three parts, each join with its own settings over the top level's; each join's seam report with
// the targets it misses; a pose query from a frame of the result.
TEST_F(ViewApiTest, ComposesManyPartsEachJoinWithItsSettings) {
  const std::string request = R"({"frames": 20, "clips": [{"ref": "take:1:0-100"},
      {"ref": "take:1:120-220", "join": {"policy": "front"}},
      {"ref": "take:1:240-344", "join": {"policy": "back", "frames": 10}}]})";
  const HttpReply reply = http_request(suite_.port(), "POST", "/api/compose", request,
                                       page_headers(suite_.port(), suite_.server().token()));
  ASSERT_EQ(reply.status, 200) << reply.body;
  const nlohmann::json result = json_of(reply);
  ASSERT_EQ(result["joins"].size(), 2u);
  EXPECT_EQ(result["joins"][0]["policy"], "front");
  EXPECT_EQ(result["joins"][0]["frames"], 20);
  EXPECT_EQ(result["joins"][1]["policy"], "back");
  EXPECT_EQ(result["joins"][1]["frames"], 10);
  for (const nlohmann::json& join : result["joins"]) {
    EXPECT_TRUE(join["seam"]["velocity_jump_ratio"].is_number()) << join.dump();
    EXPECT_TRUE(join["seam"]["over_targets"].is_array()) << join.dump();
  }
  ASSERT_EQ(result["marks"].size(), 5u);
  std::vector<std::string> kinds;
  for (const nlohmann::json& mark : result["marks"]) kinds.push_back(mark["kind"]);
  EXPECT_EQ(kinds, std::vector<std::string>({"a", "transition", "b", "transition", "a"}));
  EXPECT_EQ(result["marks"][4]["part"], 2);
  EXPECT_EQ(result["marks"][3]["join"], 1);
  EXPECT_EQ(result["marks"][4]["label"], "C take:1:240-344");
  EXPECT_EQ(result["name"], "take:1:0-100 then take:1:120-220 then take:1:240-344");

  const std::string id = std::to_string(result["id"].get<int>());
  const nlohmann::json pose = json_of(get("/api/query/pose?result=" + id + "&frame=10&k=3"));
  EXPECT_EQ(pose["result"], result["id"]);
  ASSERT_FALSE(pose["matches"].empty()) << pose.dump();
  // Frame 10 of the result is frame 10 of take 1 (the first part, before any transition): itself comes first.
  EXPECT_EQ(pose["matches"][0]["take"], 1);
  EXPECT_NEAR(pose["matches"][0]["frame"].get<int>(), 10, 2);
  expect_error("/api/query/pose?result=" + id + "&frame=100000", 404);
  expect_error("/api/query/pose?result=999&frame=1", 404);

  auto refused = [&](const std::string& body, const std::string& message) {
    const HttpReply answer =
        http_request(suite_.port(), "POST", "/api/compose", body, page_headers(suite_.port(), suite_.server().token()));
    EXPECT_EQ(answer.status, 400) << body;
    EXPECT_NE(json_of(answer)["error"].get<std::string>().find(message), std::string::npos) << answer.body;
  };
  refused(R"({"clips": [{"ref": "take:1"}]})", "2 to 64 parts");
  refused(R"({"a": "take:1", "clips": [{"ref": "take:1"}, {"ref": "take:1"}]})", "not both");
  refused(R"({"clips": [{"ref": "take:1"}, {"ref": "take:1", "join": {"policy": "mix"}}]})", "clips[1].join.policy");
  refused(R"({"clips": [{"ref": "take:1", "score": "x.json"}, {"ref": "take:1"}]})", "clips[0].score: unknown field");
  refused(R"({"clips": [{"ref": "take:1"}, {"ref": "/etc/passwd"}]})", "is not a library reference");
}

// The page's compose panel starts from the command's defaults.
TEST_F(ViewApiTest, ServesTheJoinDefaultsOfTheCommand) {
  const nlohmann::json defaults = json_of(get("/api/compose/defaults"));
  const JoinSettings settings;
  EXPECT_EQ(defaults["policy"], policy_name(settings.policy));
  EXPECT_EQ(defaults["blend"], blend_name(settings.blend));
  EXPECT_EQ(defaults["feet"], feet_policy_name(settings.feet));
  EXPECT_EQ(defaults["join"], join_mode_name(settings.join));
  EXPECT_TRUE(defaults["frames"].is_null());
  EXPECT_EQ(defaults["choices"]["policy"].size(), policy_names().size());
}

TEST_F(ViewApiTest, ErrorsAreJson) {
  expect_error("/api/takes/abc", 400);
  expect_error("/api/takes/0", 400);
  expect_error("/api/takes/999", 404);
  expect_error("/api/takes/999/score.svg", 404);
  expect_error("/api/clips/5", 404);
  expect_error("/api/takes/1/score.png", 404);
  expect_error("/api/takes/1/motion.glb", 400);
  expect_error("/api/takes/1/motion.glb?body=nobody", 404);
  expect_error("/api/bodies/nobody", 404);
  expect_error("/api/search", 400);
  expect_error("/api/clips?take=x", 400);
  expect_error("/api/compositions/7", 404);
  expect_error("/api/results/3/motion.glb?body=female", 404);
  expect_error("/api/no-such-route", 404);
  // Text that is not UTF-8 names nothing; numbers that are not finite are no numbers.
  expect_error("/api/takes/%ff", 400);
  expect_error("/api/search?q=%ff%fe", 400);
  expect_error("/api/query/laban?q=support&within=nan", 400);
  expect_error("/api/query/laban?q=support&within=inf", 400);
  expect_error("/api/query/pose?take=1&frame=nan", 400);
  expect_error("/no-such-page.html", 404);
  const HttpReply post = http_request(suite_.port(), "DELETE", "/api/takes/1");
  EXPECT_GE(post.status, 400);
  EXPECT_FALSE(json_of(post)["error"].get<std::string>().empty());
}

TEST_F(ViewApiTest, NothingOutsideTheServedRootIsRead) {
  for (const std::string target :
       {"/../../../../etc/passwd", "/vendor/../../CMakeLists.txt", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
        "/%2E%2E/%2E%2E/CMakeLists.txt", "/vendor/three/..%2f..%2f..%2fCMakeLists.txt", "/..%5c..%5cetc%5cpasswd",
        "//etc/passwd", "/./index.html", "/api/bodies/..%2f..%2fetc%2fpasswd", "/index.html%00.js"}) {
    expect_error(target, 400);
  }
  // Absolute paths name nothing but embedded files.
  expect_error("/etc/passwd", 404);
  expect_error(std::string(MW_DATA_DIR) + "/bvh/wspr/walk.bvh", 404);
  const HttpReply absolute_form = get("http://127.0.0.1/etc/passwd");
  EXPECT_GE(absolute_form.status, 400);
  EXPECT_EQ(absolute_form.body.find("root:"), std::string::npos);
}

TEST_F(ViewApiTest, ServesThePageFromTheBinary) {
  const HttpReply page = get("/");
  ASSERT_EQ(page.status, 200);
  EXPECT_NE(page.header("content-type").find("text/html"), std::string::npos);
  EXPECT_NE(page.body.find("importmap"), std::string::npos);
  // The embedded copy is byte for byte the vendored file.
  std::ifstream file(std::string(MW_VIEW_WEB_DIR) + "/vendor/three/build/three.module.js", std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  const HttpReply three = get("/vendor/three/build/three.module.js");
  ASSERT_EQ(three.status, 200);
  EXPECT_NE(three.header("content-type").find("javascript"), std::string::npos);
  EXPECT_EQ(three.body.size(), bytes.str().size());
  EXPECT_TRUE(three.body == bytes.str());
}

}  // namespace
}  // namespace mw::testing

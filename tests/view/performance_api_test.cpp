// The viewer's performances: GET /api/performances and /api/performances/ID over a real server, on a library made by
// the motionwave command from real takes of two frame rates (data/bvh/wspr/walk.bvh at 120 fps,
// data/bvh/cmu05/005_11.bvh at 60 fps), one of them with a generated score.
#include <gtest/gtest.h>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "cli/cli_support.h"
#include "view/http_get.h"
#include "view/server.h"
#include "view/suite_server.h"

namespace mw::testing {
namespace {

class PerformanceApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_.start(
        "PerformanceApiTest",
        {{"init"},
         {"import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk", "--performer", "Ann"},
         {"import", data_path("bvh/cmu05/005_11.bvh").string(), "--performer", "Bo"},
         {"laban", "generate", "take", "1", "--save"},
         {"performance", "create", "duet", "take:1", "take:2", "--offset", "take:2=0.5s", "--notes", "studio B"}});
  }
  static void TearDownTestSuite() { suite_.stop(); }
  static nlohmann::json get_json(const std::string& target, int status = 200) {
    const HttpReply reply = http_get(suite_.port(), target);
    EXPECT_EQ(reply.status, status) << target << ": " << reply.body.substr(0, 200);
    EXPECT_EQ(reply.header("content-type"), "application/json");
    nlohmann::json document = nlohmann::json::parse(reply.body, nullptr, false);
    EXPECT_FALSE(document.is_discarded()) << "not JSON: " << reply.body.substr(0, 200);
    return document;
  }
  static SuiteServer suite_;
};

SuiteServer PerformanceApiTest::suite_;

TEST_F(PerformanceApiTest, ListsPerformancesWithDancersAndDuration) {
  const nlohmann::json list = get_json("/api/performances");
  ASSERT_TRUE(list.is_array());
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], 1);
  EXPECT_EQ(list[0]["name"], "duet");
  EXPECT_EQ(list[0]["dancers"], 2);
  EXPECT_NEAR(list[0]["duration_s"].get<double>(), 0.5 + 296 / 60.0, 1e-3);
  EXPECT_EQ(get_json("/api/library")["performances"], 1);
}

TEST_F(PerformanceApiTest, ShowsEachDancerWithItsTakeOffsetRateAndScore) {
  const nlohmann::json duet = get_json("/api/performances/1");
  EXPECT_EQ(duet["kind"], "performance");
  EXPECT_EQ(duet["name"], "duet");
  EXPECT_EQ(duet["notes"], "studio B");
  ASSERT_EQ(duet["dancers"].size(), 2u);
  const nlohmann::json& first = duet["dancers"][0];
  EXPECT_EQ(first["take"], 1);
  EXPECT_EQ(first["ref"], "take:1");
  EXPECT_EQ(first["title"], "walk.bvh (Walk)");
  EXPECT_EQ(first["performers"], nlohmann::json::array({"Ann"}));
  EXPECT_EQ(first["offset_s"], 0.0);
  EXPECT_EQ(first["frames"], 344);
  EXPECT_NEAR(first["frame_rate"].get<double>(), 120.0, 1e-3);
  EXPECT_NEAR(first["duration_s"].get<double>(), 344 / 120.0, 1e-3);
  EXPECT_EQ(first["has_score"], true);
  const nlohmann::json& second = duet["dancers"][1];
  EXPECT_EQ(second["take"], 2);
  EXPECT_EQ(second["offset_s"], 0.5);
  EXPECT_NEAR(second["frame_rate"].get<double>(), 60.0, 1e-3);
  EXPECT_EQ(second["has_score"], false);
  // Each dancer's motion is there through the take routes the page already uses, and a take names its performance.
  EXPECT_EQ(http_get(suite_.port(), "/api/takes/2/frames").status, 200);
  EXPECT_EQ(get_json("/api/takes/2")["performance"], (nlohmann::json{{"id", 1}, {"name", "duet"}}));
}

TEST_F(PerformanceApiTest, AnswersBadAndMissingIdsWithJsonErrors) {
  EXPECT_NE(get_json("/api/performances/7", 404)["error"].get<std::string>().find("no performance with id 7"),
            std::string::npos);
  EXPECT_FALSE(get_json("/api/performances/duet", 400)["error"].get<std::string>().empty());
  EXPECT_FALSE(get_json("/api/performances/0", 400)["error"].get<std::string>().empty());
}

}  // namespace
}  // namespace mw::testing

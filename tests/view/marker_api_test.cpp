// Marker takes in the viewer's API, over a real server: GET /api/takes/ID/markers gives the tracks of
// data/c3d/Qualisys.c3d and Vicon.c3d (names, positions, per-sample measured/missing/filled), a skeleton take has
// none (409), the motion routes refuse a marker take with the command's line (409), and a solved take names its
// source marker take (and the source its solved take).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "db/library.h"
#include "motion/bvh.h"
#include "motion/c3d.h"
#include "view/http_get.h"
#include "view/suite_server.h"

namespace mw::testing {
namespace {

class MarkerApiTest : public ::testing::Test {
 protected:
  // Take 1: data/bvh/cmu05/005_02.bvh; take 2: Qualisys.c3d; take 3: Vicon.c3d with its gaps kept; take 4: a
  // skeleton solved from take 2 (005_02's motion stands in for the solver's).
  static void SetUpTestSuite() {
    suite_.start("MarkerApiTest", {{"init"}, {"import", data_path("bvh/cmu05/005_02.bvh").string()}});
    auto library = Library::open(suite_.dir() / "lib.db", OpenMode::MustExist);
    ASSERT_TRUE(library) << library.error().message;
    for (const char* name : {"Qualisys.c3d", "Vicon.c3d"}) {
      const std::string bytes = read_data_file(std::string("c3d/") + name);
      auto capture = read_c3d(bytes, name);
      ASSERT_TRUE(capture) << capture.error().message;
      auto imported = library->import_marker_take({}, name, bytes, *capture, {"C3D", "{}"});
      ASSERT_TRUE(imported) << imported.error().message;
    }
    auto solved = read_bvh(read_data_file("bvh/cmu05/005_02.bvh"), "005_02.bvh");
    ASSERT_TRUE(solved) << solved.error().message;
    auto derived = library->add_derived_take(2, *solved, "{}", "{}");
    ASSERT_TRUE(derived) << derived.error().message;
    ASSERT_EQ(derived->take_id, 4);
  }
  static void TearDownTestSuite() { suite_.stop(); }
  static nlohmann::json get_json(const std::string& target, int status = 200) {
    const HttpReply reply = http_get(suite_.port(), target);
    EXPECT_EQ(reply.status, status) << target << ": " << reply.body.substr(0, 300);
    EXPECT_EQ(reply.header("content-type"), "application/json");
    nlohmann::json document = nlohmann::json::parse(reply.body, nullptr, false);
    EXPECT_FALSE(document.is_discarded()) << "not JSON: " << reply.body.substr(0, 200);
    return document;
  }
  static SuiteServer suite_;
};

SuiteServer MarkerApiTest::suite_;

TEST_F(MarkerApiTest, GivesAMarkerTakesTracks) {
  const nlohmann::json tracks = get_json("/api/takes/2/markers");
  EXPECT_EQ(tracks["take"], 2);
  EXPECT_EQ(tracks["format"], "C3D");
  EXPECT_EQ(tracks["frames"], 340);
  EXPECT_EQ(tracks["frame_rate"], 200.0);
  EXPECT_EQ(tracks["first_frame"], 705);
  ASSERT_EQ(tracks["markers"].size(), 55u);
  EXPECT_EQ(tracks["markers"][0]["name"], "L_IAS");
  ASSERT_EQ(tracks["positions"].size(), 340u * 55u * 3u);
  ASSERT_EQ(tracks["samples"].get<std::string>().size(), 340u * 55u);
  // L_FM1 (marker 23) in frame 0 is at (0.13539, 0.10617, -0.29138) m, +Y up: rounded to 0.1 mm.
  EXPECT_NEAR(tracks["positions"][23 * 3].get<double>(), 0.1354, 1e-9);
  EXPECT_NEAR(tracks["positions"][23 * 3 + 1].get<double>(), 0.1062, 1e-9);
  EXPECT_NEAR(tracks["positions"][23 * 3 + 2].get<double>(), -0.2914, 1e-9);
  const std::string samples = tracks["samples"];
  EXPECT_EQ(std::count(samples.begin(), samples.end(), '1'), 340 * 55);  // every sample measured
  ASSERT_EQ(tracks["events"].size(), 7u);
  EXPECT_EQ(tracks["events"][0]["label"], "LHS");
}

TEST_F(MarkerApiTest, MissingSamplesAreMarkedAndHoldNoPosition) {
  const nlohmann::json tracks = get_json("/api/takes/3/markers");
  ASSERT_EQ(tracks["markers"].size(), 51u);
  const std::string samples = tracks["samples"];
  EXPECT_EQ(std::count(samples.begin(), samples.end(), '0'), 305);  // as the reader found them, unfilled
  // Daphnee:LASTC (marker 48) is missing in frames 118 to 120.
  for (int frame : {118, 119, 120}) {
    const size_t at = static_cast<size_t>(frame) * 51 + 48;
    EXPECT_EQ(samples[at], '0') << frame;
    EXPECT_EQ(tracks["positions"][3 * at].get<double>(), 0.0);
  }
  EXPECT_EQ(samples[117 * 51 + 48], '1');
}

TEST_F(MarkerApiTest, ASkeletonTakeHasNoMarkersAndAMarkerTakeNoMotion) {
  EXPECT_NE(get_json("/api/takes/1/markers", 409)["error"].get<std::string>().find("take 1 is a skeleton take"),
            std::string::npos);
  get_json("/api/takes/9/markers", 404);
  get_json("/api/takes/x/markers", 400);
  const std::string line = "take 2 is a marker take (C3D, 55 markers): solve it first: motionwave solve take 2";
  for (const char* route : {"/api/takes/2/motion.glb?body=stick", "/api/takes/2/frames"}) {
    SCOPED_TRACE(route);
    EXPECT_EQ(get_json(route, 409)["error"], line);
  }
  const nlohmann::json take = get_json("/api/takes/2");
  EXPECT_EQ(take["kind"], "marker");
  EXPECT_EQ(take["markers"], 55);
  EXPECT_EQ(take["has_score"], false);
}

TEST_F(MarkerApiTest, ASolvedTakeNamesItsSourceAndTheSourceItsSolvedTake) {
  const nlohmann::json solved = get_json("/api/takes/4");
  EXPECT_EQ(solved["kind"], "skeleton");
  EXPECT_EQ(solved["derived_from"]["take"], 2);
  EXPECT_EQ(solved["derived_from"]["method"], "marker-solve");
  const nlohmann::json source = get_json("/api/takes/2");
  ASSERT_EQ(source["derived_takes"].size(), 1u);
  EXPECT_EQ(source["derived_takes"][0]["take"], 4);
  EXPECT_TRUE(get_json("/api/takes/1")["derived_from"].is_null());
}

}  // namespace
}  // namespace mw::testing

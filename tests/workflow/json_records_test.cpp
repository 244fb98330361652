// Catalogue records and query results as JSON: every field under its documented key, in order, with the values of
// the record it came from (read back out of the printed text), nulls for what is absent.
#include "workflow/json_records.h"

#include <gtest/gtest.h>

#include "compose/seam_report.h"
#include "db/db_test_support.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw {
namespace {

using Json = nlohmann::ordered_json;

std::vector<std::string> keys_of(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  return keys;
}

// The JSON as printed and read back: what a client of --json or the viewer's API receives.
Json printed(const Json& json) { return Json::parse(json.dump()); }

// 005_02 imported with every catalogue field set (Swan Lake, two performers); 005_11 with none.
class JsonRecordsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("json_records_suite");
    if (!library_) return;
    const auto path = mw::testing::data_path("bvh/cmu05/005_02.bvh");
    const std::string bytes = mw::testing::read_data_file("bvh/cmu05/005_02.bvh");
    auto parsed = read_skeleton_motion(path);
    EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
    if (!parsed.ok()) return;
    TakeMetadata metadata = mw::test::sample_metadata();
    metadata.tags = {"rehearsal"};
    auto imported = library_->import_take(metadata, "005_02.bvh", bytes, *parsed);
    EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
    if (imported.ok()) take_ = imported->take_id;
    bare_take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
  }
  static void TearDownTestSuite() { mw::testing::close_suite_library(library_, "json_records_suite"); }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(take_, 0);
    ASSERT_GT(bare_take_, 0);
  }

  static std::unique_ptr<Library> library_;
  static int64_t take_, bare_take_;
};

std::unique_ptr<Library> JsonRecordsTest::library_;
int64_t JsonRecordsTest::take_ = 0;
int64_t JsonRecordsTest::bare_take_ = 0;

TEST_F(JsonRecordsTest, ATakeHasEveryFieldInOrderAndReadsBackToItsRecord) {
  const TakeRecord take = library_->get_take(take_).value();
  const Json json = to_json(take);
  EXPECT_EQ(keys_of(json), (std::vector<std::string>{
                               "id",          "name",           "dance",      "dance_id",   "performers",     "date",
                               "place",       "capture_system", "licence",    "notes",      "tags",           "fields",
                               "source_path", "frames",         "frame_rate", "duration_s", "kind",           "joints",
                               "markers",     "marker_format",  "height_m",   "format",     "original_bytes", "sha256",
                               "unit_scale",  "unit_source",    "clips",      "created_at"}));
  const Json back = printed(json);
  EXPECT_EQ(back, json);
  EXPECT_EQ(back["id"].get<int64_t>(), take_);
  EXPECT_EQ(back["name"], "005_02.bvh");
  EXPECT_EQ(back["dance"], "Swan Lake");
  EXPECT_EQ(back["dance_id"].get<int64_t>(), take.dance_id.value());
  EXPECT_EQ(back["performers"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"Anna Pavlova", "Vaslav Nijinsky"}));
  EXPECT_EQ(back["date"], "2024-03-15");
  EXPECT_EQ(back["place"], "Kyoto studio B");
  EXPECT_EQ(back["capture_system"], "Vicon MX, 12 cameras");
  EXPECT_EQ(back["licence"], "CC BY 4.0, captured for the archive");
  EXPECT_EQ(back["notes"], "second attempt");
  EXPECT_EQ(back["tags"].get<std::vector<std::string>>(), (std::vector<std::string>{"rehearsal"}));
  EXPECT_EQ(back["frames"].get<int>(), 562);
  EXPECT_EQ(back["frame_rate"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(back["duration_s"].get<double>(), 562 / 60.0);
  EXPECT_EQ(back["kind"], "skeleton");
  EXPECT_EQ(back["joints"].get<int>(), 100);
  EXPECT_EQ(back["markers"].get<int>(), 0);
  EXPECT_TRUE(back["marker_format"].is_null());
  EXPECT_EQ(back["height_m"].get<double>(), take.height_m);
  EXPECT_GT(take.height_m, 1.0);
  EXPECT_EQ(back["format"], "bvh");
  EXPECT_EQ(back["original_bytes"].get<int64_t>(), 1706018);  // the file's size
  EXPECT_EQ(back["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(back["sha256"], take.sha256);
  EXPECT_EQ(back["unit_scale"].get<double>(), take.unit_scale);
  EXPECT_EQ(back["unit_source"], take.unit_source);
  EXPECT_FALSE(take.unit_source.empty());
  EXPECT_EQ(back["clips"].get<int>(), 0);
  EXPECT_EQ(back["created_at"], take.created_at);
}

TEST_F(JsonRecordsTest, ATakeOfNoDanceHasNullsForItsDance) {
  const Json json = printed(to_json(library_->get_take(bare_take_).value()));
  EXPECT_TRUE(json["dance"].is_null());
  EXPECT_TRUE(json["dance_id"].is_null());
  EXPECT_TRUE(json["performers"].is_array());
  EXPECT_TRUE(json["performers"].empty());
  EXPECT_EQ(json["name"], "005_11.bvh");
  EXPECT_EQ(json["frames"].get<int>(), 296);

  TakeRecord empty;  // no frame rate: no duration rather than a division by zero
  empty.frame_count = 10;
  EXPECT_EQ(to_json(empty)["duration_s"].get<double>(), 0.0);
}

TEST_F(JsonRecordsTest, ADanceHasItsInfoAndItsTakeCount) {
  const std::vector<DanceRecord> dances = library_->list_dances().value();
  ASSERT_EQ(dances.size(), 1u);
  const Json json = printed(to_json(dances[0]));
  EXPECT_EQ(keys_of(json), (std::vector<std::string>{"id", "title", "genre", "choreographer", "tradition", "notes",
                                                     "tags", "fields", "takes"}));
  EXPECT_EQ(json["id"].get<int64_t>(), dances[0].id);
  EXPECT_EQ(json["title"], "Swan Lake");
  EXPECT_EQ(json["genre"], "ballet");
  EXPECT_EQ(json["choreographer"], "Marius Petipa");
  EXPECT_EQ(json["tradition"], "Russian Imperial");
  EXPECT_EQ(json["notes"], "Act II, white swan adagio");
  EXPECT_EQ(json["tags"].get<std::vector<std::string>>(), (std::vector<std::string>{"classical", "adagio"}));
  EXPECT_EQ(json["takes"].get<int>(), 1);
}

TEST_F(JsonRecordsTest, AClipHasItsTimesAndItsParametersAsJson) {
  ClipSpec spec;
  spec.begin_frame = 30;
  spec.end_frame = 90;
  spec.label = "reach";
  spec.parameters_json = R"({"window_s": 0.5, "method": {"name": "energy"}})";
  const int64_t clip_id = library_->add_clip(bare_take_, spec).value();
  const ClipRecord clip = library_->get_clip(clip_id).value();
  const Json json = printed(to_json(clip, 60.0));
  EXPECT_EQ(keys_of(json), (std::vector<std::string>{"id", "take", "begin_frame", "end_frame", "begin_s", "end_s",
                                                     "label", "method", "parameters", "notes", "tags", "created_at"}));
  EXPECT_EQ(json["id"].get<int64_t>(), clip_id);
  EXPECT_EQ(json["take"].get<int64_t>(), bare_take_);
  EXPECT_EQ(json["begin_frame"].get<int>(), 30);
  EXPECT_EQ(json["end_frame"].get<int>(), 90);
  EXPECT_DOUBLE_EQ(json["begin_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(json["end_s"].get<double>(), 1.5);
  EXPECT_EQ(json["label"], "reach");
  EXPECT_EQ(json["method"], "manual");
  ASSERT_TRUE(json["parameters"].is_object());  // an object, not the text of one
  EXPECT_EQ(json["parameters"]["window_s"].get<double>(), 0.5);
  EXPECT_EQ(json["parameters"]["method"]["name"], "energy");
  EXPECT_TRUE(json["tags"].empty());
  EXPECT_EQ(json["created_at"], clip.created_at);
  EXPECT_TRUE(library_->remove_clip(clip_id).ok());

  // Parameters that are not JSON are kept as their text; without a frame rate the times are 0.
  ClipRecord odd = clip;
  odd.parameters_json = "window=0.5";
  const Json odd_json = to_json(odd, 0.0);
  EXPECT_EQ(odd_json["parameters"], "window=0.5");
  EXPECT_EQ(odd_json["begin_s"].get<double>(), 0.0);
  EXPECT_EQ(odd_json["end_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(to_json(clip, 120.0)["end_s"].get<double>(), 0.75);
}

TEST_F(JsonRecordsTest, SearchHitsSayWhetherTheyAreDancesOrTakes) {
  auto hits = library_->search("Swan");
  ASSERT_TRUE(hits.ok()) << hits.error().message;
  ASSERT_FALSE(hits->empty());
  bool saw_dance = false;
  bool saw_take = false;
  for (const SearchHit& hit : *hits) {
    const Json json = printed(to_json(hit));
    EXPECT_EQ(keys_of(json), (std::vector<std::string>{"kind", "id", "title", "name", "snippet", "rank"}));
    EXPECT_EQ(json["kind"], hit.kind == SearchHit::Kind::Dance ? "dance" : "take");
    EXPECT_EQ(json["id"].get<int64_t>(), hit.id);
    EXPECT_EQ(json["title"], "Swan Lake");
    EXPECT_EQ(json["snippet"], hit.snippet);
    EXPECT_NE(hit.snippet.find("[Swan]"), std::string::npos) << hit.snippet;
    EXPECT_EQ(json["rank"].get<double>(), hit.rank);
    saw_dance |= hit.kind == SearchHit::Kind::Dance;
    if (hit.kind == SearchHit::Kind::Take) {
      saw_take = true;
      EXPECT_EQ(json["id"].get<int64_t>(), take_);
      EXPECT_EQ(json["name"], "005_02.bvh");
    }
  }
  EXPECT_TRUE(saw_dance);
  EXPECT_TRUE(saw_take);
}

TEST(JsonRecords, APoseMatchHasItsClipOrNull) {
  PoseMatch match;
  match.take_id = 3;
  match.frame = 120;
  match.time_s = 1.0;
  match.distance = 0.25f;
  match.row = 999;  // internal to the index: not printed
  const Json without = printed(to_json(match));
  EXPECT_EQ(keys_of(without), (std::vector<std::string>{"take", "clip", "frame", "time_s", "distance"}));
  EXPECT_EQ(without["take"].get<int64_t>(), 3);
  EXPECT_TRUE(without["clip"].is_null());
  EXPECT_EQ(without["frame"].get<int>(), 120);
  EXPECT_EQ(without["time_s"].get<double>(), 1.0);
  EXPECT_EQ(without["distance"].get<double>(), 0.25);
  match.clip_id = 7;
  EXPECT_EQ(printed(to_json(match))["clip"].get<int64_t>(), 7);
}

TEST(JsonRecords, AJoinHasItsPolicyBlendFeetFramesAndAlignments) {
  JoinReport join;
  join.b_name = "clip:7";
  join.join = {100, 12};
  join.layout.policy = InterpolationPolicy::FrontFrameMix;
  join.layout.transition_frames = 15;
  join.layout.transition_begin_frame = 86;
  join.layout.transition_end_frame = 101;
  join.b_alignment.yaw_rad = 0.5;
  join.b_alignment.dx_m = 1.25;
  join.b_alignment.dz_m = -0.75;
  join.b_alignment.dy_m = 9.0;  // the applied alignment's height is not printed
  join.window_distance_m2 = 0.125;
  join.window_alignment.cost_closed_form = 2.0;
  join.window_alignment.cost_refined = 1.5;
  join.window_alignment.closed_form = {0.25, 1.0, 2.0, 0.0};
  join.window_alignment.refined = {0.375, 1.5, 2.5, 0.0625};
  join.pairs_evaluated = 3600;
  join.blend = TransitionBlend::Inertial;
  join.feet_policy = FeetPolicy::Free;
  join.feet.feet_kept = 1;
  join.feet.root_drop_m = 0.03125;

  const Json json = printed(to_json(join));
  EXPECT_EQ(keys_of(json), (std::vector<std::string>{"clip", "policy", "blend", "feet", "frames", "join", "alignment",
                                                     "pairs_evaluated", "transition"}));
  EXPECT_EQ(json["clip"], "clip:7");
  EXPECT_EQ(json["policy"], "front");
  EXPECT_EQ(json["blend"], "inertial");
  EXPECT_EQ(json["feet"]["policy"], "free");
  EXPECT_EQ(json["feet"]["kept"].get<int>(), 1);
  EXPECT_EQ(json["feet"]["root_drop_m"].get<double>(), 0.03125);
  EXPECT_EQ(json["frames"].get<int>(), 15);
  EXPECT_EQ(json["join"]["a_frame"].get<int>(), 100);
  EXPECT_EQ(json["join"]["b_frame"].get<int>(), 12);
  const Json& alignment = json["alignment"];
  EXPECT_EQ(keys_of(alignment), (std::vector<std::string>{"yaw_rad", "dx_m", "dz_m", "cost_closed_form", "cost_refined",
                                                          "window_distance_m2", "closed_form", "refined"}));
  EXPECT_EQ(alignment["yaw_rad"].get<double>(), 0.5);
  EXPECT_EQ(alignment["dx_m"].get<double>(), 1.25);
  EXPECT_EQ(alignment["dz_m"].get<double>(), -0.75);
  EXPECT_EQ(alignment["cost_closed_form"].get<double>(), 2.0);
  EXPECT_EQ(alignment["cost_refined"].get<double>(), 1.5);
  EXPECT_EQ(alignment["window_distance_m2"].get<double>(), 0.125);
  EXPECT_EQ(keys_of(alignment["closed_form"]), (std::vector<std::string>{"yaw_rad", "dx_m", "dz_m", "dy_m"}));
  EXPECT_EQ(alignment["closed_form"]["yaw_rad"].get<double>(), 0.25);
  EXPECT_EQ(alignment["closed_form"]["dz_m"].get<double>(), 2.0);
  EXPECT_EQ(alignment["refined"]["yaw_rad"].get<double>(), 0.375);
  EXPECT_EQ(alignment["refined"]["dx_m"].get<double>(), 1.5);
  EXPECT_EQ(alignment["refined"]["dy_m"].get<double>(), 0.0625);
  EXPECT_EQ(json["pairs_evaluated"].get<int64_t>(), 3600);
  EXPECT_EQ(json["transition"]["begin_frame"].get<int>(), 86);
  EXPECT_EQ(json["transition"]["end_frame"].get<int>(), 101);

  join.layout.policy = InterpolationPolicy::BackFrameMix;
  join.blend = TransitionBlend::Linear;
  join.feet_policy = FeetPolicy::Keep;
  const Json other = to_json(join);
  EXPECT_EQ(other["policy"], "back");
  EXPECT_EQ(other["blend"], "linear");
  EXPECT_EQ(other["feet"]["policy"], "keep");
}

TEST(JsonRecords, ASeamHasTheReportsFieldsByName) {
  SeamQuality seam;
  seam.velocity_jump_m_s = 1.5;
  seam.source_velocity_jump_m_s = 0.5;
  seam.velocity_jump_ratio = 3.0;
  seam.foot_sliding_m = 0.02;
  seam.source_foot_sliding_m = 0.01;
  seam.root_spin_rad = 0.25;
  seam.joint_acceleration_peak_rad_s2 = 40.0;
  seam.source_joint_acceleration_rad_s2 = 20.0;
  const Json json = printed(to_json(seam));
  const std::vector<SeamField> fields = seam_report_fields(seam);
  ASSERT_EQ(json.size(), fields.size() + 1);  // and the targets missed, last
  size_t k = 0;
  for (const auto& [key, value] : json.items()) {
    if (key == "over_targets") break;
    EXPECT_EQ(key, fields[k].name);
    EXPECT_EQ(value.get<double>(), fields[k].value) << key;
    ++k;
  }
  EXPECT_EQ(json["velocity_jump_m_s"].get<double>(), 1.5);
  EXPECT_EQ(json["velocity_jump_ratio"].get<double>(), 3.0);
  EXPECT_EQ(json["root_spin_rad"].get<double>(), 0.25);
  // Ratio 3 over 1.5 and a spin of 0.25 rad miss their targets; 0.02 m of sliding is within the sources' + 0.05.
  EXPECT_EQ(json["over_targets"], Json::array({"velocity_jump_ratio 3 over 1.5", "root_spin_rad 0.25 over 0.01"}));
  seam.velocity_jump_ratio = 1.2;
  seam.root_spin_rad = 0.001;
  seam.foot_sliding_m = 0.07;
  EXPECT_EQ(seam_target_misses(seam), std::vector<std::string>({"foot_sliding_m 0.07 over 0.06"}));
  seam.foot_sliding_m = 0.05;
  EXPECT_TRUE(seam_target_misses(seam).empty());
}

}  // namespace
}  // namespace mw

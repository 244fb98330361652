// Solving a marker take in the library: the real Qualisys capture stored as a marker take, solved, and the solved
// take used as any skeleton take is (its motion, a score, clips, the standard skeleton's bodies).
#include "workflow/solve_take.h"

#include <gtest/gtest.h>

#include <fstream>

#include "body/retarget.h"
#include "db/db_test_support.h"
#include "laban/generate.h"
#include "markers/gap_fill.h"
#include "motion/c3d.h"
#include "workflow/segment_take.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

class SolveTakeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(mw::testing::open_new_library("solve"));
    const std::string bytes = mw::testing::read_data_file("c3d/Qualisys.c3d");
    auto capture = read_c3d(bytes, "Qualisys.c3d");
    ASSERT_TRUE(capture.ok()) << capture.error().message;
    TakeMetadata metadata;
    metadata.dance.title = "Gait trial";
    metadata.capture_system = "Qualisys";
    metadata.licence = "MIT";
    auto imported = library_->import_marker_take(metadata, "Qualisys.c3d", bytes, *capture, MarkerImport{"C3D"});
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    marker_take_ = imported->take_id;
  }

  std::optional<Library> library_;
  int64_t marker_take_ = 0;
};

TEST_F(SolveTakeTest, TheSolvedTakeIsLinkedBothWaysAndPlaysAsAnyTake) {
  SolveTakeOptions options;
  options.solve.threads = 2;
  auto solved = solve_marker_take(*library_, marker_take_, options);
  ASSERT_TRUE(solved.ok()) << solved.error().message;
  EXPECT_EQ(solved->marker_set, "cast");
  EXPECT_FALSE(solved->already_there);
  EXPECT_LE(solved->report.rms_mm, 15.0);
  ASSERT_NE(solved->solved_take_id, marker_take_);

  auto from = library_->derived_from(solved->solved_take_id);
  ASSERT_TRUE(from.ok()) << from.error().message;
  ASSERT_TRUE(from->has_value());
  EXPECT_EQ((*from)->source_take_id, marker_take_);
  EXPECT_NE((*from)->parameters_json.find("\"marker_set\":\"cast\""), std::string::npos);
  EXPECT_NE((*from)->report_json.find("\"rms_mm\""), std::string::npos);
  auto derived = library_->derivations_of(marker_take_);
  ASSERT_TRUE(derived.ok()) << derived.error().message;
  ASSERT_EQ(derived->size(), 1u);
  EXPECT_EQ((*derived)[0].take_id, solved->solved_take_id);

  // The solved take is a skeleton take: its motion loads, it retargets onto the bodies' skeleton, a score is
  // generated from it and it is cut into clips.
  auto motion = library_->load_motion(solved->solved_take_id);
  ASSERT_TRUE(motion.ok()) << motion.error().message;
  EXPECT_EQ(motion->motion.frame_count, 340);
  EXPECT_DOUBLE_EQ(motion->motion.frame_rate, 200.0);
  auto retargeted = retarget_to_standard(motion->skeleton, motion->motion);
  ASSERT_TRUE(retargeted.ok()) << retargeted.error().message;
  EXPECT_TRUE(retargeted->report.missing.empty());
  auto score = generate_score(motion->skeleton, motion->motion);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_FALSE(score->symbols.empty());
  const TakeRecord take = library_->get_take(solved->solved_take_id).value();
  auto clips = segment_take_into_clips(*library_, take, *motion, default_segment_options(SegmentMethod::Energy), false);
  ASSERT_TRUE(clips.ok()) << clips.error().message;
  EXPECT_FALSE(clips->clip_ids.empty());

  // Solving again with the same settings finds the same take.
  auto again = solve_marker_take(*library_, marker_take_, options);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_TRUE(again->already_there);
  EXPECT_EQ(again->solved_take_id, solved->solved_take_id);
}

TEST_F(SolveTakeTest, AnUnknownSetOrASkeletonTakeIsRefusedAndNothingChanges) {
  const std::string before = library_->dump().value();
  SolveTakeOptions options;
  options.marker_set = "no-such-set";
  auto unknown = solve_marker_take(*library_, marker_take_, options);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("no-such-set"), std::string::npos) << unknown.error().message;
  // A set that puts the capture's markers where no pelvis and no limb can be solved from them.
  const std::filesystem::path set_file = mw::testing::scratch_dir("set") / "head-only.json";
  std::ofstream(set_file) << R"({"name": "head-only", "description": "two head markers",
    "markers": [{"name": "L_IAS", "segment": "Head", "offset": [0.05, 0.1, 0.05]},
                {"name": "R_IAS", "segment": "Head", "offset": [-0.05, 0.1, 0.05]}]})";
  options.marker_set = set_file.string();
  auto lacking = solve_marker_take(*library_, marker_take_, options);
  ASSERT_FALSE(lacking.ok());
  EXPECT_NE(lacking.error().message.find("lacks"), std::string::npos) << lacking.error().message;
  EXPECT_EQ(library_->dump().value(), before);
  const int64_t bvh = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
  auto skeleton_take = solve_marker_take(*library_, bvh, SolveTakeOptions{});
  ASSERT_FALSE(skeleton_take.ok());
  EXPECT_EQ(skeleton_take.error().kind, ErrorKind::Conflict) << skeleton_take.error().message;
}

}  // namespace
}  // namespace mw::workflow

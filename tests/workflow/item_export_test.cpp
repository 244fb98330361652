// Exporting a take or clip: its motion (or frames of it, counted from the item's first frame) as BVH on its own or
// the standard skeleton, or as GLB on a body; and a take's original file, byte for byte.
#include "workflow/item_export.h"

#include <gtest/gtest.h>

#include "body/standard_skeleton.h"
#include "motion/bvh.h"
#include "motion/motion_ops.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

// 005_11 (296 frames at 60 fps, 100 joints) with a clip of frames 50-150.
class ItemExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("item_export_suite");
    if (!library_) return;
    take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
    if (take_ == 0) return;
    clip_ = library_->add_clip(take_, {.begin_frame = 50, .end_frame = 150}).value();
    parsed_ = new ParsedMotion(library_->load_motion(take_).value());
  }
  static void TearDownTestSuite() {
    delete parsed_;
    parsed_ = nullptr;
    mw::testing::close_suite_library(library_, "item_export_suite");
  }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(take_, 0);
    ASSERT_GT(clip_, 0);
    ASSERT_NE(parsed_, nullptr);
  }
  static LibraryItem item(ScoreOwner::Kind kind, int64_t id) {
    auto found = find_library_item(*library_, {kind, id});
    EXPECT_TRUE(found.ok()) << (found.ok() ? "" : found.error().message);
    return found.ok() ? *found : LibraryItem{};
  }
  // What the take's frames [begin, end) are as BVH on their own skeleton.
  static std::string take_frames_bvh(int begin, int end) {
    return write_bvh(parsed_->skeleton, extract_frames(parsed_->motion, begin, end).value());
  }

  static std::unique_ptr<Library> library_;
  static ParsedMotion* parsed_;
  static int64_t take_, clip_;
};

std::unique_ptr<Library> ItemExportTest::library_;
ParsedMotion* ItemExportTest::parsed_ = nullptr;
int64_t ItemExportTest::take_ = 0;
int64_t ItemExportTest::clip_ = 0;

TEST_F(ItemExportTest, AWholeTakeIsWrittenAsBvhOnItsOwnSkeleton) {
  auto encoded = export_item_motion(*library_, item(ScoreOwner::Kind::Take, take_), std::nullopt, {}, "take 1");
  ASSERT_TRUE(encoded.ok()) << encoded.error().message;
  EXPECT_EQ(encoded->frames, 296);
  EXPECT_EQ(encoded->bytes, write_bvh(parsed_->skeleton, parsed_->motion));
  EXPECT_TRUE(encoded->retarget_summary.empty());
  EXPECT_TRUE(encoded->body_credit.empty());
  auto again = read_bvh(encoded->bytes, "take.bvh");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->motion.frame_count, 296);
  EXPECT_EQ(again->skeleton.joint_count(), 100);
  EXPECT_DOUBLE_EQ(again->motion.frame_rate, 60.0);
}

TEST_F(ItemExportTest, ARangeIsCountedFromTheItemsFirstFrame) {
  // Frames 10-30 of the clip (50-150) are frames 60-80 of the take.
  auto clip = export_item_motion(*library_, item(ScoreOwner::Kind::Clip, clip_), FrameRange{10, 30}, {}, "clip");
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  EXPECT_EQ(clip->frames, 20);
  EXPECT_EQ(clip->bytes, take_frames_bvh(60, 80));
  // The same frames of the same part of the take, given as a part instead of a clip.
  auto part = export_item_motion(*library_, find_take_range(*library_, take_, {50, 150}).value(), FrameRange{10, 30},
                                 {}, "part");
  ASSERT_TRUE(part.ok()) << part.error().message;
  EXPECT_EQ(part->bytes, clip->bytes);
  // Without a range, the clip's own frames.
  auto whole_clip = export_item_motion(*library_, item(ScoreOwner::Kind::Clip, clip_), std::nullopt, {}, "clip");
  ASSERT_TRUE(whole_clip.ok()) << whole_clip.error().message;
  EXPECT_EQ(whole_clip->frames, 100);
  EXPECT_EQ(whole_clip->bytes, take_frames_bvh(50, 150));
  // A take's range is of the take.
  auto take = export_item_motion(*library_, item(ScoreOwner::Kind::Take, take_), FrameRange{250, 296}, {}, "take");
  ASSERT_TRUE(take.ok()) << take.error().message;
  EXPECT_EQ(take->bytes, take_frames_bvh(250, 296));
}

TEST_F(ItemExportTest, ARangeOutsideTheItemOrEmptyIsRefused) {
  const LibraryItem clip = item(ScoreOwner::Kind::Clip, clip_);
  auto beyond = export_item_motion(*library_, clip, FrameRange{90, 110}, {}, "clip");
  ASSERT_FALSE(beyond.ok());
  // Within the take (frames 140-160 exist) but not within the clip's 100 frames.
  EXPECT_EQ(beyond.error().message, "frame range 90:110 is not within [0, 100) or is empty");
  EXPECT_FALSE(export_item_motion(*library_, clip, FrameRange{30, 30}, {}, "clip").ok());
  EXPECT_FALSE(export_item_motion(*library_, clip, FrameRange{-1, 10}, {}, "clip").ok());

  LibraryItem gone;
  gone.owner = {ScoreOwner::Kind::Take, 999};
  gone.take_id = 999;
  gone.frames = {0, 10};
  auto missing = export_item_motion(*library_, gone, std::nullopt, {}, "take 999");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(missing.error().message, library_->path().string() + ": no take with id 999");
}

TEST_F(ItemExportTest, OnTheStandardSkeletonAndOnABody) {
  const LibraryItem take = item(ScoreOwner::Kind::Take, take_);
  MotionEncoding standard;
  standard.skeleton = "standard";
  auto bvh = export_item_motion(*library_, take, FrameRange{0, 60}, standard, "take 1");
  ASSERT_TRUE(bvh.ok()) << bvh.error().message;
  EXPECT_FALSE(bvh->retarget_summary.empty());
  EXPECT_EQ(bvh->frames, 60);
  auto read = read_bvh(bvh->bytes, "standard.bvh");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->skeleton.joint_count(), kStandardJointCount);
  EXPECT_EQ(read->skeleton.joints[0].name, "Hips");
  EXPECT_EQ(read->motion.frame_count, 60);

  MotionEncoding glb;
  glb.format = "glb";
  glb.body = "skeleton";  // the body whose licence needs a credit line
  auto body = export_item_motion(*library_, take, FrameRange{0, 30}, glb, "take 1");
  ASSERT_TRUE(body.ok()) << body.error().message;
  EXPECT_EQ(body->bytes.substr(0, 4), "glTF");
  EXPECT_EQ(body->frames, 30);
  const BodyRecord record = library_->get_body("skeleton").value();
  EXPECT_FALSE(record.credit.empty());
  EXPECT_EQ(body->body_credit, record.credit);
  EXPECT_EQ(body->body_licence, "CC BY 3.0");
  EXPECT_FALSE(body->retarget_summary.empty());

  glb.body = "nobody";
  auto unknown = export_item_motion(*library_, take, FrameRange{0, 30}, glb, "take 1");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(unknown.error().message,
            library_->path().string() + ": no body named \"nobody\" (motionwave body list shows them)");
}

TEST_F(ItemExportTest, TheOriginalIsTheImportedFileAndNotAClipsToGive) {
  auto original = export_item_original(*library_, item(ScoreOwner::Kind::Take, take_));
  ASSERT_TRUE(original.ok()) << original.error().message;
  EXPECT_EQ(*original, mw::testing::read_data_file("bvh/cmu05/005_11.bvh"));
  // A part of a take is still its take: the whole file.
  auto part = export_item_original(*library_, find_take_range(*library_, take_, {0, 10}).value());
  ASSERT_TRUE(part.ok()) << part.error().message;
  EXPECT_EQ(part->size(), original->size());

  auto clip = export_item_original(*library_, item(ScoreOwner::Kind::Clip, clip_));
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().message, "clip " + std::to_string(clip_) + " is frames 50:150 of take " +
                                      std::to_string(take_) + "; the original file is the whole take's");

  LibraryItem gone;
  gone.owner = {ScoreOwner::Kind::Take, 999};
  gone.take_id = 999;
  auto missing = export_item_original(*library_, gone);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
}

}  // namespace
}  // namespace mw::workflow

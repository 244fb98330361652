// Clip references: parsing, and what a clip, a take and a part of a take bring (motion and score).
#include "workflow/clip_source.h"

#include <gtest/gtest.h>

#include "laban/generate.h"
#include "laban/splice.h"
#include "workflow/library_item.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

TEST(ClipRef, ParsesClipsTakesRangesAndFiles) {
  auto clip = parse_clip_ref("clip:7");
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->kind, ClipRef::Kind::Clip);
  EXPECT_EQ(clip->id, 7);
  EXPECT_FALSE(clip->range);
  auto part = parse_clip_ref("take:3:10-240");
  ASSERT_TRUE(part.ok());
  EXPECT_EQ(part->kind, ClipRef::Kind::Take);
  EXPECT_EQ(part->id, 3);
  ASSERT_TRUE(part->range);
  EXPECT_EQ(*part->range, (FrameRange{10, 240}));
  auto file = parse_clip_ref("walks/a.bvh");
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(file->kind, ClipRef::Kind::File);
  EXPECT_EQ(file->file, "walks/a.bvh");
  EXPECT_TRUE(is_library_ref("take:1"));
  EXPECT_FALSE(is_library_ref("a.bvh"));
}

TEST(ClipRef, RefusesBadIdsAndRanges) {
  for (const char* bad : {"clip:", "clip:0", "clip:-1", "take:x", "take:1e3"}) {
    auto ref = parse_clip_ref(bad);
    ASSERT_FALSE(ref.ok()) << bad;
    EXPECT_NE(ref.error().message.find("is not clip:ID, take:ID or take:ID:BEGIN-END"), std::string::npos);
  }
  for (const char* bad : {"take:1:5", "take:1:a-9", "clip:2:0-10"}) {
    auto ref = parse_clip_ref(bad);
    ASSERT_FALSE(ref.ok()) << bad;
    EXPECT_NE(ref.error().message.find("the frame range is BEGIN-END"), std::string::npos);
  }
}

class ClipSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(mw::testing::open_new_library("clips"));
    take_id_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");  // 562 frames
    ASSERT_GT(take_id_, 0);
    clip_id_ = library_->add_clip(take_id_, {.begin_frame = 100, .end_frame = 400, .label = "turn"}).value();
    access_ = [this]() -> const Library* { return &*library_; };
  }

  std::optional<Library> library_;
  int64_t take_id_ = 0;
  int64_t clip_id_ = 0;
  LibraryAccess access_;
};

TEST_F(ClipSourceTest, AClipBringsItsFramesAndItsTakesScoreCutToIt) {
  auto none = resolve_clip_source("clip:" + std::to_string(clip_id_), access_);
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_EQ(none->motion.frame_count, 300);
  EXPECT_FALSE(none->score);
  const ParsedMotion parsed = library_->load_motion(take_id_).value();
  const Score take_score = generate_score(parsed.skeleton, parsed.motion).value();
  ASSERT_TRUE(library_->save_score(ScoreOwner{ScoreOwner::Kind::Take, take_id_}, take_score, "generated"));
  auto clip = resolve_clip_source("clip:" + std::to_string(clip_id_), access_);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  ASSERT_TRUE(clip->score);
  const double rate = parsed.motion.frame_rate;
  EXPECT_EQ(clip->score->symbols.size(), trim_score(take_score, 100 / rate, 400 / rate).symbols.size());
  auto whole = resolve_clip_source("take:" + std::to_string(take_id_), access_);
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole->motion.frame_count, parsed.motion.frame_count);
  ASSERT_TRUE(whole->score);
  EXPECT_EQ(whole->score->symbols.size(), take_score.symbols.size());
}

TEST_F(ClipSourceTest, APartOfATakeIsCutAndABadRangeNamesTheReference) {
  auto part = resolve_clip_source("take:" + std::to_string(take_id_) + ":0-120", access_);
  ASSERT_TRUE(part.ok()) << part.error().message;
  EXPECT_EQ(part->motion.frame_count, 120);
  EXPECT_EQ(part->name, "take:" + std::to_string(take_id_) + ":0-120");
  const std::string beyond = "take:" + std::to_string(take_id_) + ":0-999999";
  auto bad = resolve_clip_source(beyond, access_);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind(beyond + ": ", 0), 0u) << bad.error().message;
  auto missing = resolve_clip_source("clip:999", access_);
  ASSERT_FALSE(missing.ok());
  EXPECT_FALSE(resolve_clip_source("clip:1", [] { return static_cast<const Library*>(nullptr); }).ok());
}

TEST_F(ClipSourceTest, AClipsOwnScoreWinsAndTheItemScoreFollowsTheSameRule) {
  const ParsedMotion parsed = library_->load_motion(take_id_).value();
  const Score take_score = generate_score(parsed.skeleton, parsed.motion).value();
  ASSERT_TRUE(library_->save_score(ScoreOwner{ScoreOwner::Kind::Take, take_id_}, take_score, "generated"));
  auto item = find_library_item(*library_, ScoreOwner{ScoreOwner::Kind::Clip, clip_id_});
  ASSERT_TRUE(item.ok());
  EXPECT_EQ(item->frames, (FrameRange{100, 400}));
  auto own = generate_item_score(*library_, *item, {});
  ASSERT_TRUE(own.ok()) << own.error().message;
  EXPECT_EQ(own->clip_id, clip_id_);
  ASSERT_TRUE(library_->save_score(item->owner, *own, "generated"));
  auto found = find_item_score(*library_, *item);
  ASSERT_TRUE(found.ok());
  ASSERT_TRUE(found->has_value());
  EXPECT_EQ((*found)->symbols.size(), own->symbols.size());
  auto source = resolve_clip_source("clip:" + std::to_string(clip_id_), access_);
  ASSERT_TRUE(source.ok());
  EXPECT_EQ(source->score->symbols.size(), own->symbols.size());
}

}  // namespace
}  // namespace mw::workflow

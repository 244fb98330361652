// Takes, clips and parts of takes as library items: their frames in the take, their motion cut to those frames, and
// the score that stands for them (a clip's own, else its take's cut to it).
#include "workflow/library_item.h"

#include <gtest/gtest.h>

#include "laban/splice.h"
#include "motion/motion_ops.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

Score hand_score() {
  Symbol symbol;
  symbol.part = BodyPart::ArmUpperRight;
  symbol.direction = Direction::Forward;
  symbol.level = Level::High;
  symbol.start_s = 0.5;
  symbol.duration_s = 0.5;
  Score score;
  score.symbols = {symbol};
  score.normalize();
  return score;
}

// 005_02 (562 frames at 60 fps) with a generated score, a clip of frames 100-400 without a score of its own and a
// clip of frames 400-562 with a hand-made one; 005_11 without any score, with a clip of frames 0-100.
class LibraryItemTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("library_item_suite");
    if (!library_) return;
    take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");
    bare_take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
    if (take_ == 0 || bare_take_ == 0) return;
    plain_clip_ = library_->add_clip(take_, {.begin_frame = 100, .end_frame = 400}).value();
    own_clip_ = library_->add_clip(take_, {.begin_frame = 400, .end_frame = 562}).value();
    bare_clip_ = library_->add_clip(bare_take_, {.begin_frame = 0, .end_frame = 100}).value();
    const ParsedMotion parsed = library_->load_motion(take_).value();
    auto generated = generate_score(parsed.skeleton, parsed.motion);
    EXPECT_TRUE(generated.ok()) << (generated.ok() ? "" : generated.error().message);
    if (!generated.ok()) return;
    EXPECT_TRUE(library_->save_score({ScoreOwner::Kind::Take, take_}, *generated, "generated").ok());
    EXPECT_TRUE(library_->save_score({ScoreOwner::Kind::Clip, own_clip_}, hand_score(), "hand").ok());
    // The scores as stored and read back, which is what the items are given.
    take_score_ = new Score(library_->load_score({ScoreOwner::Kind::Take, take_}).value().value());
  }
  static void TearDownTestSuite() {
    delete take_score_;
    take_score_ = nullptr;
    mw::testing::close_suite_library(library_, "library_item_suite");
  }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(take_, 0);
    ASSERT_GT(bare_clip_, 0);
    ASSERT_NE(take_score_, nullptr);
    ASSERT_FALSE(take_score_->symbols.empty());
  }
  static LibraryItem item(ScoreOwner::Kind kind, int64_t id) {
    auto found = find_library_item(*library_, {kind, id});
    EXPECT_TRUE(found.ok()) << (found.ok() ? "" : found.error().message);
    return found.ok() ? *found : LibraryItem{};
  }
  static std::optional<Score> item_score(const LibraryItem& of) {
    auto score = find_item_score(*library_, of);
    EXPECT_TRUE(score.ok()) << (score.ok() ? "" : score.error().message);
    return score.ok() ? *score : std::nullopt;
  }

  static std::unique_ptr<Library> library_;
  static Score* take_score_;
  static int64_t take_, bare_take_, plain_clip_, own_clip_, bare_clip_;
};

std::unique_ptr<Library> LibraryItemTest::library_;
Score* LibraryItemTest::take_score_ = nullptr;
int64_t LibraryItemTest::take_ = 0;
int64_t LibraryItemTest::bare_take_ = 0;
int64_t LibraryItemTest::plain_clip_ = 0;
int64_t LibraryItemTest::own_clip_ = 0;
int64_t LibraryItemTest::bare_clip_ = 0;

TEST_F(LibraryItemTest, ATakeIsAllItsFramesAtItsRate) {
  const LibraryItem take = item(ScoreOwner::Kind::Take, take_);
  EXPECT_EQ(take.owner.kind, ScoreOwner::Kind::Take);
  EXPECT_EQ(take.owner.id, take_);
  EXPECT_EQ(take.take_id, take_);
  EXPECT_EQ(take.frames, (FrameRange{0, 562}));
  EXPECT_DOUBLE_EQ(take.frame_rate, 60.0);
  EXPECT_FALSE(take.take_part);
  EXPECT_EQ(item(ScoreOwner::Kind::Take, bare_take_).frames, (FrameRange{0, 296}));
}

TEST_F(LibraryItemTest, AClipIsItsFramesOfItsTake) {
  const LibraryItem clip = item(ScoreOwner::Kind::Clip, plain_clip_);
  EXPECT_EQ(clip.owner.kind, ScoreOwner::Kind::Clip);
  EXPECT_EQ(clip.owner.id, plain_clip_);
  EXPECT_EQ(clip.take_id, take_);
  EXPECT_EQ(clip.frames, (FrameRange{100, 400}));
  EXPECT_DOUBLE_EQ(clip.frame_rate, 60.0);
  EXPECT_FALSE(clip.take_part);
  EXPECT_EQ(item(ScoreOwner::Kind::Clip, bare_clip_).take_id, bare_take_);
}

TEST_F(LibraryItemTest, AMissingTakeOrClipIsNotFound) {
  auto take = find_library_item(*library_, {ScoreOwner::Kind::Take, 999});
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(take.error().message, library_->path().string() + ": no take with id 999");
  auto clip = find_library_item(*library_, {ScoreOwner::Kind::Clip, 999});
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(clip.error().message, library_->path().string() + ": no clip with id 999");
  auto part = find_take_range(*library_, 999, {0, 10});
  ASSERT_FALSE(part.ok());
  EXPECT_EQ(part.error().kind, ErrorKind::NotFound);
}

TEST_F(LibraryItemTest, APartOfATakeIsCheckedWhenItsMotionIsCut) {
  auto part = find_take_range(*library_, take_, {10, 70});
  ASSERT_TRUE(part.ok()) << part.error().message;
  EXPECT_TRUE(part->take_part);
  EXPECT_EQ(part->owner.kind, ScoreOwner::Kind::Take);
  EXPECT_EQ(part->take_id, take_);
  EXPECT_EQ(part->frames, (FrameRange{10, 70}));
  EXPECT_DOUBLE_EQ(part->frame_rate, 60.0);

  auto beyond = find_take_range(*library_, take_, {500, 600});
  ASSERT_TRUE(beyond.ok());  // found; the frames are checked against the take when the motion is cut
  auto motion = load_item_motion(*library_, *beyond);
  ASSERT_FALSE(motion.ok());
  EXPECT_EQ(motion.error().message, "frame range 500:600 is not within [0, 562) or is empty");
  auto empty = find_take_range(*library_, take_, {20, 20});
  ASSERT_TRUE(empty.ok());
  EXPECT_FALSE(load_item_motion(*library_, *empty).ok());
}

TEST_F(LibraryItemTest, TheMotionIsCutToTheItemsFrames) {
  const ParsedMotion whole = library_->load_motion(take_).value();
  auto take = load_item_motion(*library_, item(ScoreOwner::Kind::Take, take_));
  ASSERT_TRUE(take.ok()) << take.error().message;
  EXPECT_EQ(take->motion.frame_count, 562);
  EXPECT_EQ(take->motion.root_positions, whole.motion.root_positions);
  EXPECT_EQ(take->skeleton.joint_count(), 100);

  auto clip = load_item_motion(*library_, item(ScoreOwner::Kind::Clip, plain_clip_));
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  const Motion frames_100_400 = extract_frames(whole.motion, 100, 400).value();
  EXPECT_EQ(clip->motion.frame_count, 300);
  EXPECT_EQ(clip->motion.local_rotations, frames_100_400.local_rotations);
  EXPECT_EQ(clip->motion.root_positions, frames_100_400.root_positions);
  EXPECT_DOUBLE_EQ(clip->motion.frame_rate, 60.0);
  EXPECT_EQ(clip->skeleton.joint_count(), whole.skeleton.joint_count());

  auto part = load_item_motion(*library_, find_take_range(*library_, take_, {10, 70}).value());
  ASSERT_TRUE(part.ok()) << part.error().message;
  EXPECT_EQ(part->motion.frame_count, 60);
  EXPECT_EQ(part->motion.root_positions, extract_frames(whole.motion, 10, 70).value().root_positions);
}

TEST_F(LibraryItemTest, TheOwnScoreIsTheOwnersAlone) {
  auto take = load_own_score(*library_, item(ScoreOwner::Kind::Take, take_));
  ASSERT_TRUE(take.ok()) << take.error().message;
  ASSERT_TRUE(take->has_value());
  EXPECT_EQ((*take)->symbols, take_score_->symbols);
  auto plain = load_own_score(*library_, item(ScoreOwner::Kind::Clip, plain_clip_));
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_FALSE(plain->has_value());  // its take's score is not its own
  auto own = load_own_score(*library_, item(ScoreOwner::Kind::Clip, own_clip_));
  ASSERT_TRUE(own.ok()) << own.error().message;
  ASSERT_TRUE(own->has_value());
  EXPECT_EQ((*own)->symbols, hand_score().symbols);

  LibraryItem gone;
  gone.owner = {ScoreOwner::Kind::Clip, 999};
  auto missing = load_own_score(*library_, gone);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
}

TEST_F(LibraryItemTest, AClipsOwnScoreWinsElseItsTakesIsCutToIt) {
  const std::optional<Score> own = item_score(item(ScoreOwner::Kind::Clip, own_clip_));
  ASSERT_TRUE(own);
  EXPECT_EQ(own->symbols, hand_score().symbols);

  const std::optional<Score> plain = item_score(item(ScoreOwner::Kind::Clip, plain_clip_));
  ASSERT_TRUE(plain);
  const Score cut = trim_score(*take_score_, 100 / 60.0, 400 / 60.0);
  ASSERT_FALSE(cut.symbols.empty());
  EXPECT_EQ(plain->symbols, cut.symbols);
  for (const Symbol& symbol : plain->symbols) EXPECT_LE(symbol.end_s(), 5.0 + 1e-9);  // time 0 at frame 100

  const std::optional<Score> whole = item_score(item(ScoreOwner::Kind::Take, take_));
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->symbols, take_score_->symbols);
  const std::optional<Score> part = item_score(find_take_range(*library_, take_, {60, 240}).value());
  ASSERT_TRUE(part);
  EXPECT_EQ(part->symbols, trim_score(*take_score_, 1.0, 4.0).symbols);
}

TEST_F(LibraryItemTest, WithoutScoresThereIsNoItemScore) {
  EXPECT_FALSE(item_score(item(ScoreOwner::Kind::Take, bare_take_)));
  EXPECT_FALSE(item_score(item(ScoreOwner::Kind::Clip, bare_clip_)));
  EXPECT_FALSE(item_score(find_take_range(*library_, bare_take_, {0, 50}).value()));
}

TEST_F(LibraryItemTest, AGeneratedScoreIsOfTheItemsMotionWithItsIds) {
  const LibraryItem clip = item(ScoreOwner::Kind::Clip, plain_clip_);
  std::vector<std::string> warnings;
  auto generated = generate_item_score(*library_, clip, {}, &warnings);
  ASSERT_TRUE(generated.ok()) << generated.error().message;
  EXPECT_EQ(generated->take_id, take_);
  EXPECT_EQ(generated->clip_id, plain_clip_);
  const ParsedMotion cut = load_item_motion(*library_, clip).value();
  const Score direct = generate_score(cut.skeleton, cut.motion).value();
  EXPECT_EQ(generated->symbols, direct.symbols);
  EXPECT_LE(generated->duration_s(), 300 / 60.0 + 1e-9);

  auto take = generate_item_score(*library_, item(ScoreOwner::Kind::Take, bare_take_), {});
  ASSERT_TRUE(take.ok()) << take.error().message;
  EXPECT_EQ(take->take_id, bare_take_);
  EXPECT_FALSE(take->clip_id);
  EXPECT_FALSE(take->symbols.empty());

  auto beyond = generate_item_score(*library_, find_take_range(*library_, take_, {500, 600}).value(), {});
  ASSERT_FALSE(beyond.ok());
  EXPECT_NE(beyond.error().message.find("500:600"), std::string::npos) << beyond.error().message;
}

}  // namespace
}  // namespace mw::workflow

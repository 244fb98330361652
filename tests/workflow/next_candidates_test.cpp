// What may follow a reference in a composition: never a clip or take overlapping the reference's own frames.
#include "workflow/next_candidates.h"

#include <gtest/gtest.h>

#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

class NextCandidatesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(mw::testing::open_new_library("next"));
    take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");  // 562 frames
    other_take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_06.bvh");
    ASSERT_GT(take_, 0);
    ASSERT_GT(other_take_, 0);
    first_ = library_->add_clip(take_, {.begin_frame = 0, .end_frame = 200}).value();
    middle_ = library_->add_clip(take_, {.begin_frame = 150, .end_frame = 350}).value();
    last_ = library_->add_clip(take_, {.begin_frame = 350, .end_frame = 562}).value();
  }
  std::vector<std::string> after(const std::string& reference) {
    auto ref = parse_clip_ref(reference);
    EXPECT_TRUE(ref.ok()) << reference;
    auto refs = list_next_candidates(*library_, *ref);
    EXPECT_TRUE(refs.ok()) << (refs.ok() ? "" : refs.error().message);
    return refs.ok() ? *refs : std::vector<std::string>{};
  }
  std::string clip(int64_t id) { return "clip:" + std::to_string(id); }
  std::string take(int64_t id) { return "take:" + std::to_string(id); }

  std::optional<Library> library_;
  int64_t take_ = 0, other_take_ = 0, first_ = 0, middle_ = 0, last_ = 0;
};

TEST_F(NextCandidatesTest, AClipIsNotFollowedByItselfOrAClipSharingItsFrames) {
  // clip 1 is frames 0-200: the middle clip (150-350) shares 150-200; the last (350-562) and the other take do not.
  EXPECT_EQ(after(clip(first_)), (std::vector<std::string>{clip(last_), take(other_take_)}));
  // The middle clip (150-350) overlaps the first; the last starts where it ends, so it may follow.
  EXPECT_EQ(after(clip(middle_)), (std::vector<std::string>{clip(last_), take(other_take_)}));
}

TEST_F(NextCandidatesTest, PartsAndWholeTakesLeaveOutWhatTheyCover) {
  EXPECT_EQ(after("take:" + std::to_string(take_) + ":360-400"),
            (std::vector<std::string>{clip(first_), clip(middle_), take(other_take_)}));
  // A range that ends where a clip begins does not overlap it (ranges are half-open).
  EXPECT_EQ(after("take:" + std::to_string(take_) + ":200-350"),
            (std::vector<std::string>{clip(first_), clip(last_), take(other_take_)}));
  EXPECT_EQ(after(take(take_)), (std::vector<std::string>{take(other_take_)}));
  EXPECT_EQ(after(take(other_take_)), (std::vector<std::string>{clip(first_), clip(middle_), clip(last_)}));
}

TEST_F(NextCandidatesTest, AFileSharesNoFramesAndAMissingClipIsAnError) {
  EXPECT_EQ(after("walk.bvh").size(), 4u);
  auto missing = list_next_candidates(*library_, *parse_clip_ref("clip:99"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("99"), std::string::npos) << missing.error().message;
}

}  // namespace
}  // namespace mw::workflow

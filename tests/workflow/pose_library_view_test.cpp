// The library as the pose index sees it: its path, generation, takes and clips as the catalogue has them, and a
// loader of its motions; an index built from the view is current for it until the library changes.
#include "workflow/pose_library_view.h"

#include <gtest/gtest.h>

#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

// 005_02 (562 frames at 60 fps) with two clips and 131_03 (1102 frames at 120 fps) without.
class PoseLibraryViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("pose_library_view_suite");
    if (!library_) return;
    dance_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");
    hop_ = mw::testing::import_data_file(*library_, "bvh/cmu131/131_03.bvh");
    if (dance_ == 0) return;
    late_ = library_->add_clip(dance_, {.begin_frame = 300, .end_frame = 562}).value();
    early_ = library_->add_clip(dance_, {.begin_frame = 0, .end_frame = 300}).value();
  }
  static void TearDownTestSuite() { mw::testing::close_suite_library(library_, "pose_library_view_suite"); }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(dance_, 0);
    ASSERT_GT(hop_, 0);
    ASSERT_GT(early_, 0);
  }
  static PoseLibraryView view() {
    auto made = pose_library_view(*library_);
    EXPECT_TRUE(made.ok()) << (made.ok() ? "" : made.error().message);
    return made.ok() ? std::move(*made) : PoseLibraryView{};
  }

  static std::unique_ptr<Library> library_;
  static int64_t dance_, hop_, late_, early_;
};

std::unique_ptr<Library> PoseLibraryViewTest::library_;
int64_t PoseLibraryViewTest::dance_ = 0;
int64_t PoseLibraryViewTest::hop_ = 0;
int64_t PoseLibraryViewTest::late_ = 0;
int64_t PoseLibraryViewTest::early_ = 0;

TEST_F(PoseLibraryViewTest, HoldsTheLibrarysPathGenerationTakesAndClips) {
  const PoseLibraryView seen = view();
  EXPECT_EQ(seen.library_path, library_->path());
  EXPECT_EQ(seen.generation, library_->generation().value());
  EXPECT_GT(seen.generation, 0);
  ASSERT_EQ(seen.takes.size(), 2u);
  EXPECT_EQ(seen.takes[0].take_id, dance_);
  EXPECT_EQ(seen.takes[0].name, "005_02.bvh");
  EXPECT_EQ(seen.takes[0].frame_count, 562);
  EXPECT_DOUBLE_EQ(seen.takes[0].frame_rate, 60.0);
  EXPECT_EQ(seen.takes[1].take_id, hop_);
  EXPECT_EQ(seen.takes[1].name, "131_03.bvh");
  EXPECT_EQ(seen.takes[1].frame_count, 1102);
  EXPECT_DOUBLE_EQ(seen.takes[1].frame_rate, 120.0);
  // The clips as the catalogue lists them: by take and begin frame.
  ASSERT_EQ(seen.clips.size(), 2u);
  EXPECT_EQ(seen.clips[0].clip_id, early_);
  EXPECT_EQ(seen.clips[0].take_id, dance_);
  EXPECT_EQ(seen.clips[0].begin_frame, 0);
  EXPECT_EQ(seen.clips[0].end_frame, 300);
  EXPECT_EQ(seen.clips[1].clip_id, late_);
  EXPECT_EQ(seen.clips[1].begin_frame, 300);
  EXPECT_EQ(seen.clips[1].end_frame, 562);
}

TEST_F(PoseLibraryViewTest, LoadsMotionsFromTheLibrary) {
  const PoseLibraryView seen = view();
  ASSERT_TRUE(seen.load_motion);
  auto hop = seen.load_motion(hop_);
  ASSERT_TRUE(hop.ok()) << hop.error().message;
  EXPECT_EQ(hop->motion.frame_count, 1102);
  EXPECT_EQ(hop->skeleton.joint_count(), 31);
  EXPECT_EQ(hop->motion.root_positions, library_->load_motion(hop_).value().motion.root_positions);
  auto missing = seen.load_motion(999);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(missing.error().message, library_->path().string() + ": no take with id 999");
}

TEST(PoseLibraryView, AnEmptyLibraryHasNoTakesOrClips) {
  Library library = mw::testing::open_new_library("empty");
  auto seen = pose_library_view(library);
  ASSERT_TRUE(seen.ok()) << seen.error().message;
  EXPECT_TRUE(seen->takes.empty());
  EXPECT_TRUE(seen->clips.empty());
  EXPECT_EQ(seen->library_path, library.path());
  EXPECT_EQ(seen->generation, library.generation().value());
}

// An index built from a view is current for a view made afterwards, and stale once a clip is added: the view
// carries what the index checks. The clip is removed again at the end.
TEST_F(PoseLibraryViewTest, AnIndexIsCurrentForTheViewItWasBuiltFromUntilTheLibraryChanges) {
  const PoseLibraryView before = view();
  EXPECT_EQ(pose_index_status(before).state, PoseIndexState::Missing);
  PoseIndexOpenOptions options;
  options.build.params.algorithm = PoseIndexAlgorithm::Linear;  // no tree to build: fast
  auto index = pose_index_open(before, options);
  ASSERT_TRUE(index.ok()) << index.error().message;
  EXPECT_EQ(index->info().source.library_generation, before.generation);
  EXPECT_EQ(index->info().source.clips.size(), 2u);
  EXPECT_EQ(pose_index_status(view()).state, PoseIndexState::Current) << pose_index_status(view()).reason;

  const int64_t added = library_->add_clip(hop_, {.begin_frame = 0, .end_frame = 120}).value();
  const PoseLibraryView after = view();
  EXPECT_GT(after.generation, before.generation);
  ASSERT_EQ(after.clips.size(), 3u);
  EXPECT_EQ(after.clips[2].clip_id, added);
  EXPECT_EQ(after.clips[2].take_id, hop_);
  const PoseIndexStatus stale = pose_index_status(after);
  EXPECT_EQ(stale.state, PoseIndexState::Stale);
  EXPECT_FALSE(stale.reason.empty());
  ASSERT_TRUE(library_->remove_clip(added).ok());
  EXPECT_EQ(view().clips.size(), 2u);
}

}  // namespace
}  // namespace mw::workflow

// The index beside the library: built on first use, found stale after any change, never answering for another
// library or generation.
#include "index/pose_index_store.h"

#include <gtest/gtest.h>

#include <fstream>

#include "index/index_test_support.h"

namespace mw {
namespace {

using mw::testing::import_data_files;
using mw::testing::library_view;
using mw::testing::scratch_dir;

class PoseIndexStore : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("store");
    auto library = Library::open(dir_ / "lib.db", OpenMode::CreateIfMissing);
    ASSERT_TRUE(library.ok());
    library_.emplace(std::move(*library));
    takes_ = import_data_files(*library_, {"bvh/cmu05/005_11.bvh", "bvh/wspr/walk.bvh"});
  }
  std::filesystem::path dir_;
  std::optional<Library> library_;
  std::vector<int64_t> takes_;
};

TEST_F(PoseIndexStore, LivesBesideTheLibrary) {
  EXPECT_EQ(pose_index_path_for(dir_ / "lib.db"), dir_ / "lib.db.poseindex");
}

TEST_F(PoseIndexStore, AMissingIndexIsBuiltOnFirstUse) {
  const PoseLibraryView view = library_view(*library_);
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Missing);
  std::vector<std::string> notices;
  PoseIndexOpenOptions options;
  options.notice = [&](const std::string& message) { notices.push_back(message); };
  auto index = pose_index_open(view, options);
  ASSERT_TRUE(index.ok()) << index.error().message;
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find("no pose index"), std::string::npos) << notices[0];
  EXPECT_EQ(index->info().row_count, 296 + 344);
  const PoseIndexStatus status = pose_index_status(view);
  EXPECT_EQ(status.state, PoseIndexState::Current) << status.reason;
  EXPECT_GT(status.size_bytes, 0u);
  // The second use loads it, silently.
  notices.clear();
  ASSERT_TRUE(pose_index_open(view, options).ok());
  EXPECT_TRUE(notices.empty());
}

TEST_F(PoseIndexStore, AnImportMakesItStaleAndItIsRebuiltOrRefused) {
  ASSERT_TRUE(pose_index_open(library_view(*library_), {}).ok());
  import_data_files(*library_, {"bvh/cmu05/005_06.bvh"});
  const PoseLibraryView view = library_view(*library_);
  const PoseIndexStatus status = pose_index_status(view);
  EXPECT_EQ(status.state, PoseIndexState::Stale);
  EXPECT_NE(status.reason.find("generation"), std::string::npos) << status.reason;

  PoseIndexOpenOptions refuse;
  refuse.rebuild = false;
  auto refused = pose_index_open(view, refuse);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("stale"), std::string::npos) << refused.error().message;
  // The library speaks of the library: what is stale and that it must be rebuilt; the command adds its flags.
  EXPECT_NE(refused.error().message.find("must be rebuilt"), std::string::npos) << refused.error().message;
  EXPECT_EQ(refused.error().message.find("--"), std::string::npos) << refused.error().message;
  EXPECT_EQ(refused.error().message.find("motionwave"), std::string::npos) << refused.error().message;
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Stale);  // refusing changes nothing

  std::string notice;
  PoseIndexOpenOptions rebuild;
  rebuild.notice = [&](const std::string& message) { notice = message; };
  auto index = pose_index_open(view, rebuild);
  ASSERT_TRUE(index.ok());
  EXPECT_NE(notice.find("stale"), std::string::npos) << notice;
  EXPECT_EQ(index->info().takes.size(), 3u);
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Current);
}

TEST_F(PoseIndexStore, AClipChangeMakesItStale) {
  ASSERT_TRUE(pose_index_open(library_view(*library_), {}).ok());
  ClipSpec clip;
  clip.begin_frame = 10;
  clip.end_frame = 100;
  clip.label = "phrase";
  auto clip_id = library_->add_clip(takes_[0], clip);
  ASSERT_TRUE(clip_id.ok());
  const PoseLibraryView view = library_view(*library_);
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Stale);
  auto index = pose_index_open(view, {});
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(index->clip_at(takes_[0], 50), *clip_id);
}

TEST_F(PoseIndexStore, AnIndexOfAnotherLibraryOrOtherTakesDoesNotAnswer) {
  ASSERT_TRUE(pose_index_open(library_view(*library_), {}).ok());
  // Another library file, with the index copied beside it: same generation, but another path.
  std::filesystem::copy_file(dir_ / "lib.db.poseindex", dir_ / "copy.db.poseindex");
  PoseLibraryView copy = library_view(*library_);
  copy.library_path = dir_ / "copy.db";
  const PoseIndexStatus copied = pose_index_status(copy);
  EXPECT_EQ(copied.state, PoseIndexState::Stale);
  EXPECT_NE(copied.reason.find("built for the library"), std::string::npos) << copied.reason;
  // The same path and generation but other takes (as if the file had been replaced).
  PoseLibraryView other = library_view(*library_);
  other.takes.pop_back();
  EXPECT_EQ(pose_index_status(other).state, PoseIndexState::Stale);
}

TEST_F(PoseIndexStore, ADamagedIndexIsUnreadableAndRebuilt) {
  std::ofstream(dir_ / "lib.db.poseindex") << "garbage";
  const PoseLibraryView view = library_view(*library_);
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Unreadable);
  PoseIndexOpenOptions refuse;
  refuse.rebuild = false;
  auto refused = pose_index_open(view, refuse);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("cannot be read"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("must be rebuilt"), std::string::npos) << refused.error().message;
  ASSERT_TRUE(pose_index_open(view, {}).ok());
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Current);
}

TEST_F(PoseIndexStore, TakesThatCannotBeMappedAreLeftOutByName) {
  // A take whose joints have names no convention knows, nor the guesser.
  ParsedMotion odd = mw::testing::read_data_motion("bvh/cmu131/131_03.bvh");
  for (size_t j = 0; j < odd.skeleton.joints.size(); ++j) odd.skeleton.joints[j].name = "J" + std::to_string(j);
  const int64_t odd_id = mw::testing::import_parsed(*library_, "anonymous-rig.bvh", odd);
  const PoseLibraryView view = library_view(*library_);
  auto index = pose_index_build(view, {});
  ASSERT_TRUE(index.ok());
  ASSERT_EQ(index->info().source.skipped_takes.size(), 1u);
  const PoseSkippedTake& skipped = index->info().source.skipped_takes[0];
  EXPECT_EQ(skipped.take_id, odd_id);
  EXPECT_EQ(skipped.name, "anonymous-rig.bvh");
  EXPECT_NE(skipped.reason.find("no joint for"), std::string::npos) << skipped.reason;
  EXPECT_EQ(index->info().takes.size(), 2u);
  EXPECT_EQ(index->features().find_take(odd_id), nullptr);
  // A skipped take still belongs to the library the index was built for: the index is current.
  ASSERT_TRUE(index->save(pose_index_path_for(view.library_path)).ok());
  EXPECT_EQ(pose_index_status(view).state, PoseIndexState::Current);
}

TEST_F(PoseIndexStore, ARebuildKeepsTheParametersItWasBuiltWith) {
  PoseIndexBuildOptions kmeans;
  kmeans.params.algorithm = PoseIndexAlgorithm::Kmeans;
  kmeans.params.checks = 64;
  auto index = pose_index_build(library_view(*library_), kmeans);
  ASSERT_TRUE(index.ok());
  ASSERT_TRUE(index->save(pose_index_path_for(dir_ / "lib.db")).ok());
  import_data_files(*library_, {"bvh/cmu05/005_06.bvh"});
  auto rebuilt = pose_index_open(library_view(*library_), {});
  ASSERT_TRUE(rebuilt.ok());
  EXPECT_EQ(rebuilt->info().params.algorithm, PoseIndexAlgorithm::Kmeans);
  EXPECT_EQ(rebuilt->info().params.checks, 64);
}

}  // namespace
}  // namespace mw

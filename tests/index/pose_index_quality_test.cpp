// The quality the issue asks of the pose index, on a library built from the sample data: a frame finds itself, a
// mirrored copy is found by the mirrored query, and a copy turned to another heading and resampled to another
// frame rate is found at the corresponding time.
#include <gtest/gtest.h>

#include <cmath>

#include "index/index_test_support.h"
#include "index/pose_index_store.h"

namespace mw {
namespace {

using mw::testing::import_data_files;
using mw::testing::import_parsed;
using mw::testing::library_view;
using mw::testing::parsed_mirrored;
using mw::testing::parsed_resampled;
using mw::testing::parsed_turned;
using mw::testing::read_data_motion;
using mw::testing::scratch_dir;

class PoseIndexQuality : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto dir = scratch_dir("library");
    auto library = Library::open(dir / "lib.db", OpenMode::CreateIfMissing);
    ASSERT_TRUE(library.ok()) << library.error().message;
    library_ = new Library(std::move(*library));
    const auto ids = import_data_files(
        *library_, {"bvh/cmu05/005_02.bvh", "bvh/cmu05/005_06.bvh", "bvh/cmu131/131_03.bvh", "amc/cmu86/86_01.amc"});
    dance_ = ids[0];
    turned_source_ = ids[1];
    walk_ = ids[3];
    mirrored_ =
        import_parsed(*library_, "005_02-mirrored.bvh", parsed_mirrored(read_data_motion("bvh/cmu05/005_02.bvh")));
    // 005_06 at 60 fps, turned by 100 degrees, moved 2 m and resampled to 50 fps.
    turned_ = import_parsed(
        *library_, "005_06-turned-50fps.bvh",
        parsed_resampled(parsed_turned(read_data_motion("bvh/cmu05/005_06.bvh"), 1.745f, Eigen::Vector3f(2, 0, 1)),
                         50.0));
    auto index = pose_index_open(library_view(*library_), {});
    ASSERT_TRUE(index.ok()) << index.error().message;
    index_ = new PoseIndex(std::move(*index));
  }
  static void TearDownTestSuite() {
    delete index_;
    delete library_;
    index_ = nullptr;
    library_ = nullptr;
  }

  // The take's raw features, as a query from a file would compute them.
  static std::vector<float> raw_features(const std::string& file) {
    const ParsedMotion parsed = read_data_motion(file);
    auto features = pose_features_compute(parsed.skeleton, parsed.motion, index_->info().features);
    EXPECT_TRUE(features.ok());
    return features.ok() ? *features : std::vector<float>{};
  }
  static std::vector<float> normalised_row(const std::vector<float>& raw, int frame) {
    const size_t columns = static_cast<size_t>(index_->info().feature_count);
    auto row = index_->normalise(std::span<const float>(raw).subspan(frame * columns, columns));
    EXPECT_TRUE(row.ok());
    return row.ok() ? *row : std::vector<float>{};
  }

  static Library* library_;
  static PoseIndex* index_;
  static int64_t dance_, turned_source_, walk_, mirrored_, turned_;
};

Library* PoseIndexQuality::library_ = nullptr;
PoseIndex* PoseIndexQuality::index_ = nullptr;
int64_t PoseIndexQuality::dance_ = 0, PoseIndexQuality::turned_source_ = 0, PoseIndexQuality::walk_ = 0,
        PoseIndexQuality::mirrored_ = 0, PoseIndexQuality::turned_ = 0;

TEST_F(PoseIndexQuality, EveryTakeIsIndexed) {
  EXPECT_EQ(index_->info().takes.size(), 6u);
  EXPECT_TRUE(index_->info().source.skipped_takes.empty());
}

TEST_F(PoseIndexQuality, AFrameFindsItselfFirst) {
  for (const PoseTakeRows& take : index_->features().takes) {
    for (int frame = 0; frame < take.frame_count; frame += std::max(1, take.frame_count / 25)) {
      const float* row = index_->features().row(take.first_row + frame);
      auto matches = index_->query(std::span<const float>(row, index_->info().feature_count), {});
      ASSERT_TRUE(matches.ok());
      ASSERT_FALSE(matches->empty());
      EXPECT_EQ(matches->front().take_id, take.take_id) << take.name << " frame " << frame;
      EXPECT_EQ(matches->front().frame, frame) << take.name;
      EXPECT_EQ(matches->front().distance, 0.0f) << take.name << " frame " << frame;
    }
  }
}

TEST_F(PoseIndexQuality, AQueryFromTheFileFindsTheImportedTake) {
  const std::vector<float> raw = raw_features("amc/cmu86/86_01.amc");
  for (const int frame : {100, 1500, 3000, 4500}) {
    auto matches = index_->query(normalised_row(raw, frame), {});
    ASSERT_TRUE(matches.ok());
    EXPECT_EQ(matches->front().take_id, walk_);
    EXPECT_EQ(matches->front().frame, frame);
    EXPECT_LT(matches->front().distance, 1e-3f);
  }
}

TEST_F(PoseIndexQuality, AMirroredCopyIsFoundByTheMirroredQuery) {
  std::vector<float> raw = raw_features("bvh/cmu05/005_02.bvh");
  pose_features_mirror(raw, index_->info().features);
  int found = 0, asked = 0;
  for (int frame = 30; frame < 562; frame += 20, ++asked) {
    auto matches = index_->query(normalised_row(raw, frame), {});
    ASSERT_TRUE(matches.ok());
    const PoseMatch& best = matches->front();
    EXPECT_EQ(best.take_id, mirrored_) << "frame " << frame;
    EXPECT_LE(std::abs(best.frame - frame), 1) << "frame " << frame;
    EXPECT_LT(best.distance, 1e-2f);
    found += best.take_id == mirrored_ && std::abs(best.frame - frame) <= 1;
  }
  EXPECT_EQ(found, asked);
  // And the unmirrored query finds the original.
  auto original = index_->query(normalised_row(raw_features("bvh/cmu05/005_02.bvh"), 300), {});
  ASSERT_TRUE(original.ok());
  EXPECT_EQ(original->front().take_id, dance_);
  EXPECT_EQ(original->front().frame, 300);
}

TEST_F(PoseIndexQuality, ATurnedResampledCopyIsFoundAtTheCorrespondingTime) {
  const std::vector<float> raw = raw_features("bvh/cmu05/005_06.bvh");  // 60 fps
  PoseQueryOptions options;
  options.exclude_take_id = turned_source_;
  for (int frame = 12; frame < 430; frame += 18) {
    auto matches = index_->query(normalised_row(raw, frame), options);
    ASSERT_TRUE(matches.ok());
    const PoseMatch& best = matches->front();
    EXPECT_EQ(best.take_id, turned_) << "frame " << frame;
    // One 50 fps frame is 20 ms: the copy's nearest frame is within one frame of the same time.
    EXPECT_LE(std::abs(best.time_s - frame / 60.0), 1.0 / 50.0 + 1e-9) << "frame " << frame;
  }
}

}  // namespace
}  // namespace mw

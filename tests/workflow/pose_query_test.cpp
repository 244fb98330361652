// What a pose or phrase query compares the library with: an indexed take's rows, or a file's features normalised
// as the index's; one frame's row and a phrase of frames, each refused by name outside the subject.
#include "workflow/pose_query.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "db/db_test_support.h"
#include "index/pose_index_store.h"
#include "motion/bvh.h"
#include "workflow/pose_library_view.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

float max_difference(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float most = 0.0f;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) most = std::max(most, std::abs(a[i] - b[i]));
  return most;
}

// An index (linear scan, nothing to tune) of 005_02 (562 frames at 60 fps) and 005_06, and a chain of five joints
// imported as chain.bvh, which has no body roles and is left out of the index.
class PoseQueryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("pose_query_suite");
    if (!library_) return;
    take_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");
    other_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_06.bvh");
    const ParsedMotion chain = mw::test::synthetic_motion(60, 5);
    auto imported = library_->import_take(TakeMetadata{}, "chain.bvh", write_bvh(chain.skeleton, chain.motion), chain);
    EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
    if (!imported.ok()) return;
    chain_ = imported->take_id;
    auto view = pose_library_view(*library_);
    EXPECT_TRUE(view.ok()) << (view.ok() ? "" : view.error().message);
    if (!view.ok()) return;
    PoseIndexBuildOptions options;
    options.params.algorithm = PoseIndexAlgorithm::Linear;
    auto index = pose_index_build(*view, options);
    EXPECT_TRUE(index.ok()) << (index.ok() ? "" : index.error().message);
    if (index.ok()) index_ = new PoseIndex(std::move(*index));
  }
  static void TearDownTestSuite() {
    delete index_;
    index_ = nullptr;
    mw::testing::close_suite_library(library_, "pose_query_suite");
  }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(take_, 0);
    ASSERT_GT(other_, 0);
    ASSERT_GT(chain_, 0);
    ASSERT_NE(index_, nullptr);
  }
  static QueryFeatures of_take(int64_t id) {
    QuerySubject subject;
    subject.take_id = id;
    auto features = load_query_features(*index_, subject);
    EXPECT_TRUE(features.ok()) << (features.ok() ? "" : features.error().message);
    return features.ok() ? std::move(*features) : QueryFeatures{};
  }
  static Result<QueryFeatures> of_file(const std::filesystem::path& file) {
    QuerySubject subject;
    subject.file = file;
    return load_query_features(*index_, subject);
  }

  static std::unique_ptr<Library> library_;
  static PoseIndex* index_;
  static int64_t take_, other_, chain_;
};

std::unique_ptr<Library> PoseQueryTest::library_;
PoseIndex* PoseQueryTest::index_ = nullptr;
int64_t PoseQueryTest::take_ = 0;
int64_t PoseQueryTest::other_ = 0;
int64_t PoseQueryTest::chain_ = 0;

TEST_F(PoseQueryTest, AnIndexedTakeIsItsRowsOfTheIndex) {
  const QueryFeatures features = of_take(take_);
  const PoseFeatureMatrix& matrix = index_->features();
  EXPECT_EQ(features.frame_count, 562);
  EXPECT_EQ(features.feature_count, matrix.feature_count);
  EXPECT_GT(features.feature_count, 0);
  EXPECT_DOUBLE_EQ(features.frame_rate, 60.0);
  EXPECT_EQ(features.name, "take " + std::to_string(take_));
  const PoseTakeRows* rows = matrix.find_take(take_);
  ASSERT_NE(rows, nullptr);
  ASSERT_EQ(features.features.size(), size_t(562) * size_t(matrix.feature_count));
  const float* first = matrix.row(rows->first_row);
  EXPECT_EQ(features.features, std::vector<float>(first, first + features.features.size()));
  // The second take's rows are its own, not the first's.
  const QueryFeatures other = of_take(other_);
  EXPECT_EQ(other.frame_count, 443);
  EXPECT_NE(std::vector<float>(other.features.begin(), other.features.begin() + other.feature_count),
            std::vector<float>(features.features.begin(), features.features.begin() + features.feature_count));
}

TEST_F(PoseQueryTest, AFileIsFeaturedAndNormalisedAsTheIndexedTakeOfItIs) {
  const auto path = mw::testing::data_path("bvh/cmu05/005_02.bvh");
  auto file = of_file(path);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->name, path.string());
  EXPECT_EQ(file->frame_count, 562);
  EXPECT_DOUBLE_EQ(file->frame_rate, 60.0);
  EXPECT_EQ(file->feature_count, index_->features().feature_count);
  // The same capture, outside the library: the same normalised features as its indexed take.
  EXPECT_LT(max_difference(file->features, of_take(take_).features), 1e-4f);
}

TEST_F(PoseQueryTest, WhatTheIndexDoesNotHoldIsRefusedSayingWhy) {
  QuerySubject chain;
  chain.take_id = chain_;
  auto skipped = load_query_features(*index_, chain);
  ASSERT_FALSE(skipped.ok());
  const auto& left_out = index_->info().source.skipped_takes;
  ASSERT_EQ(left_out.size(), 1u);
  EXPECT_EQ(left_out[0].take_id, chain_);
  EXPECT_EQ(skipped.error().message,
            "take " + std::to_string(chain_) + " (chain.bvh) is not in the pose index: " + left_out[0].reason);

  QuerySubject absent;
  absent.take_id = 999;
  auto missing = load_query_features(*index_, absent);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "no take 999 in the library");

  const auto nowhere = mw::testing::data_path("bvh/cmu05/no_such_take.bvh");
  auto unread = of_file(nowhere);
  ASSERT_FALSE(unread.ok());
  EXPECT_NE(unread.error().message.find("no_such_take.bvh"), std::string::npos) << unread.error().message;

  // A file that reads but whose rig has no body roles: named, with why its features cannot be computed.
  const auto dir = mw::testing::scratch_dir("chain");
  const ParsedMotion synthetic = mw::test::synthetic_motion(20, 5);
  std::ofstream(dir / "chain.bvh") << write_bvh(synthetic.skeleton, synthetic.motion);
  auto unfeatured = of_file(dir / "chain.bvh");
  ASSERT_FALSE(unfeatured.ok());
  EXPECT_EQ(unfeatured.error().message.rfind((dir / "chain.bvh").string() + ": cannot compute pose features: ", 0), 0u)
      << unfeatured.error().message;
}

// A take that is not in the library is NotFound, as motion/result.h has it for "what was asked for is not there"
// (it was Failed, found by this suite; the viewer answers 404 for it).
TEST_F(PoseQueryTest, ATakeNotInTheLibraryIsNotFound) {
  QuerySubject absent;
  absent.take_id = 999;
  auto missing = load_query_features(*index_, absent);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(missing.error().message, "no take 999 in the library");
}

TEST_F(PoseQueryTest, AFramesRowIsGivenOnlyForAFrameOfTheSubject) {
  const QueryFeatures features = of_take(take_);
  const size_t columns = size_t(features.feature_count);
  auto first = query_pose_at(features, 0);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(*first, std::vector<float>(features.features.begin(), features.features.begin() + long(columns)));
  auto last = query_pose_at(features, 561);
  ASSERT_TRUE(last.ok()) << last.error().message;
  EXPECT_EQ(*last, std::vector<float>(features.features.end() - long(columns), features.features.end()));
  EXPECT_NE(*first, *last);

  const std::string frames = "take " + std::to_string(take_) + " has frames 0 to 561; there is no frame ";
  auto past = query_pose_at(features, 562);
  ASSERT_FALSE(past.ok());
  EXPECT_EQ(past.error().message, frames + "562");
  auto before = query_pose_at(features, -1);
  ASSERT_FALSE(before.ok());
  EXPECT_EQ(before.error().message, frames + "-1");
  EXPECT_FALSE(query_pose_at(QueryFeatures{}, 0).ok());  // a subject of no frames has none to give
}

TEST_F(PoseQueryTest, APhraseIsItsFramesAndMustLieWithinTheSubject) {
  const QueryFeatures features = of_take(take_);
  auto phrase = cut_query_phrase(features, {100, 160}, 2);
  ASSERT_TRUE(phrase.ok()) << phrase.error().message;
  EXPECT_EQ(phrase->frame_count, 60);
  EXPECT_EQ(phrase->feature_count, features.feature_count);
  EXPECT_EQ(phrase->name, features.name);
  EXPECT_DOUBLE_EQ(phrase->frame_rate, 60.0);
  EXPECT_EQ(phrase->features.size(), size_t(60) * size_t(features.feature_count));
  EXPECT_EQ(query_pose_at(*phrase, 0).value(), query_pose_at(features, 100).value());
  EXPECT_EQ(query_pose_at(*phrase, 59).value(), query_pose_at(features, 159).value());
  auto whole = cut_query_phrase(features, {0, 562}, 562);
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  EXPECT_EQ(whole->features, features.features);

  auto beyond = cut_query_phrase(features, {500, 563}, 2);
  ASSERT_FALSE(beyond.ok());
  EXPECT_EQ(beyond.error().message,
            "frames 500:563 are not a range of 2 or more frames within take " + std::to_string(take_) + "'s 0:562");
  EXPECT_FALSE(cut_query_phrase(features, {-1, 10}, 2).ok());
  EXPECT_FALSE(cut_query_phrase(features, {10, 11}, 2).ok());  // one frame, fewer than two
  EXPECT_FALSE(cut_query_phrase(features, {20, 10}, 2).ok());  // backwards
  EXPECT_FALSE(cut_query_phrase(features, {0, 562}, 563).ok());
}

}  // namespace
}  // namespace mw::workflow

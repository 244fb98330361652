// The [frames x features] matrix and its per-group normalisation.
#include "index/pose_feature_matrix.h"

#include <gtest/gtest.h>

#include <cmath>

#include "index/index_test_support.h"

namespace mw {
namespace {

using mw::testing::read_data_motion;

PoseFeatureMatrix matrix_of(const std::vector<std::string>& files, const PoseFeatureOptions& options = {}) {
  PoseFeatureMatrix matrix;
  matrix.feature_count = pose_feature_count(options);
  int64_t id = 10;
  for (const std::string& file : files) {
    const ParsedMotion parsed = read_data_motion(file);
    auto features = pose_features_compute(parsed.skeleton, parsed.motion, options);
    EXPECT_TRUE(features.ok());
    EXPECT_TRUE(pose_feature_matrix_append(matrix, id++, file, parsed.motion.frame_rate, *features).ok());
  }
  return matrix;
}

TEST(PoseFeatureMatrix, RowsKnowTheirTakeAndFrame) {
  const PoseFeatureMatrix matrix = matrix_of({"bvh/cmu05/005_11.bvh", "bvh/wspr/walk.bvh"});
  ASSERT_EQ(matrix.takes.size(), 2u);
  EXPECT_EQ(matrix.row_count(), 296 + 344);
  EXPECT_EQ(matrix.values.size(), static_cast<size_t>(matrix.row_count()) * 55);
  EXPECT_EQ(matrix.row_of(11, 0), 296);
  EXPECT_EQ(matrix.row_take_ids[296], 11);
  EXPECT_EQ(matrix.row_frames[296 + 20], 20);
  EXPECT_EQ(matrix.row_of(11, 344), -1);
  EXPECT_EQ(matrix.row_of(99, 0), -1);
  EXPECT_EQ(matrix.find_take(10)->frame_rate, 60.0);
}

TEST(PoseFeatureMatrix, AppendRefusesADuplicateOrMisshapenTake) {
  PoseFeatureMatrix matrix;
  matrix.feature_count = 4;
  EXPECT_TRUE(pose_feature_matrix_append(matrix, 1, "a", 30.0, std::vector<float>(8, 0.0f)).ok());
  EXPECT_FALSE(pose_feature_matrix_append(matrix, 1, "a", 30.0, std::vector<float>(8, 0.0f)).ok());
  EXPECT_FALSE(pose_feature_matrix_append(matrix, 2, "b", 30.0, std::vector<float>(7, 0.0f)).ok());
  EXPECT_EQ(matrix.row_count(), 2);
}

TEST(PoseNormalisation, EachGroupHasTheSpreadItsWeightSays) {
  const PoseFeatureOptions options;  // weights 1, 1, 0.5
  PoseFeatureMatrix matrix = matrix_of({"bvh/cmu05/005_02.bvh", "amc/cmu86/86_01.amc"}, options);
  const PoseNormalisation normalisation = pose_normalisation_fit(matrix, options);
  ASSERT_EQ(normalisation.offsets.size(), 55u);
  // One scale per group.
  for (int c = 1; c < 27; ++c) EXPECT_EQ(normalisation.scales[c], normalisation.scales[0]);
  for (int c = 29; c < 55; ++c) EXPECT_EQ(normalisation.scales[c], normalisation.scales[28]);
  pose_normalisation_apply(normalisation, matrix.values);
  const auto groups = pose_feature_groups(options);
  const std::pair<PoseFeatureGroup, double> expected_spreads[] = {
      {PoseFeatureGroup::Positions, 1.0}, {PoseFeatureGroup::RootHeight, 1.0}, {PoseFeatureGroup::Velocities, 0.5}};
  for (const auto& [group, weight] : expected_spreads) {
    double variance = 0.0, mean = 0.0;
    int columns = 0;
    for (int c = 0; c < 55; ++c) {
      if (groups[c] != group) continue;
      ++columns;
      double sum = 0.0, squares = 0.0;
      for (int r = 0; r < matrix.row_count(); ++r) {
        sum += matrix.row(r)[c];
        squares += matrix.row(r)[c] * matrix.row(r)[c];
      }
      mean += sum / matrix.row_count();
      variance += squares / matrix.row_count();
    }
    EXPECT_NEAR(mean / columns, 0.0, 1e-4) << pose_feature_group_name(group);
    EXPECT_NEAR(std::sqrt(variance / columns), weight, 1e-3) << pose_feature_group_name(group);
  }
}

}  // namespace
}  // namespace mw

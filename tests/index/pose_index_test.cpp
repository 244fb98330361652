// The pose index over real takes: FLANN's answers against exact ones, distinct moments, groups, parameters.
#include "index/pose_index.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>

#include "index/index_test_support.h"

namespace mw {
namespace {

using mw::testing::read_data_motion;
using mw::testing::scratch_dir;

using mw::testing::kSampleFiles;
using mw::testing::row_of;
using mw::testing::sample_index;
using mw::testing::sample_matrix;

TEST(PoseIndex, BuildKeepsRowsAndRecordsWhatItIs) {
  const PoseIndex index = sample_index();
  const PoseIndexInfo& info = index.info();
  EXPECT_EQ(info.row_count, 562 + 443 + 1102 + 542);
  EXPECT_EQ(info.feature_count, 55);
  EXPECT_EQ(info.takes.size(), 4u);
  EXPECT_EQ(info.params.algorithm, PoseIndexAlgorithm::Kmeans);
  EXPECT_GT(info.flann_memory_bytes, 0);
  EXPECT_FALSE(info.built_at.empty());
}

TEST(PoseIndex, FlannAgreesWithTheExactScan) {
  const PoseIndex index = sample_index();
  std::mt19937 random(7);
  int found = 0, asked = 0;
  for (int q = 0; q < 100; ++q) {
    const int row = std::uniform_int_distribution<int>(0, index.info().row_count - 1)(random);
    auto approximate = index.nearest_rows(row_of(index, row), 10);
    auto exact = index.nearest_rows(row_of(index, row), 10, 0, true);
    ASSERT_TRUE(approximate.ok() && exact.ok());
    ASSERT_EQ(exact->size(), 10u);
    EXPECT_EQ(exact->front().row, row);
    EXPECT_EQ(exact->front().distance, 0.0f);
    for (size_t i = 1; i < exact->size(); ++i) EXPECT_LE((*exact)[i - 1].distance, (*exact)[i].distance);
    std::set<int> truth;
    for (const PoseNeighbour& n : *exact) truth.insert(n.row);
    for (const PoseNeighbour& n : *approximate) found += truth.count(n.row) ? 1 : 0;
    asked += 10;
  }
  EXPECT_GE(found, asked * 95 / 100);
}

TEST(PoseIndex, EveryAlgorithmAnswersTheFrameItself) {
  for (const PoseIndexAlgorithm algorithm :
       {PoseIndexAlgorithm::Kdtree, PoseIndexAlgorithm::Kmeans, PoseIndexAlgorithm::Linear}) {
    PoseIndexParams params;
    params.algorithm = algorithm;
    const PoseIndex index = sample_index(params);
    for (const int row : {5, 700, 1500, 2600}) {
      auto matches = index.query(row_of(index, row), {});
      ASSERT_TRUE(matches.ok()) << pose_index_algorithm_name(algorithm);
      ASSERT_FALSE(matches->empty());
      EXPECT_EQ(matches->front().row, row) << pose_index_algorithm_name(algorithm);
      EXPECT_EQ(matches->front().distance, 0.0f);
    }
  }
}

TEST(PoseIndex, AutotunedRecordsWhatFlannChose) {
  // FLANN's autotuning is slow (it builds and measures many indexes): one short take.
  PoseIndexParams params;
  params.algorithm = PoseIndexAlgorithm::Autotuned;
  params.autotuned_sample_fraction = 0.5f;
  auto index = PoseIndex::build(sample_matrix({"bvh/cmu05/005_11.bvh"}), {}, {}, params);
  ASSERT_TRUE(index.ok()) << index.error().message;
  EXPECT_NE(index->info().tuned.find("algorithm="), std::string::npos) << index->info().tuned;
  EXPECT_NE(index->info().tuned.find("checks="), std::string::npos) << index->info().tuned;
  auto matches = index->query(row_of(*index, 100), {});
  ASSERT_TRUE(matches.ok());
  EXPECT_EQ(matches->front().row, 100);
  const auto path = scratch_dir("autotuned") / "a.poseindex";
  ASSERT_TRUE(index->save(path).ok());
  auto loaded = PoseIndex::load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->info().tuned, index->info().tuned);
  auto again = loaded->query(row_of(*loaded, 100), {});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->front().row, 100);
}

TEST(PoseIndex, ResultsAreDistinctMoments) {
  const PoseIndex index = sample_index();
  const int row = index.features().row_of(3, 600);  // 131_03 at 120 fps
  PoseQueryOptions options;
  options.k = 10;
  auto matches = index.query(row_of(index, row), options);
  ASSERT_TRUE(matches.ok());
  ASSERT_EQ(matches->size(), 10u);
  for (size_t a = 0; a < matches->size(); ++a) {
    for (size_t b = a + 1; b < matches->size(); ++b) {
      if ((*matches)[a].take_id != (*matches)[b].take_id) continue;
      EXPECT_GE(std::abs((*matches)[a].time_s - (*matches)[b].time_s), 0.5 - 1e-9);
    }
    if (a > 0) {
      EXPECT_LE((*matches)[a - 1].distance, (*matches)[a].distance);
    }
  }
  EXPECT_EQ(matches->front().take_id, 3);
  EXPECT_EQ(matches->front().frame, 600);
  EXPECT_DOUBLE_EQ(matches->front().time_s, 5.0);

  // Without suppression the nearest rows are the frame's own neighbours.
  options.suppression_window_s = 0.0;
  auto raw = index.query(row_of(index, row), options);
  ASSERT_TRUE(raw.ok());
  for (const PoseMatch& match : *raw) {
    EXPECT_EQ(match.take_id, 3);
    EXPECT_LE(std::abs(match.frame - 600), 12);
  }
}

TEST(PoseIndex, DistinctMomentsAreExactlyThoseOfABruteForceScan) {
  const PoseIndex index = sample_index();
  for (const int row : {100, 900, 1800}) {
    PoseQueryOptions options;
    auto fast = index.query(row_of(index, row), options);
    options.exact = true;
    auto exact = index.query(row_of(index, row), options);
    ASSERT_TRUE(fast.ok() && exact.ok());
    ASSERT_EQ(fast->size(), exact->size());
    std::set<int> exact_rows;
    for (const PoseMatch& match : *exact) exact_rows.insert(match.row);
    int same = 0;
    for (const PoseMatch& match : *fast) same += exact_rows.count(match.row) ? 1 : 0;
    EXPECT_GE(same, 9) << "row " << row;
  }
}

TEST(PoseIndex, ExcludesATakeAndGroupsByTakeOrClip) {
  PoseIndexSource source;
  source.clips = {{101, 1, 0, 300}, {102, 1, 300, 562}, {103, 1, 250, 350}, {104, 2, 0, 443}};
  const PoseIndex index = sample_index({}, source);
  EXPECT_EQ(index.clip_at(1, 10), 101);
  EXPECT_EQ(index.clip_at(1, 260), 103);  // the innermost clip holding the frame
  EXPECT_EQ(index.clip_at(1, 400), 102);
  EXPECT_EQ(index.clip_at(3, 10), std::nullopt);

  const int row = index.features().row_of(1, 200);
  PoseQueryOptions options;
  options.k = 4;
  options.exclude_take_id = 1;
  auto others = index.query(row_of(index, row), options);
  ASSERT_TRUE(others.ok());
  ASSERT_EQ(others->size(), 4u);
  for (const PoseMatch& match : *others) EXPECT_NE(match.take_id, 1);

  options.exclude_take_id.reset();
  options.grouping = PoseGrouping::Take;
  auto by_take = index.query(row_of(index, row), options);
  ASSERT_TRUE(by_take.ok());
  ASSERT_EQ(by_take->size(), 4u);  // one per take, and there are four
  std::set<int64_t> takes;
  for (const PoseMatch& match : *by_take) takes.insert(match.take_id);
  EXPECT_EQ(takes.size(), 4u);

  options.grouping = PoseGrouping::Clip;
  options.k = 10;
  auto by_clip = index.query(row_of(index, row), options);
  ASSERT_TRUE(by_clip.ok());
  std::set<int64_t> clips;
  for (const PoseMatch& match : *by_clip) {
    if (match.clip_id) {
      EXPECT_TRUE(clips.insert(*match.clip_id).second) << "clip " << *match.clip_id << " twice";
    }
  }
  EXPECT_EQ(by_clip->front().clip_id, 101);
}

TEST(PoseIndex, AnEmptyIndexAnswersNothing) {
  PoseFeatureMatrix empty;
  empty.feature_count = 55;
  auto index = PoseIndex::build(std::move(empty), {}, {}, {});
  ASSERT_TRUE(index.ok());
  const std::vector<float> query(55, 0.0f);
  auto matches = index->query(query, {});
  ASSERT_TRUE(matches.ok());
  EXPECT_TRUE(matches->empty());
  const auto path = scratch_dir("empty") / "e.poseindex";
  ASSERT_TRUE(index->save(path).ok());
  auto loaded = PoseIndex::load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->info().row_count, 0);
}

TEST(PoseIndex, RejectsBadParametersAndQueries) {
  PoseIndexParams params;
  params.checks = 0;
  EXPECT_FALSE(PoseIndex::build(sample_matrix({"bvh/wspr/walk.bvh"}), {}, {}, params).ok());
  PoseFeatureOptions without_velocities;
  without_velocities.velocities = false;
  EXPECT_FALSE(PoseIndex::build(sample_matrix({"bvh/wspr/walk.bvh"}), {}, without_velocities, {}).ok());
  const PoseIndex index = sample_index();
  EXPECT_FALSE(index.query(std::vector<float>(54, 0.0f), {}).ok());
  EXPECT_FALSE(index.normalise(std::vector<float>(54, 0.0f)).ok());
  PoseQueryOptions none;
  none.k = 0;
  EXPECT_FALSE(index.query(row_of(index, 0), none).ok());
  const auto unknown = parse_pose_index_algorithm("ball-tree");
  ASSERT_FALSE(unknown.ok());
  for (const char* name : {"ball-tree", "kdtree", "kmeans", "autotuned", "linear"}) {
    EXPECT_NE(unknown.error().message.find(name), std::string::npos) << unknown.error().message;
  }
  EXPECT_EQ(*parse_pose_index_algorithm("kmeans"), PoseIndexAlgorithm::Kmeans);
}

}  // namespace
}  // namespace mw

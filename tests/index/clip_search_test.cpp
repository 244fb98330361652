// Query by example clip: banded DTW, and phrases found at their true place whatever their speed.
#include "index/clip_search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "index/index_test_support.h"

namespace mw {
namespace {

using mw::testing::parsed_resampled;
using mw::testing::parsed_turned;
using mw::testing::read_data_motion;

TEST(WindowDistanceDtw, IsZeroForItselfAndSmallForAStretchedCopy) {
  // A 1-D ramp sampled at 10 and at 12 points is the same movement at two speeds.
  std::vector<float> a, b, c;
  for (int i = 0; i < 10; ++i) a.push_back(i / 9.0f);
  for (int i = 0; i < 12; ++i) b.push_back(i / 11.0f);
  for (int i = 0; i < 10; ++i) c.push_back(1.0f - i / 9.0f);
  EXPECT_EQ(window_distance_dtw(a, a, 1, 2), 0.0f);
  const float stretched = window_distance_dtw(a, b, 1, 2);
  const float reversed = window_distance_dtw(a, c, 1, 2);
  EXPECT_LT(stretched, 0.05f);
  EXPECT_GT(reversed, 0.3f);
  // A band of zero around the diagonal still admits the diagonal path.
  EXPECT_TRUE(std::isfinite(window_distance_dtw(a, b, 1, 0)));
  EXPECT_TRUE(std::isinf(window_distance_dtw({}, b, 1, 2)));
}

class ClipSearch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PoseFeatureMatrix matrix;
    matrix.feature_count = pose_feature_count({});
    int64_t id = 1;
    for (const char* file : {"bvh/cmu05/005_02.bvh", "bvh/cmu05/005_06.bvh", "bvh/cmu05/005_11.bvh",
                             "amc/cmu86/86_01.amc", "amc/hdm05/HDM_bd_03-03_01_120.amc"}) {
      const ParsedMotion parsed = read_data_motion(file);
      auto features = pose_features_compute(parsed.skeleton, parsed.motion, {});
      ASSERT_TRUE(features.ok());
      ASSERT_TRUE(pose_feature_matrix_append(matrix, id++, file, parsed.motion.frame_rate, *features).ok());
    }
    auto index = PoseIndex::build(std::move(matrix), {}, {}, {});
    ASSERT_TRUE(index.ok());
    index_ = new PoseIndex(std::move(*index));
  }
  static void TearDownTestSuite() {
    delete index_;
    index_ = nullptr;
  }

  // Frames [begin, end) of a sample file, played `stretch` times slower (resampled, then given the old rate back),
  // and the features of that phrase, normalised like the index.
  static std::vector<float> phrase(const std::string& file, int begin, int end, double stretch, double* rate) {
    ParsedMotion parsed = read_data_motion(file);
    auto part = extract_frames(parsed.motion, begin, end);
    EXPECT_TRUE(part.ok());
    parsed.motion = std::move(*part);
    const double frame_rate = parsed.motion.frame_rate;
    ParsedMotion slower = parsed_resampled(parsed, frame_rate * stretch);
    slower.motion.frame_rate = frame_rate;
    *rate = frame_rate;
    auto raw = pose_features_compute(slower.skeleton, slower.motion, {});
    EXPECT_TRUE(raw.ok());
    auto normalised = index_->normalise(*raw);
    EXPECT_TRUE(normalised.ok());
    return *normalised;
  }

  static PoseIndex* index_;
};

PoseIndex* ClipSearch::index_ = nullptr;

TEST_F(ClipSearch, APhraseOfATakeFindsItselfFirst) {
  const PoseTakeRows* take = index_->features().find_take(2);
  const float* first = index_->features().row(take->first_row + 100);
  const std::vector<float> own(first, first + 150 * index_->info().feature_count);
  auto matches = pose_index_query_clip(*index_, own, take->frame_rate, {});
  ASSERT_TRUE(matches.ok()) << matches.error().message;
  ASSERT_FALSE(matches->empty());
  EXPECT_EQ(matches->front().take_id, 2);
  EXPECT_EQ(matches->front().begin_frame, 100);
  EXPECT_EQ(matches->front().end_frame, 250);
  EXPECT_LT(matches->front().distance, 1e-4f);
  for (size_t i = 1; i < matches->size(); ++i) EXPECT_LE((*matches)[i - 1].distance, (*matches)[i].distance);
}

TEST_F(ClipSearch, APhraseStretchedByTwentyPercentIsFoundAtItsTruePlace) {
  struct Case {
    const char* file;
    int64_t take;
    int begin, end;
  };
  for (const Case& c : {Case{"bvh/cmu05/005_02.bvh", 1, 200, 380}, Case{"amc/cmu86/86_01.amc", 4, 1900, 2260},
                        Case{"amc/hdm05/HDM_bd_03-03_01_120.amc", 5, 1200, 1500}}) {
    for (const double stretch : {1.2, 1.0 / 1.2}) {
      double rate = 0.0;
      const std::vector<float> query = phrase(c.file, c.begin, c.end, stretch, &rate);
      auto matches = pose_index_query_clip(*index_, query, rate, {});
      ASSERT_TRUE(matches.ok()) << matches.error().message;
      ASSERT_FALSE(matches->empty());
      const ClipMatch& best = matches->front();
      // Within a tenth of a second at either end.
      const int tolerance = static_cast<int>(std::ceil(0.1 * rate));
      EXPECT_EQ(best.take_id, c.take) << c.file << " x" << stretch;
      EXPECT_NEAR(best.begin_frame, c.begin, tolerance) << c.file << " x" << stretch;
      EXPECT_NEAR(best.end_frame, c.end, tolerance) << c.file << " x" << stretch;
    }
  }
}

TEST_F(ClipSearch, APhraseAtAnotherFrameRateAndHeadingIsFound) {
  // 86_01 frames 3000:3300 at 120 fps, turned and resampled to 30 fps: 75 frames.
  ParsedMotion parsed = read_data_motion("amc/cmu86/86_01.amc");
  auto part = extract_frames(parsed.motion, 3000, 3300);
  ASSERT_TRUE(part.ok());
  parsed.motion = std::move(*part);
  const ParsedMotion other = parsed_resampled(parsed_turned(parsed, -2.5f, Eigen::Vector3f(-4, 0, 2)), 30.0);
  auto raw = pose_features_compute(other.skeleton, other.motion, {});
  ASSERT_TRUE(raw.ok());
  auto query = index_->normalise(*raw);
  ASSERT_TRUE(query.ok());
  auto matches = pose_index_query_clip(*index_, *query, 30.0, {});
  ASSERT_TRUE(matches.ok());
  ASSERT_FALSE(matches->empty());
  EXPECT_EQ(matches->front().take_id, 4);
  EXPECT_NEAR(matches->front().begin_frame, 3000, 12);
  EXPECT_NEAR(matches->front().end_frame, 3300, 12);
}

TEST_F(ClipSearch, ExcludedTakeIsLeftOutAndResultsDoNotOverlap) {
  const PoseTakeRows* take = index_->features().find_take(4);
  const float* first = index_->features().row(take->first_row + 500);
  const std::vector<float> own(first, first + 240 * index_->info().feature_count);
  ClipQueryOptions options;
  options.k = 5;
  auto all = pose_index_query_clip(*index_, own, take->frame_rate, options);
  ASSERT_TRUE(all.ok());
  for (size_t a = 0; a < all->size(); ++a) {
    for (size_t b = a + 1; b < all->size(); ++b) {
      const ClipMatch& x = (*all)[a];
      const ClipMatch& y = (*all)[b];
      if (x.take_id != y.take_id) continue;
      const int overlap = std::min(x.end_frame, y.end_frame) - std::max(x.begin_frame, y.begin_frame);
      EXPECT_LE(overlap, 0.5 * std::min(x.end_frame - x.begin_frame, y.end_frame - y.begin_frame));
    }
  }
  options.exclude_take_id = 4;
  auto others = pose_index_query_clip(*index_, own, take->frame_rate, options);
  ASSERT_TRUE(others.ok());
  for (const ClipMatch& match : *others) EXPECT_NE(match.take_id, 4);
}

TEST_F(ClipSearch, RejectsAPhraseItCannotUse) {
  EXPECT_FALSE(pose_index_query_clip(*index_, std::vector<float>(55, 0.0f), 60.0, {}).ok());  // one frame
  EXPECT_FALSE(pose_index_query_clip(*index_, std::vector<float>(56, 0.0f), 60.0, {}).ok());
  EXPECT_FALSE(pose_index_query_clip(*index_, std::vector<float>(110, 0.0f), 0.0, {}).ok());
}

}  // namespace
}  // namespace mw

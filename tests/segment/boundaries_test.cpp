// choose_boundaries (the minimum and maximum unit length), the smoothing, and the options' checks and record.
#include <gtest/gtest.h>

#include <numeric>

#include "segment/segment.h"

namespace mw {
namespace {

std::vector<int> lengths(const std::vector<int>& boundaries, int frames) {
  std::vector<int> out;
  int begin = 0;
  for (int b : boundaries) {
    out.push_back(b - begin);
    begin = b;
  }
  out.push_back(frames - begin);
  return out;
}

TEST(SegmentBoundaries, TakesEveryCandidateTheLengthsAllow) {
  std::vector<float> cost(100, 1.0f);
  for (int f : {20, 45, 70}) cost[f] = -0.5f;
  EXPECT_EQ(choose_boundaries(cost, 10, 40), (std::vector<int>{20, 45, 70}));
}

TEST(SegmentBoundaries, MinimumLengthKeepsTheBetterOfCloseCandidates) {
  std::vector<float> cost(100, 1.0f);
  cost[30] = -0.3f;
  cost[36] = -0.9f;  // deeper, but only 6 frames away
  cost[70] = -0.5f;
  EXPECT_EQ(choose_boundaries(cost, 10, 60), (std::vector<int>{36, 70}));
  // Nothing closer than the minimum to either end.
  std::vector<float> near_ends(100, 1.0f);
  near_ends[5] = near_ends[95] = -1.0f;
  near_ends[50] = -0.1f;
  EXPECT_EQ(choose_boundaries(near_ends, 10, 60), (std::vector<int>{50}));
}

TEST(SegmentBoundaries, MaximumLengthForcesCutsAtTheCheapestFrames) {
  std::vector<float> cost(100);
  for (int f = 0; f < 100; ++f) cost[f] = 1.0f + 0.01f * static_cast<float>((f * 37) % 17);
  cost[33] = 1.0f;  // the cheapest frame of each third
  cost[66] = 1.0f;
  const std::vector<int> boundaries = choose_boundaries(cost, 10, 40);
  for (int length : lengths(boundaries, 100)) {
    EXPECT_GE(length, 10);
    EXPECT_LE(length, 40);
  }
  EXPECT_EQ(boundaries.size(), 2u);  // the fewest forced cuts: each costs at least 1
}

TEST(SegmentBoundaries, ShortTakesStayWhole) {
  std::vector<float> cost(15, -1.0f);
  EXPECT_TRUE(choose_boundaries(cost, 10, 40).empty());  // two units of 10 do not fit in 15 frames
  EXPECT_TRUE(choose_boundaries(std::vector<float>(5, -1.0f), 10, 40).empty());
  EXPECT_TRUE(choose_boundaries({}, 10, 40).empty());
}

TEST(SegmentBoundaries, EveryLengthWithinBoundsOnAnyCosts) {
  uint32_t state = 12345;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1 << 24);
  };
  for (int trial = 0; trial < 50; ++trial) {
    const int frames = 50 + trial * 37;
    const int min = 5 + trial % 13;
    const int max = 2 * min - 1 + trial % 7;
    std::vector<float> cost(frames);
    for (float& c : cost) c = next() < 0.2f ? -next() : 1.0f + next();
    const std::vector<int> boundaries = choose_boundaries(cost, min, max);
    for (int length : lengths(boundaries, frames)) {
      ASSERT_GE(length, min) << "trial " << trial;
      ASSERT_LE(length, max) << "trial " << trial;
    }
  }
}

TEST(SegmentOptionsCheck, NamesTheFieldAndTheConstraint) {
  EXPECT_TRUE(check_segment_options(default_segment_options(SegmentMethod::Energy)).ok());
  EXPECT_TRUE(check_segment_options(default_segment_options(SegmentMethod::Ppca)).ok());
  SegmentOptions options;
  options.min_length_s = 2;
  options.max_length_s = 3;
  auto status = check_segment_options(options);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("max_length_s"), std::string::npos) << status.error().message;
  options = {};
  options.ppca.variance_kept = 1.5;
  status = check_segment_options(options);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("variance_kept"), std::string::npos);
  EXPECT_EQ(parse_segment_method("ppca"), SegmentMethod::Ppca);
  EXPECT_FALSE(parse_segment_method("PCA").has_value());
}

TEST(SegmentOptionsCheck, RecordsEveryParameterOfTheMethod) {
  const std::string energy = to_json(default_segment_options(SegmentMethod::Energy));
  EXPECT_EQ(energy,
            "{\"method\":\"energy\",\"min_length_s\":0.4,\"max_length_s\":4,\"smoothing_s\":0.1,\"window_s\":0.6,"
            "\"min_depth\":0.4,\"activity_floor\":0.01}");
  const std::string ppca = to_json(default_segment_options(SegmentMethod::Ppca));
  for (const char* key : {"\"method\":\"ppca\"", "\"window_s\":1.25", "\"variance_kept\":0.95", "\"threshold\":2",
                          "\"rise_fraction\":0.75", "\"noise_floor\":0.02", "\"min_length_s\":2"}) {
    EXPECT_NE(ppca.find(key), std::string::npos) << key << " in " << ppca;
  }
}

}  // namespace
}  // namespace mw

// The energy method on synthetic motions whose boundaries are known: movements at constant speed separated by
// pauses, so that the only minima of the energy curve are the pauses.
#include <gtest/gtest.h>

#include "segment/segment.h"
#include "synthetic_motion.h"

namespace mw {
namespace {

using namespace mw::synthetic;

constexpr double kRate = 60.0;

std::vector<SegmentUnit> segment(const Motion& motion, const SegmentOptions& options,
                                 std::vector<int>* boundaries = nullptr) {
  auto result = segment_motion(humanoid(), motion, options);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  if (!result.ok()) return {};
  if (boundaries) *boundaries = result->boundaries;
  return result->units(motion.frame_count);
}

void expect_lengths_within(const std::vector<SegmentUnit>& units, const SegmentOptions& options, double rate) {
  for (const SegmentUnit& unit : units) {
    const double length_s = (unit.end_frame - unit.begin_frame) / rate;
    EXPECT_GE(length_s, options.min_length_s - 1e-9) << unit.begin_frame << ".." << unit.end_frame;
    EXPECT_LE(length_s, options.max_length_s + 1e-9) << unit.begin_frame << ".." << unit.end_frame;
  }
}

TEST(SegmentEnergy, CutsInTheMiddleOfEachPause) {
  // Four bursts of arm circles (different speeds and lengths), still between them and at both ends.
  const Motion motion = join({{stand(), 0.8},
                              {arm_circles(1.5, 0.8), 1.5},
                              {stand(), 0.8},
                              {arm_circles(2.0, 0.5), 2.0},
                              {stand(), 0.6},
                              {arm_circles(1.2, 1.1), 1.2},
                              {stand(), 1.0},
                              {arm_circles(1.0, 0.7), 1.0},
                              {stand(), 1.0}},
                             kRate);
  std::vector<int> boundaries;
  const SegmentOptions options = default_segment_options(SegmentMethod::Energy);
  segment(motion, options, &boundaries);
  // The pauses between bursts; the still ends of the take are no boundaries.
  const std::vector<double> pause_middles_s = {0.8 + 1.5 + 0.4, 3.1 + 2.0 + 0.3, 5.7 + 1.2 + 0.5};
  ASSERT_EQ(boundaries.size(), pause_middles_s.size());
  for (size_t i = 0; i < boundaries.size(); ++i) {
    EXPECT_NEAR(boundaries[i] / kRate, pause_middles_s[i], 0.05) << "boundary " << i;
  }
}

TEST(SegmentEnergy, MaximumLengthCutsALongMovement) {
  const Motion motion = join({{stand(), 0.5}, {arm_circles(13.0, 0.7), 13.0}, {stand(), 0.5}}, kRate);
  const SegmentOptions options = default_segment_options(SegmentMethod::Energy);
  const auto units = segment(motion, options);
  EXPECT_GE(units.size(), 4u);  // 14 s in units of at most 4 s
  expect_lengths_within(units, options, kRate);
}

TEST(SegmentEnergy, MinimumLengthSkipsPausesThatComeTooSoon) {
  // A pause every 0.5 s; with units of at least 1.2 s most of them are not boundaries.
  std::vector<Piece> pieces;
  std::vector<double> pauses_s;
  double t = 0;
  for (int i = 0; i < 12; ++i) {
    pieces.push_back({arm_circles(0.3, 1.0), 0.3});
    pieces.push_back({stand(), 0.2});
    t += 0.3;
    pauses_s.push_back(t + 0.1);
    t += 0.2;
  }
  const Motion motion = join(pieces, kRate);
  SegmentOptions options = default_segment_options(SegmentMethod::Energy);
  options.min_length_s = 1.2;
  options.max_length_s = 3.0;
  std::vector<int> boundaries;
  const auto units = segment(motion, options, &boundaries);
  expect_lengths_within(units, options, kRate);
  EXPECT_GE(boundaries.size(), 3u);
  for (int b : boundaries) {
    double nearest = 1e9;
    for (double p : pauses_s) nearest = std::min(nearest, std::abs(b / kRate - p));
    EXPECT_LT(nearest, 0.06) << "boundary at " << b / kRate << " s is not in a pause";
  }
}

TEST(SegmentEnergy, LengthsHoldForManyOptions) {
  const Motion motion =
      join({{arm_circles(3.0, 0.9), 3.0}, {squats(0.7), 4.0}, {stand(), 0.4}, {march(), 3.0}, {side_bends(0.6), 3.0}},
           kRate, nullptr, 0.2);
  for (double min_s : {0.2, 0.4, 0.75, 1.5}) {
    for (double factor : {2.0, 2.5, 5.0}) {
      SegmentOptions options = default_segment_options(SegmentMethod::Energy);
      options.min_length_s = min_s;
      options.max_length_s = min_s * factor;
      expect_lengths_within(segment(motion, options), options, kRate);
    }
  }
}

TEST(SegmentEnergy, StillOrShortTakesAreOneUnit) {
  const SegmentOptions options = default_segment_options(SegmentMethod::Energy);
  EXPECT_EQ(segment(join({{stand(), 3.0}}, kRate), options).size(), 1u);
  EXPECT_EQ(segment(join({{arm_circles(0.3), 0.3}}, kRate), options).size(), 1u);
  Motion empty;
  empty.frame_rate = kRate;
  empty.allocate(0, kJointCount);
  EXPECT_TRUE(segment(empty, options).empty());
}

TEST(SegmentEnergy, RejectsBadOptions) {
  SegmentOptions options = default_segment_options(SegmentMethod::Energy);
  options.energy.min_depth = 1.5;
  auto result = segment_motion(humanoid(), join({{stand(), 1.0}}, kRate), options);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("min_depth"), std::string::npos);
}

}  // namespace
}  // namespace mw

// The partition method: on synthetic sessions of distinct behaviours it cuts at the joins and nowhere inside a
// behaviour; the root's travel alone (the same steps sideways one way, then the other) makes a cut; PELT's pruning
// gives the cuts of the full search; and its options are checked and recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "common/test_data.h"
#include "motion/motion_file.h"
#include "segment/impl/detectors.h"
#include "segment/segment.h"
#include "synthetic_motion.h"

namespace mw {
namespace {

using namespace mw::synthetic;

TEST(SegmentPartition, CutsWhereTheBehaviourChanges) {
  for (double rate : {30.0, 120.0}) {
    std::vector<int> joins;
    const Motion motion = four_behaviours(rate, &joins);
    auto result = segment_motion(humanoid(), motion, default_segment_options(SegmentMethod::Partition));
    ASSERT_TRUE(result.ok()) << result.error().message;
    ASSERT_EQ(result->boundaries.size(), joins.size()) << "at " << rate << " fps";
    for (size_t i = 0; i < joins.size(); ++i) {
      EXPECT_NEAR(result->boundaries[i] / rate, joins[i] / rate, 0.5) << "join " << i << " at " << rate << " fps";
    }
  }
}

TEST(SegmentPartition, OneBehaviourIsOneUnit) {
  for (const Movement& movement : {squats(0.6), march(1.5), arm_circles(20.0, 0.8)}) {
    const Motion motion = join({{movement, 20.0}}, 60.0);
    auto result = segment_motion(humanoid(), motion, default_segment_options(SegmentMethod::Partition));
    ASSERT_TRUE(result.ok());
    EXPECT_TRUE(result->boundaries.empty())
        << result->boundaries.size() << " cuts, the first at " << result->boundaries.front();
  }
}

// Marching while travelling sideways at 0.8 m/s to the left for 6 s, then as long to the right: every pose the
// same, only the travel differs (the speed does not). The travel features cut it at the change; without them
// (travel_weight 0) nothing does. The gain of that cut is about 70 nats x s, under the default penalty (170), which
// real sessions need; the test lowers the penalty to 60.
TEST(SegmentPartition, TravelAloneMakesACut) {
  const double rate = 60.0;
  const Movement steps = march(1.5);
  const Movement sideways = [&](double t) {
    Pose pose = steps(t);
    // The travel, and the hips' sway from side to side with the steps.
    pose.root.x() =
        static_cast<float>((t < 6.0 ? 0.8 * t : 0.8 * 6.0 - 0.8 * (t - 6.0)) + 0.05 * std::sin(2 * kPi * 0.75 * t));
    return pose;
  };
  const Motion motion = join({{sideways, 12.0}}, rate);
  SegmentOptions options = default_segment_options(SegmentMethod::Partition);
  options.partition.penalty = 60.0;
  auto result = segment_motion(humanoid(), motion, options);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result->boundaries.size(), 1u) << ::testing::PrintToString(result->boundaries);
  EXPECT_NEAR(result->boundaries[0] / rate, 6.0, 0.4);
  options.partition.travel_weight = 0.0;
  result = segment_motion(humanoid(), motion, options);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->boundaries.empty());
}

TEST(SegmentPartition, KeepsUnitsWithinTheLengths) {
  const Motion motion = join({{arm_circles(3.0, 0.8), 3.0},
                              {squats(0.6), 1.0},
                              {side_bends(0.5), 9.0},
                              {march(1.5), 25.0},
                              {arm_circles(1.0, 0.8), 1.0}},
                             120.0, nullptr, 0.2);
  SegmentOptions options = default_segment_options(SegmentMethod::Partition);
  options.min_length_s = 2.0;
  options.max_length_s = 12.0;
  auto result = segment_motion(humanoid(), motion, options);
  ASSERT_TRUE(result.ok());
  ASSERT_FALSE(result->boundaries.empty());
  for (const SegmentUnit& unit : result->units(motion.frame_count)) {
    const double length_s = (unit.end_frame - unit.begin_frame) / 120.0;
    EXPECT_GE(length_s, 2.0 - 1e-9);
    EXPECT_LE(length_s, 12.0 + 1e-9);
  }
}

// PELT drops starts that cannot win again; the answer must be that of the search over every start. Checked on a
// real take (CMU 86_01's signals) at several penalties and lengths.
TEST(SegmentPartition, PruningKeepsTheFullSearchAnswer) {
  auto parsed = read_skeleton_motion(mw::testing::data_path("amc/cmu86/86_01.amc"));
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  auto signals = body_signals(parsed->skeleton, parsed->motion);
  ASSERT_TRUE(signals.ok());
  const int dims = signals->feature_count;
  const impl::GridSums sums = impl::grid_sums(signals->frame_count, dims, 12, [&](int f, double* x) {
    for (int d = 0; d < dims; ++d) x[d] = signals->features(f)[d];
  });
  impl::PartitionCost cost;
  cost.weights.assign(dims, 1.0);
  cost.frame_rate = signals->frame_rate;
  for (double penalty : {20.0, 100.0, 400.0}) {
    for (UnitLengthFrames lengths : {UnitLengthFrames{180, 7200}, UnitLengthFrames{300, 720}}) {
      cost.penalty = penalty;
      const std::vector<int> pruned = impl::optimal_partition(sums, cost, lengths, true).value();
      const std::vector<int> full = impl::optimal_partition(sums, cost, lengths, false).value();
      EXPECT_EQ(pruned, full) << "penalty " << penalty << ", lengths " << lengths.min_frames << ".."
                              << lengths.max_frames;
      if (penalty <= 100.0 || lengths.max_frames < signals->frame_count) {
        EXPECT_FALSE(full.empty()) << penalty;
      }
    }
  }
}

// A cut is placed at frame resolution: on a step from 0 to 1 at frame 300, a grid cut at 290 moves to 300 (the two
// units' least cost); with a tolerance larger than any difference it goes to the earliest frame within reach.
TEST(SegmentPartition, PlacementFindsTheFrameAndPrefersTheEarliest) {
  const std::function<void(int, double*)> step = [](int f, double* x) { x[0] = f < 300 ? 0.0 : 1.0; };
  impl::PartitionCost cost;
  cost.weights = {1.0};
  cost.frame_rate = 60.0;
  const UnitLengthFrames lengths{90, 600};
  EXPECT_EQ(impl::place_cuts({290}, 600, step, cost, lengths, 30, 0.0), std::vector<int>{300});
  EXPECT_EQ(impl::place_cuts({290}, 600, step, cost, lengths, 30, 1e9), std::vector<int>{260});
  // The units keep the minimum length: a cut 100 frames in may move back to 90 at the earliest.
  EXPECT_EQ(impl::place_cuts({100}, 600, step, cost, lengths, 30, 1e9), std::vector<int>{90});
  EXPECT_EQ(impl::place_cuts({290}, 600, step, cost, lengths, 0, 0.0), std::vector<int>{290});
  // And the maximum: with units of at most 300 frames, a cut at 300 of 600 cannot move at all.
  EXPECT_EQ(impl::place_cuts({300}, 600, step, cost, UnitLengthFrames{90, 300}, 30, 1e9), std::vector<int>{300});
}

// With a short maximum, every unit of real takes stays within it: the cuts the method itself makes, before
// choose_boundaries (which would otherwise add forced cuts to mend a unit the placement made too long).
TEST(SegmentPartition, PlacedCutsKeepTheMaximum) {
  for (const char* path : {"amc/cmu86/86_01.amc", "amc/hdm05/HDM_bd_03-03_01_120.amc"}) {
    auto parsed = read_skeleton_motion(mw::testing::data_path(path));
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    auto signals = body_signals(parsed->skeleton, parsed->motion);
    ASSERT_TRUE(signals.ok());
    SegmentOptions options = default_segment_options(SegmentMethod::Partition);
    options.max_length_s = 3.0;
    std::vector<float> curve;
    const std::vector<float> costs = impl::partition_cut_costs(*signals, options, curve);
    const UnitLengthFrames lengths = unit_length_frames(options, signals->frame_rate);
    int previous = 0;
    int cuts = 0;
    for (int f = 1; f < signals->frame_count; ++f) {
      if (costs[f] >= 0) continue;
      EXPECT_GE(f - previous, lengths.min_frames) << path << " at " << f;
      EXPECT_LE(f - previous, lengths.max_frames) << path << " at " << f;
      previous = f;
      ++cuts;
    }
    EXPECT_LE(signals->frame_count - previous, lengths.max_frames) << path;
    EXPECT_GT(cuts, 0) << path;
  }
}

// A coarse grid step still gives units within the lengths, and where units of whole steps cannot fit the lengths
// the search says so (the method then searches every frame); short takes stay one unit; a value that is not finite
// is an error naming its frame.
TEST(SegmentPartition, CoarseGridsShortTakesAndBadValues) {
  const Motion motion = four_behaviours(30.0, nullptr);
  auto signals = body_signals(humanoid(), motion);
  ASSERT_TRUE(signals.ok());
  SegmentOptions options = default_segment_options(SegmentMethod::Partition);
  options.min_length_s = 3.0;
  options.max_length_s = 6.5;
  options.partition.step_s = 1.4;
  auto coarse = segment_signals(*signals, options);
  ASSERT_TRUE(coarse.ok()) << coarse.error().message;
  EXPECT_FALSE(coarse->boundaries.empty());
  for (const SegmentUnit& unit : coarse->units(motion.frame_count)) {
    EXPECT_GE(unit.end_frame - unit.begin_frame, 90);
    EXPECT_LE(unit.end_frame - unit.begin_frame, 195);
  }
  // 114 frames into units of 45 to 90 frames, cut only every 42: no such cutting, which the search says (the
  // method then searches every frame).
  const impl::GridSums grid = impl::grid_sums(114, 1, 42, [](int f, double* x) { x[0] = f % 7; });
  impl::PartitionCost cost;
  cost.weights = {1.0};
  EXPECT_FALSE(impl::optimal_partition(grid, cost, UnitLengthFrames{45, 90}, true).has_value());
  EXPECT_TRUE(impl::optimal_partition(impl::grid_sums(114, 1, 1, [](int f, double* x) { x[0] = f % 7; }), cost,
                                      UnitLengthFrames{45, 90}, true)
                  .has_value());
  for (int frames : {0, 1, 2, 44}) {
    const Motion short_take = join({{squats(0.6), frames / 30.0}}, 30.0);
    auto cut = segment_motion(humanoid(), short_take, default_segment_options(SegmentMethod::Partition));
    ASSERT_TRUE(cut.ok()) << frames << " frames: " << cut.error().message;
    EXPECT_TRUE(cut->boundaries.empty()) << frames << " frames";
  }
  BodySignals bad = *signals;
  bad.pose_features[static_cast<size_t>(100) * bad.feature_count + 3] = std::numeric_limits<float>::quiet_NaN();
  auto refused = segment_signals(bad, default_segment_options(SegmentMethod::Partition));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("frame 100"), std::string::npos) << refused.error().message;
}

TEST(SegmentPartition, OptionsAreCheckedAndRecorded) {
  const SegmentOptions defaults = default_segment_options(SegmentMethod::Partition);
  EXPECT_EQ(parse_segment_method("partition"), SegmentMethod::Partition);
  EXPECT_EQ(segment_method_name(SegmentMethod::Partition), "partition");
  EXPECT_EQ(segment_method_names(), (std::vector<std::string>{"energy", "ppca", "partition"}));
  EXPECT_DOUBLE_EQ(defaults.min_length_s, 1.5);
  EXPECT_DOUBLE_EQ(defaults.max_length_s, 20.0);
  const std::string json = to_json(defaults);
  for (const char* field :
       {"\"method\":\"partition\"", "\"penalty\":170", "\"step_s\":0.1", "\"noise_floor\":0.009",
        "\"pose_smoothing_s\":0.36", "\"trunk_weight\":0.5", "\"arm_weight\":3", "\"leg_weight\":0.8",
        "\"travel_window_s\":0.8", "\"travel_weight\":3", "\"turn_window_s\":0.5", "\"turn_weight\":2",
        "\"speed_window_s\":0.2", "\"speed_weight\":3.5", "\"energy_weight\":1", "\"placement_reach_s\":0.5",
        "\"placement_tolerance\":2"}) {
    EXPECT_NE(json.find(field), std::string::npos) << field << " in " << json;
  }
  EXPECT_EQ(json.find("rise_fraction"), std::string::npos) << json;
  struct Bad {
    void (*set)(SegmentOptions&);
    const char* field;
  };
  for (const Bad& bad : {Bad{[](SegmentOptions& o) { o.partition.penalty = 0; }, "penalty"},
                         Bad{[](SegmentOptions& o) { o.partition.step_s = 2.0; }, "step_s"},
                         Bad{[](SegmentOptions& o) { o.partition.noise_floor = -1; }, "noise_floor"},
                         Bad{[](SegmentOptions& o) { o.partition.travel_window_s = 0; }, "travel_window_s"},
                         Bad{[](SegmentOptions& o) { o.partition.turn_window_s = -1; }, "turn_window_s"},
                         Bad{[](SegmentOptions& o) { o.partition.pose_smoothing_s = -0.1; }, "pose_smoothing_s"},
                         Bad{[](SegmentOptions& o) { o.partition.arm_weight = -0.5; }, "arm_weight"},
                         Bad{[](SegmentOptions& o) { o.partition.placement_tolerance = -1; }, "placement_tolerance"},
                         Bad{[](SegmentOptions& o) { o.partition.step_s = 0.8; }, "step_s"}}) {
    SegmentOptions options = defaults;
    bad.set(options);
    const Status status = check_segment_options(options);
    ASSERT_FALSE(status.ok()) << bad.field;
    EXPECT_NE(status.error().message.find(bad.field), std::string::npos) << status.error().message;
    EXPECT_NE(status.error().message.find("partition"), std::string::npos) << status.error().message;
  }
  // The other methods do not read partition's options: a minimum shorter than its grid step is theirs to take.
  SegmentOptions energy = default_segment_options(SegmentMethod::Energy);
  energy.min_length_s = 0.05;
  energy.max_length_s = 1.0;
  EXPECT_TRUE(check_segment_options(energy).ok());
  // Huge windows and reaches are clamped, not wrapped.
  SegmentOptions huge = defaults;
  huge.partition.placement_reach_s = 1e8;
  huge.partition.travel_window_s = 1e8;
  huge.max_length_s = 1e300;
  EXPECT_TRUE(segment_motion(humanoid(), four_behaviours(30.0, nullptr), huge).ok());
}

TEST(SegmentPartition, IsDeterministic) {
  const Motion motion = join({{squats(0.6), 5.0}, {side_bends(0.5), 5.0}, {arm_circles(5.0, 0.8), 5.0}}, 60.0);
  const SegmentOptions options = default_segment_options(SegmentMethod::Partition);
  auto first = segment_motion(humanoid(), motion, options);
  auto second = segment_motion(humanoid(), motion, options);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->boundaries, second->boundaries);
  EXPECT_EQ(first->curve, second->curve);
}

}  // namespace
}  // namespace mw

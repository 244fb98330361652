// The studio's own capture: the Qualisys sample (data/c3d/Qualisys.c3d, a walking trial with the CAST set at
// 200 Hz) detected, filled and solved.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "markers/gap_fill.h"
#include "markers/marker_solve.h"
#include "motion/c3d.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

TEST(QualisysSolve, TheSampleSolvesWithinFifteenMillimetresWithItsFeetOnTheFloor) {
  auto capture = read_c3d(testing::read_data_file("c3d/Qualisys.c3d"), "Qualisys.c3d");
  ASSERT_TRUE(capture.ok()) << capture.error().message;
  auto set = detect_marker_set(capture->marker_names);
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_EQ(set->name, "cast");
  const MarkerSetMatch match = match_marker_set(*set, capture->marker_names);
  const GapFillReport filled = fill_marker_gaps(*capture, GapFillOptions{}, &match);
  auto solved = solve_markers(*capture, match);
  ASSERT_TRUE(solved.ok()) << solved.error().message;
  const MarkerSolveReport& report = solved->report;
  const auto worst = std::max_element(report.markers.begin(), report.markers.end(),
                                      [](const auto& a, const auto& b) { return a.rms_mm < b.rms_mm; });
  std::printf(
      "%d frames at %.0f Hz, %d markers matched, %d samples filled; residual RMS %.2f mm (worst marker %s "
      "%.2f mm RMS, %.2f max); %zu unconverged; %.2f s\n",
      capture->frame_count, capture->frame_rate, match.matched, filled.spline_samples + filled.cluster_samples,
      report.rms_mm, worst->marker.c_str(), worst->rms_mm, worst->max_mm, report.unconverged_frames.size(),
      report.seconds);
  EXPECT_LE(report.rms_mm, 15.0);
  EXPECT_EQ(report.markers.size(), static_cast<size_t>(match.matched));
  // Walking: in every frame one foot at least is on the floor (its ankle joint within 12 cm of y = 0), and no foot
  // goes below it by more than 2 cm.
  const std::vector<float> positions = global_positions(solved->skeleton, solved->motion);
  const int left = index_of(StandardJoint::LeftFoot);
  const int right = index_of(StandardJoint::RightFoot);
  float lowest = 1.0f;
  float highest_support = 0.0f;
  for (int frame = 0; frame < solved->motion.frame_count; ++frame) {
    const float* pose = &positions[static_cast<size_t>(frame) * kStandardJointCount * 3];
    const float support = std::min(pose[3 * left + 1], pose[3 * right + 1]);
    lowest = std::min(lowest, support);
    highest_support = std::max(highest_support, support);
  }
  std::printf("ankle heights: lowest %.3f m, highest supporting %.3f m\n", lowest, highest_support);
  EXPECT_GT(lowest, -0.02f);
  EXPECT_LT(highest_support, 0.12f);
}

}  // namespace
}  // namespace mw

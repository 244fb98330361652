// Gap filling: finding gaps, the spline through neighbouring frames, rigid clusters, on small known tracks and on
// virtual markers of every shipped set on a real take.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>

#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "markers/gap_fill.h"
#include "markers/marker_solve.h"
#include "motion/motion_ops.h"

namespace mw {
namespace {

MarkerCapture empty_capture(int frames, int markers, double rate = 100.0) {
  MarkerCapture capture;
  for (int m = 0; m < markers; ++m) {
    capture.marker_names.push_back("M" + std::to_string(m));
    capture.descriptions.emplace_back();
  }
  capture.frame_rate = rate;
  capture.frame_count = frames;
  capture.positions.assign(static_cast<size_t>(frames) * markers * 3, 0.0f);
  capture.samples.assign(static_cast<size_t>(frames) * markers, MarkerSample::Measured);
  return capture;
}

void set_position(MarkerCapture& capture, int frame, int marker, const Eigen::Vector3f& p) {
  Eigen::Map<Eigen::Vector3f>(capture.position(frame, marker)) = p;
}

Eigen::Vector3f position(const MarkerCapture& capture, int frame, int marker) {
  return Eigen::Map<const Eigen::Vector3f>(capture.position(frame, marker));
}

void cut(MarkerCapture& capture, int marker, int begin, int end) {
  for (int f = begin; f < end; ++f) {
    capture.sample(f, marker) = MarkerSample::Missing;
    set_position(capture, f, marker, Eigen::Vector3f::Zero());
  }
}

bool same_gaps(std::vector<MarkerGap> a, std::vector<MarkerGap> b) {
  const auto order = [](const MarkerGap& x, const MarkerGap& y) {
    return std::tie(x.marker, x.begin, x.end) < std::tie(y.marker, y.begin, y.end);
  };
  std::sort(a.begin(), a.end(), order);
  std::sort(b.begin(), b.end(), order);
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const MarkerGap& x, const MarkerGap& y) {
    return x.marker == y.marker && x.begin == y.begin && x.end == y.end;
  });
}

TEST(FindMarkerGaps, EveryRunOfMissingFramesInMarkerThenFrameOrder) {
  MarkerCapture capture = empty_capture(10, 2);
  cut(capture, 0, 0, 2);
  cut(capture, 0, 4, 5);
  cut(capture, 0, 9, 10);
  cut(capture, 1, 3, 10);
  capture.sample(6, 0) = MarkerSample::Filled;  // filled is not missing
  const std::vector<MarkerGap> gaps = find_marker_gaps(capture);
  ASSERT_EQ(gaps.size(), 4u);
  EXPECT_TRUE(same_gaps(gaps, {{0, 0, 2}, {0, 4, 5}, {0, 9, 10}, {1, 3, 10}}));
  EXPECT_EQ(gaps[3].marker, 1);
  EXPECT_TRUE(find_marker_gaps(empty_capture(5, 3)).empty());
}

TEST(SplineGapFill, AStraightSteadyTrackIsFilledExactly) {
  MarkerCapture capture = empty_capture(40, 1);
  for (int f = 0; f < 40; ++f) set_position(capture, f, 0, Eigen::Vector3f(0.01f * f, 1.0f, -0.02f * f));
  const MarkerCapture truth = capture;
  cut(capture, 0, 10, 30);  // 0.2 s at 100 fps, under the default 0.25 s
  const GapFillReport report = fill_marker_gaps(capture, {});
  EXPECT_EQ(report.spline_samples, 20);
  EXPECT_EQ(report.cluster_samples, 0);
  EXPECT_TRUE(report.unfilled.empty());
  for (int f = 10; f < 30; ++f) {
    EXPECT_EQ(capture.sample(f, 0), MarkerSample::Filled);
    EXPECT_LT((position(capture, f, 0) - position(truth, f, 0)).norm(), 1e-5f) << f;
  }
  EXPECT_EQ(capture.sample(9, 0), MarkerSample::Measured);
}

TEST(SplineGapFill, ACurvedTrackFollowsItsNeighbours) {
  // A circle of radius 0.3 m at one turn a second, 100 fps: a 0.1 s gap (36 degrees of arc).
  MarkerCapture capture = empty_capture(60, 1);
  const auto circle = [](int f) {
    const float a = static_cast<float>(2 * M_PI * f / 100.0);
    return Eigen::Vector3f(0.3f * std::cos(a), 1.0f, 0.3f * std::sin(a));
  };
  for (int f = 0; f < 60; ++f) set_position(capture, f, 0, circle(f));
  cut(capture, 0, 25, 35);
  fill_marker_gaps(capture, {});
  float worst = 0;
  for (int f = 25; f < 35; ++f) worst = std::max(worst, (position(capture, f, 0) - circle(f)).norm());
  // The chord of the gap's arc sags 11 mm from it: the spline's bend comes from the six measured samples.
  EXPECT_LT(worst, 0.003f);
  EXPECT_GT(worst, 1e-5f);  // a spline, not the truth
}

TEST(SplineGapFill, GapsAtTheEndsAndLongerGapsAreLeftOpen) {
  MarkerCapture capture = empty_capture(100, 1);
  for (int f = 0; f < 100; ++f) set_position(capture, f, 0, Eigen::Vector3f(0.0f, 1.0f, 0.01f * f));
  cut(capture, 0, 0, 5);     // the take's start
  cut(capture, 0, 10, 35);   // 25 frames = 0.25 s: filled
  cut(capture, 0, 40, 66);   // 26 frames: longer than 0.25 s, and no cluster
  cut(capture, 0, 95, 100);  // the take's end
  const GapFillReport report = fill_marker_gaps(capture, {});
  EXPECT_EQ(report.spline_samples, 25);
  EXPECT_TRUE(same_gaps(report.unfilled, {{0, 0, 5}, {0, 40, 66}, {0, 95, 100}}));
  EXPECT_EQ(capture.sample(0, 0), MarkerSample::Missing);
  EXPECT_EQ(capture.sample(40, 0), MarkerSample::Missing);
  EXPECT_EQ(capture.sample(34, 0), MarkerSample::Filled);
  GapFillOptions shorter;
  shorter.max_spline_gap_s = 0.1;
  MarkerCapture again = empty_capture(100, 1);
  cut(again, 0, 10, 21);  // 11 frames > 10
  EXPECT_EQ(fill_marker_gaps(again, shorter).spline_samples, 0);
}

// Four markers on a body turning and moving; the set puts them on one segment.
struct RigidCluster {
  MarkerCapture capture = empty_capture(300, 5);
  MarkerSet set;
  RigidCluster() {
    set.name = "cluster";
    const Eigen::Vector3f offsets[5] = {
        {0.1f, 0, 0}, {0, 0.12f, 0}, {0, 0, 0.08f}, {-0.07f, -0.05f, 0.03f}, {0.3f, 0.3f, 0.3f}};
    for (int m = 0; m < 5; ++m) {
      // The fifth marker is on another segment: not part of the cluster.
      set.markers.push_back({capture.marker_names[m], {}, m < 4 ? 2 : 3, offsets[m]});
    }
    for (int f = 0; f < 300; ++f) {
      const Eigen::Quaternionf turn(Eigen::AngleAxisf(0.02f * f, Eigen::Vector3f(1, 2, 0.5f).normalized()));
      const Eigen::Vector3f origin(0.002f * f, 1.0f + 0.1f * std::sin(0.05f * f), 0.0f);
      for (int m = 0; m < 5; ++m) set_position(capture, f, m, origin + turn * offsets[m]);
    }
  }
};

TEST(ClusterGapFill, ALongGapOnARigidClusterIsCarriedByTheOtherThree) {
  RigidCluster rig;
  const MarkerCapture truth = rig.capture;
  cut(rig.capture, 0, 50, 250);  // 2 s: four radians of turning
  const MarkerSetMatch match = match_marker_set(rig.set, rig.capture.marker_names);
  const GapFillReport report = fill_marker_gaps(rig.capture, {}, &match);
  EXPECT_EQ(report.spline_samples, 0);
  EXPECT_EQ(report.cluster_samples, 200);
  EXPECT_TRUE(report.unfilled.empty());
  float worst = 0;
  for (int f = 50; f < 250; ++f) {
    EXPECT_EQ(rig.capture.sample(f, 0), MarkerSample::Filled);
    worst = std::max(worst, (position(rig.capture, f, 0) - position(truth, f, 0)).norm());
  }
  EXPECT_LT(worst, 1e-5f);
}

TEST(ClusterGapFill, WithoutThreeOtherMarkersOrWithoutClustersTheGapStaysOpen) {
  RigidCluster rig;
  const MarkerSetMatch match = match_marker_set(rig.set, rig.capture.marker_names);
  MarkerCapture two_left = rig.capture;
  cut(two_left, 0, 50, 250);
  cut(two_left, 1, 100, 150);  // frames 100-149 have two of the other three
  const GapFillReport report = fill_marker_gaps(two_left, {}, &match);
  // Frames 100-149 have two partners measured for either marker: both gaps stay open there.
  EXPECT_EQ(report.cluster_samples, 150);
  EXPECT_TRUE(same_gaps(report.unfilled, {{0, 100, 150}, {1, 100, 150}}));
  EXPECT_EQ(two_left.sample(99, 0), MarkerSample::Filled);
  EXPECT_EQ(two_left.sample(100, 0), MarkerSample::Missing);
  EXPECT_EQ(two_left.sample(150, 0), MarkerSample::Filled);

  MarkerCapture off = rig.capture;
  cut(off, 0, 50, 250);
  GapFillOptions no_clusters;
  no_clusters.use_clusters = false;
  EXPECT_EQ(fill_marker_gaps(off, no_clusters, &match).cluster_samples, 0);
  EXPECT_EQ(fill_marker_gaps(off, {}).cluster_samples, 0);  // no set given
  EXPECT_TRUE(same_gaps(find_marker_gaps(off), {{0, 50, 250}}));
}

// ---- Virtual markers of every shipped set on a real take ----

// 20 s of CMU 86_01 (a dancer's take, 120 fps) on the standard skeleton.
const Motion& real_take() {
  static const Motion motion = [] {
    auto parsed = read_skeleton_motion(testing::data_path("amc/cmu86/86_01.amc"));
    EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
    if (!parsed) return Motion{};
    auto part = extract_frames(parsed->motion, 0, std::min(parsed->motion.frame_count, 2400));
    EXPECT_TRUE(part.ok());
    auto standard = retarget_to_standard(parsed->skeleton, *part, {}, "86_01.amc");
    EXPECT_TRUE(standard.ok()) << (standard.ok() ? "" : standard.error().message);
    return standard.ok() ? standard->motion : Motion{};
  }();
  return motion;
}

// Gaussian noise of `sigma` metres on every coordinate, the same on every platform (Box-Muller on mt19937).
void add_noise(MarkerCapture& capture, double sigma, unsigned seed) {
  std::mt19937 random(seed);
  const auto uniform = [&] { return (static_cast<double>(random()) + 0.5) / 4294967296.0; };
  for (size_t k = 0; k + 1 < capture.positions.size(); k += 2) {
    const double radius = sigma * std::sqrt(-2.0 * std::log(uniform())), angle = 2 * M_PI * uniform();
    capture.positions[k] += static_cast<float>(radius * std::cos(angle));
    capture.positions[k + 1] += static_cast<float>(radius * std::sin(angle));
  }
}

struct Cuts {
  std::vector<MarkerGap> short_gaps, cluster_gaps, open_gaps;
};

// How far the other markers of `marker`'s segment are from a line (their RMS distance from their best-fit line), as
// a fraction of the marker's distance from their centre; at rest, which a rigid motion keeps.
double cluster_spread_ratio(const MarkerSet& set, int marker) {
  std::vector<Eigen::Vector3d> others;
  for (size_t m = 0; m < set.markers.size(); ++m) {
    if (static_cast<int>(m) != marker && set.markers[m].segment == set.markers[marker].segment) {
      others.push_back(set.markers[m].offset.cast<double>());
    }
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : others) centre += p / static_cast<double>(others.size());
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const auto& p : others) spread += (p - centre) * (p - centre).transpose() / static_cast<double>(others.size());
  const Eigen::Vector3d variances = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread).eigenvalues();  // ascending
  return std::sqrt(variances[1]) / (set.markers[marker].offset.cast<double>() - centre).norm();
}

// In the first half, 0.1 s gaps on every marker, staggered; in the second, 1 s gaps on the markers of segments of
// four or more markers, one marker of a segment at a time (left open where the other three are nearly on a line, as
// the cast set's medial femoral epicondyle with its thigh's lateral markers); 1 s on one marker whose segment has
// fewer (no cluster); and a quarter second off the start of marker 0 and the end of marker 1.
Cuts plan_cuts(const MarkerSet& set, int frames) {
  Cuts cuts;
  const int markers = static_cast<int>(set.markers.size());
  std::vector<int> on_segment(kStandardJointCount, 0);
  for (const MarkerDefinition& marker : set.markers) ++on_segment[marker.segment];
  for (int m = 0; m < markers; ++m) {
    for (int begin = 60 + 7 * m; begin + 12 <= frames / 2 - 60; begin += 150) {
      cuts.short_gaps.push_back({m, begin, begin + 12});
    }
  }
  std::vector<int> turn(kStandardJointCount, 0);
  bool no_cluster_cut = false;
  for (int m = 2; m < markers; ++m) {
    const int segment = set.markers[m].segment;
    if (on_segment[segment] >= 4) {
      const int begin = frames / 2 + 50 + 200 * turn[segment]++;
      const double ratio = cluster_spread_ratio(set, m);
      // Well clear of the filler's 0.08 either way (cast: L_FME 0.025, R_FME 0.045, next lowest L_FTC 0.105).
      EXPECT_TRUE(ratio < 0.06 || ratio > 0.1) << set.name << " " << set.markers[m].name << ": " << ratio;
      (ratio > 0.08 ? cuts.cluster_gaps : cuts.open_gaps).push_back({m, begin, begin + 120});
    } else if (!no_cluster_cut) {
      cuts.open_gaps.push_back({m, frames / 2 + 100, frames / 2 + 220});
      no_cluster_cut = true;
    }
  }
  cuts.open_gaps.push_back({0, 0, 30});
  cuts.open_gaps.push_back({1, frames - 30, frames});
  return cuts;
}

struct FillErrors {
  double sum_sq = 0, max_mm = 0;
  int samples = 0;
  void add(const Eigen::Vector3f& error) {
    const double mm = 1000.0 * error.norm();
    sum_sq += mm * mm;
    max_mm = std::max(max_mm, mm);
    ++samples;
  }
  double rms_mm() const { return samples ? std::sqrt(sum_sq / samples) : 0.0; }
};

struct SetResult {
  FillErrors spline, cluster;
};

SetResult fill_and_check(const MarkerSet& set, const Motion& motion) {
  const MarkerCapture truth = place_markers(standard_skeleton(), motion, set);
  MarkerCapture capture = truth;
  add_noise(capture, 0.001, 25);
  const Cuts cuts = plan_cuts(set, capture.frame_count);
  for (const auto* list : {&cuts.short_gaps, &cuts.cluster_gaps, &cuts.open_gaps}) {
    for (const MarkerGap& gap : *list) cut(capture, gap.marker, gap.begin, gap.end);
  }
  const MarkerCapture before = capture;
  const MarkerSetMatch match = match_marker_set(set, capture.marker_names);
  const GapFillReport report = fill_marker_gaps(capture, {}, &match);
  EXPECT_TRUE(same_gaps(report.unfilled, cuts.open_gaps)) << set.name;
  SetResult result;
  int cut_samples = 0;
  for (const auto* list : {&cuts.short_gaps, &cuts.cluster_gaps}) {
    FillErrors& errors = list == &cuts.short_gaps ? result.spline : result.cluster;
    for (const MarkerGap& gap : *list) {
      cut_samples += gap.end - gap.begin;
      for (int f = gap.begin; f < gap.end; ++f) {
        EXPECT_EQ(capture.sample(f, gap.marker), MarkerSample::Filled) << set.name << " " << gap.marker << " " << f;
        errors.add(position(capture, f, gap.marker) - position(truth, f, gap.marker));
      }
    }
  }
  EXPECT_EQ(report.spline_samples, result.spline.samples) << set.name;
  EXPECT_EQ(report.cluster_samples, result.cluster.samples) << set.name;
  // Filled samples are exactly the cut ones that were filled; measured ones are untouched, to the bit.
  int filled = 0;
  for (size_t k = 0; k < capture.samples.size(); ++k) {
    filled += capture.samples[k] == MarkerSample::Filled ? 1 : 0;
    if (before.samples[k] != MarkerSample::Measured) continue;
    EXPECT_EQ(capture.samples[k], MarkerSample::Measured);
    EXPECT_EQ(std::memcmp(&capture.positions[3 * k], &before.positions[3 * k], 3 * sizeof(float)), 0);
  }
  EXPECT_EQ(filled, cut_samples) << set.name;
  return result;
}

TEST(GapFillOnARealTake, EveryShippedSetsGapsAreFilledCloseToTheTruth) {
  const Motion& motion = real_take();
  ASSERT_EQ(motion.frame_count, 2400);
  ASSERT_DOUBLE_EQ(motion.frame_rate, 120.0);
  FillErrors spline, cluster;
  for (const MarkerSet& set : shipped_marker_sets()) {
    const SetResult result = fill_and_check(set, motion);
    std::cout << "[gap fill] " << set.name << ": spline " << result.spline.samples << " samples, RMS "
              << result.spline.rms_mm() << " mm, max " << result.spline.max_mm << " mm; cluster "
              << result.cluster.samples << " samples, RMS " << result.cluster.rms_mm() << " mm, max "
              << result.cluster.max_mm << " mm\n";
    // Measured (1 mm noise, 0.1 s spline gaps, 1 s cluster gaps): spline RMS 7.7-8.1 mm, max 38 mm (a fast hand
    // in Plug-in Gait); cluster RMS 3.2-4.7 mm, max 21 mm (RASI from LASI, LPSI, RPSI). Without the noise the spline
    // gives 3.6 mm RMS and the cluster 0.0001 mm: the spline's end slopes carry the noise of the samples beside the
    // gap, the cluster's rotation the noise across the cluster. Bounds: a quarter above what was measured.
    EXPECT_GT(result.spline.samples, 2000) << set.name;
    EXPECT_GT(result.cluster.samples, 500) << set.name;
    EXPECT_LT(result.spline.rms_mm(), 10.0) << set.name;
    EXPECT_LT(result.spline.max_mm, 48.0) << set.name;
    EXPECT_LT(result.cluster.rms_mm(), 6.0) << set.name;
    EXPECT_LT(result.cluster.max_mm, 27.0) << set.name;
    EXPECT_GT(result.spline.rms_mm(), 1.0) << set.name;  // the noise is there: a fill is not the truth
    spline.sum_sq += result.spline.sum_sq;
    spline.samples += result.spline.samples;
    spline.max_mm = std::max(spline.max_mm, result.spline.max_mm);
    cluster.sum_sq += result.cluster.sum_sq;
    cluster.samples += result.cluster.samples;
    cluster.max_mm = std::max(cluster.max_mm, result.cluster.max_mm);
  }
  std::cout << "[gap fill] all sets: spline RMS " << spline.rms_mm() << " mm, max " << spline.max_mm
            << " mm; cluster RMS " << cluster.rms_mm() << " mm, max " << cluster.max_mm << " mm\n";
}

}  // namespace
}  // namespace mw

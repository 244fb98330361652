// The partition detector: the take cut where a piecewise-Gaussian model of its frames is likeliest, each unit
// paying one penalty. Each frame is a vector of the pose features (low-passed, weighted by body part), the root's
// travel sideways and forwards in the heading frame, its turning rate and speed, and the square root of the
// smoothed energy; a unit's cost is its negative log-likelihood under a Gaussian with its own mean and (diagonal)
// variances, the noise floor squared added to each variance. Optimal partitioning over a grid of cut positions
// (B. Jackson et al. 2005, "An algorithm for optimal partitioning of data on an interval") with the PELT pruning of
// R. Killick, P. Fearnhead and I. A. Eckley 2012, "Optimal detection of changepoints with a linear computational
// cost": log(variance + floor^2) is concave and a unit's variance is at least the mean of its parts', so cutting a
// unit never raises its cost, and a start that cannot win now never wins later. The cost is that of C. Truong,
// L. Oudre and N. Vayatis 2020, "Selective review of offline change point detection methods", section 4.1.1 (the
// Gaussian model), with a diagonal covariance. Each cut is then placed at frame resolution (place_cuts).
//
// Linear time: running sums of the features and their squares at the grid points make a unit's cost O(D); PELT
// keeps about one unit's worth of starts alive, and the maximum length bounds them; the placement reads each frame
// about three times.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "segment/impl/detectors.h"

namespace mw::impl {
namespace {

constexpr int kMotionFeatures = 5;  // travel sideways, travel forwards, turning, speed, energy

// Per frame: the root's travel in the heading frame over the travel window, its turning rate over the turn window,
// its speed over the speed window (each centred on the frame, clipped at the take's ends), and the square root
// of the smoothed energy.
std::vector<float> motion_features(const BodySignals& s, const PartitionOptions& p,
                                   const std::vector<float>& smoothed_energy) {
  const int n = s.frame_count;
  std::vector<float> out(static_cast<size_t>(n) * kMotionFeatures, 0.0f);
  for (int f = 0; f < n; ++f) {
    out[static_cast<size_t>(f) * kMotionFeatures + 4] = std::sqrt(std::max(0.0f, smoothed_energy[f]));
  }
  // Signals made without a root track (by hand, not by body_signals) have no travel, turning or speed.
  if (s.root_track.size() != static_cast<size_t>(n) * BodySignals::kRootTrackValues) return out;
  const float* track = s.root_track.data();
  auto at = [&](int f, int k) { return track[static_cast<size_t>(f) * BodySignals::kRootTrackValues + k]; };
  // The heading turned since the first frame, summed frame by frame so that a full turn is not lost.
  std::vector<double> turned(n, 0.0);
  for (int f = 1; f < n; ++f) {
    const double cross = at(f - 1, 3) * at(f, 2) - at(f - 1, 2) * at(f, 3);
    const double dot = at(f - 1, 2) * at(f, 2) + at(f - 1, 3) * at(f, 3);
    turned[f] = turned[f - 1] + std::atan2(cross, dot);
  }
  // The window [f - half, f + half] clipped to the take, and its length in seconds.
  struct Window {
    int a, b;
    double seconds;
  };
  const int travel_half = frames_from_seconds(p.travel_window_s / 2, s.frame_rate, 1);
  const int turn_half = frames_from_seconds(p.turn_window_s / 2, s.frame_rate, 1);
  const int speed_half = frames_from_seconds(p.speed_window_s / 2, s.frame_rate, 1);
  auto window = [&](int f, int half) {
    const int a = std::max(0, f - half);
    const int b = std::min(n - 1, f + half);
    return Window{a, b, std::max(1, b - a) / s.frame_rate};
  };
  for (int f = 0; f < n; ++f) {
    float* v = out.data() + static_cast<size_t>(f) * kMotionFeatures;
    const Window travel = window(f, travel_half);
    const double dx = (at(travel.b, 0) - at(travel.a, 0)) / travel.seconds;
    const double dz = (at(travel.b, 1) - at(travel.a, 1)) / travel.seconds;
    const double left_x = at(f, 2);
    const double left_z = at(f, 3);
    v[0] = static_cast<float>(dx * left_x + dz * left_z);   // towards the body's left
    v[1] = static_cast<float>(-dx * left_z + dz * left_x);  // forwards (left x up)
    const Window turn = window(f, turn_half);
    v[2] = static_cast<float>((turned[turn.b] - turned[turn.a]) / turn.seconds);
    const Window speed = window(f, speed_half);
    v[3] = static_cast<float>(std::hypot(at(speed.b, 0) - at(speed.a, 0), at(speed.b, 1) - at(speed.a, 1)) /
                              speed.seconds);
  }
  return out;
}

// A pose feature's weight by the body part of its joint: the arms carry most of what distinguishes one gesture from
// another; the legs and trunk also move with the steps and the balance inside one behaviour.
double part_weight(JointRole role, const PartitionOptions& p) {
  switch (role) {
    case JointRole::Head:
    case JointRole::LeftShoulder:
    case JointRole::RightShoulder:
      return p.trunk_weight;
    case JointRole::LeftElbow:
    case JointRole::RightElbow:
    case JointRole::LeftWrist:
    case JointRole::RightWrist:
      return p.arm_weight;
    default:
      return p.leg_weight;
  }
}

}  // namespace

double gaussian_unit_cost(const double* sum_begin, const double* sum_end, const double* squares_begin,
                          const double* squares_end, int frames, const PartitionCost& cost) {
  double total = 0.0;
  const double count = frames;
  for (size_t d = 0; d < cost.weights.size(); ++d) {
    const double mean = (sum_end[d] - sum_begin[d]) / count;
    const double variance = std::max(0.0, (squares_end[d] - squares_begin[d]) / count - mean * mean);
    total += cost.weights[d] * std::log(variance + cost.floor_variance);
  }
  return 0.5 * count / cost.frame_rate * total;
}

std::vector<int> place_cuts(const std::vector<int>& cuts, int frames, const std::function<void(int, double*)>& row,
                            const PartitionCost& cost, UnitLengthFrames lengths, int reach_frames, double tolerance) {
  if (reach_frames <= 0) return cuts;
  const size_t dims = cost.weights.size();
  std::vector<int> placed;
  std::vector<double> total(dims), total_squares(dims), left(dims), left_squares(dims), x(dims);
  const std::vector<double> zero(dims, 0.0);
  std::vector<double> split;  // the cost of the two units, cut at first + k
  for (size_t i = 0; i < cuts.size(); ++i) {
    // The units on either side: from the cut placed before, to the next cut where the grid put it (it is placed
    // in its turn); both stay within the lengths.
    const int a = placed.empty() ? 0 : placed.back();
    const int b = i + 1 < cuts.size() ? cuts[i + 1] : frames;
    const int first = std::max({a + lengths.min_frames, b - lengths.max_frames, cuts[i] - reach_frames});
    const int last = std::min({b - lengths.min_frames, a + lengths.max_frames, cuts[i] + reach_frames});
    if (last < first) {
      placed.push_back(cuts[i]);
      continue;
    }
    // Sums over [a, b), and over [a, f) as f moves through [first, last].
    std::fill(total.begin(), total.end(), 0.0);
    std::fill(total_squares.begin(), total_squares.end(), 0.0);
    std::fill(left.begin(), left.end(), 0.0);
    std::fill(left_squares.begin(), left_squares.end(), 0.0);
    auto add = [&](int f, std::vector<double>& sum, std::vector<double>& squares) {
      row(f, x.data());
      for (size_t d = 0; d < dims; ++d) {
        sum[d] += x[d];
        squares[d] += x[d] * x[d];
      }
    };
    for (int f = a; f < b; ++f) add(f, total, total_squares);
    for (int f = a; f < first; ++f) add(f, left, left_squares);
    split.clear();
    for (int f = first; f <= last; ++f) {
      split.push_back(
          gaussian_unit_cost(zero.data(), left.data(), zero.data(), left_squares.data(), f - a, cost) +
          gaussian_unit_cost(left.data(), total.data(), left_squares.data(), total_squares.data(), b - f, cost));
      add(f, left, left_squares);
    }
    const double least = *std::min_element(split.begin(), split.end());
    size_t k = 0;
    while (split[k] > least + tolerance) ++k;
    placed.push_back(first + static_cast<int>(k));
  }
  return placed;
}

GridSums grid_sums(int frames, int dims, int step, const std::function<void(int, double*)>& row) {
  GridSums out;
  out.dims = dims;
  for (int f = 0; f < frames; f += step) out.grid.push_back(f);
  out.grid.push_back(frames);
  const size_t points = out.grid.size();
  out.sum.assign(points * dims, 0.0);
  out.sum_squares.assign(points * dims, 0.0);
  // Sums of x - x(frame 0), which keeps their cancellation small over hours.
  std::vector<double> origin(dims, 0.0), x(dims), s1(dims, 0.0), s2(dims, 0.0);
  if (frames > 0) row(0, origin.data());
  int f = 0;
  for (size_t k = 1; k < points; ++k) {
    for (; f < out.grid[k]; ++f) {
      row(f, x.data());
      for (int d = 0; d < dims; ++d) {
        const double centred = x[d] - origin[d];
        s1[d] += centred;
        s2[d] += centred * centred;
      }
    }
    std::copy(s1.begin(), s1.end(), out.sum.begin() + static_cast<ptrdiff_t>(k * dims));
    std::copy(s2.begin(), s2.end(), out.sum_squares.begin() + static_cast<ptrdiff_t>(k * dims));
  }
  return out;
}

std::optional<std::vector<int>> optimal_partition(const GridSums& sums, const PartitionCost& cost,
                                                  UnitLengthFrames lengths, bool prune) {
  const std::vector<int>& grid = sums.grid;
  const int dims = sums.dims;
  const int points = static_cast<int>(grid.size());
  auto unit_cost = [&](int a, int b) {
    return gaussian_unit_cost(sums.sum.data() + static_cast<size_t>(a) * dims,
                              sums.sum.data() + static_cast<size_t>(b) * dims,
                              sums.sum_squares.data() + static_cast<size_t>(a) * dims,
                              sums.sum_squares.data() + static_cast<size_t>(b) * dims, grid[b] - grid[a], cost);
  };

  constexpr double kUnreachable = std::numeric_limits<double>::infinity();
  std::vector<double> best(points, kUnreachable);
  std::vector<int> previous(points, -1);
  best[0] = 0.0;
  // Starts still in the running, ascending, each with the grid point at which PELT first found it beaten (-1:
  // never). A start beaten at j is dropped only once j itself can start a unit ending at the point considered: the
  // proof that it cannot win again needs j as the alternative.
  struct Start {
    int point;
    int beaten_at;
  };
  std::vector<Start> alive;
  std::vector<double> reached;
  int next = 0;  // the next grid point to become a possible start
  for (int j = 1; j < points; ++j) {
    while (next < j && grid[j] - grid[next] >= lengths.min_frames) {
      if (best[next] < kUnreachable) alive.push_back({next, -1});
      ++next;
    }
    // Starts more than the maximum length back can never end a unit again; beaten ones go once their rival can.
    std::erase_if(alive, [&](const Start& s) {
      return grid[j] - grid[s.point] > lengths.max_frames ||
             (s.beaten_at >= 0 && grid[j] - grid[s.beaten_at] >= lengths.min_frames);
    });
    if (alive.empty()) continue;
    reached.resize(alive.size());
    size_t chosen = 0;
    for (size_t i = 0; i < alive.size(); ++i) {
      reached[i] = best[alive[i].point] + unit_cost(alive[i].point, j);
      if (reached[i] < reached[chosen]) chosen = i;
    }
    best[j] = reached[chosen] + cost.penalty;
    previous[j] = alive[chosen].point;
    // PELT (K = 0): a start whose cost to here is already above the best with a cut here never does better later.
    if (!prune) continue;
    for (size_t i = 0; i < alive.size(); ++i) {
      if (reached[i] > best[j] && alive[i].beaten_at < 0) alive[i].beaten_at = j;
    }
  }
  if (best[points - 1] == kUnreachable) return std::nullopt;
  std::vector<int> cuts;
  for (int k = previous[points - 1]; k > 0; k = previous[k]) cuts.push_back(grid[k]);
  std::reverse(cuts.begin(), cuts.end());
  return cuts;
}

std::vector<float> partition_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                       std::vector<float>& curve) {
  const PartitionOptions& p = options.partition;
  const int n = signals.frame_count;
  curve = smooth_gaussian_box(signals.energy, options.energy.smoothing_s * signals.frame_rate);
  std::vector<float> costs = forced_cut_costs(curve);
  const UnitLengthFrames lengths = unit_length_frames(options, signals.frame_rate);
  // A take shorter than twice the minimum stays one unit (choose_boundaries' rule): nothing to compute.
  if (n < 2 || n < 2 * lengths.min_frames) return costs;
  const int pose = signals.feature_count;
  const int dims = pose + kMotionFeatures;
  const std::vector<float> motion = motion_features(signals, p, curve);
  // The pose low-passed, feature by feature (three box filters: linear time whatever the width).
  const std::vector<float> smoothed =
      smooth_gaussian_box_channels(signals.pose_features, pose, p.pose_smoothing_s * signals.frame_rate);
  const std::function<void(int, double*)> row = [&](int f, double* x) {
    const float* features = smoothed.data() + static_cast<size_t>(f) * pose;
    for (int d = 0; d < pose; ++d) x[d] = features[d];
    for (int d = 0; d < kMotionFeatures; ++d) x[pose + d] = motion[static_cast<size_t>(f) * kMotionFeatures + d];
  };
  PartitionCost cost;
  // Pose features are x, y, z per role in signals.roles, then the root's height (weight 1).
  cost.weights.assign(dims, 1.0);
  for (size_t r = 0; r < signals.roles.size(); ++r) {
    for (int c = 0; c < 3; ++c) cost.weights[3 * r + c] = part_weight(signals.roles[r], p);
  }
  const double motion_weights[kMotionFeatures] = {p.travel_weight, p.travel_weight, p.turn_weight, p.speed_weight,
                                                  p.energy_weight};
  for (int d = 0; d < kMotionFeatures; ++d) cost.weights[pose + d] = motion_weights[d];
  cost.floor_variance = p.noise_floor * p.noise_floor;
  cost.penalty = p.penalty;
  cost.frame_rate = signals.frame_rate;
  std::optional<std::vector<int>> grid_cuts = optimal_partition(
      grid_sums(n, dims, frames_from_seconds(p.step_s, signals.frame_rate, 1), row), cost, lengths, true);
  // Units on the grid are whole steps long; where no cutting into such units fits the lengths (a step coarse
  // against them), the search runs again on every frame.
  if (!grid_cuts) grid_cuts = optimal_partition(grid_sums(n, dims, 1, row), cost, lengths, true);
  if (!grid_cuts) return costs;
  const std::vector<int> cuts =
      place_cuts(*grid_cuts, n, row, cost, lengths,
                 p.placement_reach_s > 0 ? frames_from_seconds(p.placement_reach_s, signals.frame_rate, 1) : 0,
                 p.placement_tolerance);
  for (int cut : cuts) costs[cut] = -1.0f;
  return costs;
}

}  // namespace mw::impl

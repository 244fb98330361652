// The partition detector: the take cut where a piecewise-Gaussian model of its frames is likeliest, each unit
// paying one penalty. Each frame is a vector of the pose features, the root's travel sideways and forwards in the
// heading frame, its turning rate and the square root of the smoothed energy; a unit's cost is its negative
// log-likelihood under a Gaussian with its own mean and (diagonal) variances, every variance at least the noise
// floor squared. Optimal partitioning over a grid of cut positions (B. Jackson et al. 2005, "An algorithm for
// optimal partitioning of data on an interval") with the PELT pruning of R. Killick, P. Fearnhead and I. A. Eckley
// 2012, "Optimal detection of changepoints with a linear computational cost": the cost is a minimum over each
// unit's parameters, so cutting a unit never raises it, and a start that cannot win now never wins later. The
// cost is that of C. Truong, L. Oudre and N. Vayatis 2020, "Selective review of offline change point detection
// methods", section 4.1.1 (the Gaussian model), with a diagonal covariance.
//
// Linear time: running sums of the features and their squares at the grid points make a unit's cost O(D); PELT
// keeps about one unit's worth of starts alive, and the maximum length bounds them.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "segment/impl/detectors.h"

namespace mw::impl {
namespace {

constexpr int kMotionFeatures = 4;  // travel sideways, travel forwards, turning, energy

// Per frame: the root's travel in the heading frame (the heading averaged over the window) and its turning rate, over
// `half` frames each side (clipped at the take's ends), and the square root of the smoothed energy.
struct MotionFeatures {
  std::vector<float> values;  // [frames x kMotionFeatures]
};

MotionFeatures motion_features(const BodySignals& s, const std::vector<float>& smoothed_energy, int half) {
  const int n = s.frame_count;
  const float* track = s.root_track.data();
  auto at = [&](int f, int k) { return track[static_cast<size_t>(f) * BodySignals::kRootTrackValues + k]; };
  // The heading turned since the first frame, summed frame by frame so that a full turn is not lost.
  std::vector<double> turned(n, 0.0);
  for (int f = 1; f < n; ++f) {
    const double cross = at(f - 1, 3) * at(f, 2) - at(f - 1, 2) * at(f, 3);
    const double dot = at(f - 1, 2) * at(f, 2) + at(f - 1, 3) * at(f, 3);
    turned[f] = turned[f - 1] + std::atan2(cross, dot);
  }
  // The heading's left vector summed from the first frame: its mean over a window is the heading with the gait's
  // sway of the hips averaged out, so that travel sideways is the walk's direction, not the sway's.
  std::vector<double> left_x_sum(n + 1, 0.0), left_z_sum(n + 1, 0.0);
  for (int f = 0; f < n; ++f) {
    left_x_sum[f + 1] = left_x_sum[f] + at(f, 2);
    left_z_sum[f + 1] = left_z_sum[f] + at(f, 3);
  }
  MotionFeatures out;
  out.values.resize(static_cast<size_t>(n) * kMotionFeatures);
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - half);
    const int b = std::min(n - 1, f + half);
    const double seconds = std::max(1, b - a) / s.frame_rate;
    const double dx = (at(b, 0) - at(a, 0)) / seconds;
    const double dz = (at(b, 1) - at(a, 1)) / seconds;
    double left_x = left_x_sum[b + 1] - left_x_sum[a];
    double left_z = left_z_sum[b + 1] - left_z_sum[a];
    const double length = std::hypot(left_x, left_z);
    left_x = length > 1e-9 ? left_x / length : at(f, 2);
    left_z = length > 1e-9 ? left_z / length : at(f, 3);
    float* v = out.values.data() + static_cast<size_t>(f) * kMotionFeatures;
    v[0] = static_cast<float>(dx * left_x + dz * left_z);   // towards the body's left
    v[1] = static_cast<float>(-dx * left_z + dz * left_x);  // forwards (left x up)
    v[2] = static_cast<float>((turned[b] - turned[a]) / seconds);
    v[3] = std::sqrt(std::max(0.0f, smoothed_energy[f]));
  }
  return out;
}

}  // namespace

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

std::vector<int> optimal_partition(const GridSums& sums, const PartitionCost& cost, UnitLengthFrames lengths,
                                   bool prune) {
  const std::vector<int>& grid = sums.grid;
  const int dims = sums.dims;
  const int points = static_cast<int>(grid.size());
  // The unit [grid[a], grid[b]): its negative log-likelihood (without the constant), per second of motion so that
  // the penalty does not depend on the frame rate.
  auto unit_cost = [&](int a, int b) {
    const double frames = grid[b] - grid[a];
    const double* s1a = sums.sum.data() + static_cast<size_t>(a) * dims;
    const double* s1b = sums.sum.data() + static_cast<size_t>(b) * dims;
    const double* s2a = sums.sum_squares.data() + static_cast<size_t>(a) * dims;
    const double* s2b = sums.sum_squares.data() + static_cast<size_t>(b) * dims;
    double total = 0.0;
    for (int d = 0; d < dims; ++d) {
      const double mean = (s1b[d] - s1a[d]) / frames;
      const double variance = std::max(0.0, (s2b[d] - s2a[d]) / frames - mean * mean);
      const double v = std::max(variance, cost.floor_variance);
      total += cost.weights[d] * (std::log(v) + variance / v);
    }
    return 0.5 * frames / cost.frame_rate * total;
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
  std::vector<int> cuts;
  if (best[points - 1] == kUnreachable) return cuts;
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
  if (n < 2) return costs;
  const int pose = signals.feature_count;
  const int dims = pose + kMotionFeatures;
  const MotionFeatures motion =
      motion_features(signals, curve, frames_from_seconds(p.travel_window_s / 2, signals.frame_rate, 1));
  const GridSums sums = grid_sums(n, dims, frames_from_seconds(p.step_s, signals.frame_rate, 1), [&](int f, double* x) {
    const float* features = signals.features(f);
    for (int d = 0; d < pose; ++d) x[d] = features[d];
    for (int d = 0; d < kMotionFeatures; ++d) x[pose + d] = motion.values[static_cast<size_t>(f) * kMotionFeatures + d];
  });
  PartitionCost cost;
  cost.weights.assign(dims, 1.0);
  for (int d = pose; d < dims; ++d) cost.weights[d] = p.motion_weight;
  cost.floor_variance = p.noise_floor * p.noise_floor;
  cost.penalty = p.penalty;
  cost.frame_rate = signals.frame_rate;
  for (int cut : optimal_partition(sums, cost, unit_length_frames(options, signals.frame_rate), true))
    costs[cut] = -1.0f;
  return costs;
}

}  // namespace mw::impl

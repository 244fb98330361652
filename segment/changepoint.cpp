// The change-point detector: a boundary where the frames before and the frames after a frame are best described
// by two different Gaussians rather than one. For every frame t the W frames before and the W frames from t are
// compared by the generalised likelihood ratio of a change in mean and variance of independent Gaussian features
// (C. Truong, L. Oudre, N. Vayatis, "Selective review of offline change point detection methods", Signal
// Processing 167, 2020: section 5.2.2, window sliding, with the cost c_Sigma of section 4.1.1 on a diagonal
// covariance). The score, per feature and per frame, is
//   s(t) = 1/E sum_j [ log v_j(both) - (log v_j(before) + log v_j(after)) / 2 ],
// each v_j a window's variance of feature j, at least noise_floor^2. It is 0 when both sides are alike and grows
// as either the mean or the spread of a feature changes (standing still versus walking on the spot differ in
// spread, a walk forward and a walk to the left in the root's displacement). Peaks of s that are the highest
// within peak_s on each side and at least the threshold are the candidates; choose_boundaries keeps the units
// within their lengths.
//
// Linear time: running sums of x and x^2 of both windows, updated by one frame per step: O(frames x E).
#include <algorithm>
#include <cmath>
#include <deque>

#include "segment/impl/detectors.h"

namespace mw::impl {
namespace {

// The features of one frame: the pose features, then the root's horizontal displacement over motion_s
// centred on the frame, in the frame's heading frame (left, forward), in heights.
class FrameFeatures {
 public:
  FrameFeatures(const BodySignals& signals, double motion_s)
      : s_(signals),
        half_(std::max(1, static_cast<int>(std::lround(motion_s * signals.frame_rate / 2)))),
        row_(signals.feature_count + 2) {}
  int count() const { return static_cast<int>(row_.size()); }
  const double* operator()(int f) {
    const float* pose = s_.features(f);
    for (int j = 0; j < s_.feature_count; ++j) row_[j] = pose[j];
    const int n = s_.frame_count;
    const float* a = s_.root_track.data() + 4 * static_cast<size_t>(std::max(0, f - half_));
    const float* b = s_.root_track.data() + 4 * static_cast<size_t>(std::min(n - 1, f + half_));
    const float* here = s_.root_track.data() + 4 * static_cast<size_t>(f);
    const double dx = b[0] - a[0];
    const double dz = b[1] - a[1];
    // left = (lx, 0, lz); forward = left x up = (-lz, 0, lx) ... (sin, 0, cos) for left (cos, 0, -sin).
    row_[s_.feature_count] = dx * here[2] + dz * here[3];
    row_[s_.feature_count + 1] = -dx * here[3] + dz * here[2];
    return row_.data();
  }

 private:
  const BodySignals& s_;
  int half_;
  std::vector<double> row_;
};

struct Window {
  std::vector<double> sum;
  std::vector<double> sum_sq;
  int count = 0;
  explicit Window(int dims) : sum(dims, 0.0), sum_sq(dims, 0.0) {}
  void add(const double* x, double sign) {
    for (size_t j = 0; j < sum.size(); ++j) {
      sum[j] += sign * x[j];
      sum_sq[j] += sign * x[j] * x[j];
    }
    count += sign > 0 ? 1 : -1;
  }
};

}  // namespace

std::vector<float> change_point_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                          std::vector<float>& curve) {
  const ChangePointOptions& c = options.change;
  const int n = signals.frame_count;
  std::vector<float> costs =
      forced_cut_costs(smooth_gaussian_box(signals.energy, options.energy.smoothing_s * signals.frame_rate));
  curve.assign(n, 0.0f);
  const int w = frames_from_seconds(c.window_s, signals.frame_rate, 2);
  if (n < 2 * w + 1) return costs;
  // Still stretches (the smoothed energy below still_energy for at least still_s) are left out: the score is
  // computed on the active frames only, so that a pause between two actions, or before and after one, is no
  // change in itself; a change across a pause is placed at gap_position of the way through it.
  const std::vector<float> smoothed =
      smooth_gaussian_box(signals.energy, options.energy.smoothing_s * signals.frame_rate);
  const int least_gap = frames_from_seconds(c.still_s, signals.frame_rate, 1);
  std::vector<int> active;
  active.reserve(n);
  for (int f = 0; f < n;) {
    if (smoothed[f] >= c.still_energy) {
      active.push_back(f++);
      continue;
    }
    int end = f;
    while (end < n && smoothed[end] < c.still_energy) ++end;
    if (end - f < least_gap) {
      for (; f < end; ++f) active.push_back(f);
    }
    f = end;
  }
  const int m = static_cast<int>(active.size());
  if (m < 2 * w + 1) return costs;
  FrameFeatures features(signals, c.motion_s);
  const int e = features.count();
  const double floor_variance = c.noise_floor * c.noise_floor;
  Window before(e);
  Window after(e);
  for (int i = 0; i < w; ++i) before.add(features(active[i]), 1.0);
  for (int i = w; i < 2 * w; ++i) after.add(features(active[i]), 1.0);
  auto variance = [&](double sum, double sum_sq, int count) {
    const double mean = sum / count;
    return std::max(sum_sq / count - mean * mean, floor_variance);
  };
  std::vector<float> score(m, 0.0f);
  for (int i = w;; ++i) {
    double total = 0.0;
    for (int j = 0; j < e; ++j) {
      const double vb = variance(before.sum[j], before.sum_sq[j], before.count);
      const double va = variance(after.sum[j], after.sum_sq[j], after.count);
      const double vboth =
          variance(before.sum[j] + after.sum[j], before.sum_sq[j] + after.sum_sq[j], before.count + after.count);
      total += std::log(vboth) - 0.5 * (std::log(vb) + std::log(va));
    }
    score[i] = static_cast<float>(total / e);
    if (i + w >= m) break;
    const std::vector<double> entering(features(active[i]), features(active[i]) + e);
    before.add(entering.data(), 1.0);
    before.add(features(active[i - w]), -1.0);
    after.add(entering.data(), -1.0);
    after.add(features(active[i + w]), 1.0);
  }
  // Candidates. A still stretch is where one action ends and the next begins, if any: each is a candidate when
  // the score near it (within half a window) reaches the threshold, and it goes at gap_position of the way
  // through the stretch. Elsewhere a candidate is a peak of the score, the highest within peak_s on each side,
  // at least the threshold, and no still stretch within peak_s.
  const int radius = frames_from_seconds(c.peak_s, signals.frame_rate, 1);
  const std::vector<float> left = sliding_max(score, radius, false);
  const std::vector<float> right = sliding_max(score, radius, true);
  const int reach = std::max(1, w / 2);
  const std::vector<float> near_left = sliding_max(score, reach, false);
  const std::vector<float> near_right = sliding_max(score, reach, true);
  std::vector<int> last_gap(m, -1);  // the latest junction at or before i (a junction: a still stretch before i)
  std::vector<int> next_gap(m, -1);  // the earliest at or after i
  for (int i = 1; i < m; ++i) last_gap[i] = active[i] - active[i - 1] > 1 ? i : last_gap[i - 1];
  for (int i = m - 1; i >= 1; --i) {
    next_gap[i] = active[i] - active[i - 1] > 1 ? i : (i + 1 < m ? next_gap[i + 1] : -1);
  }
  for (int i = 1; i < m; ++i) {
    curve[active[i]] = score[i];
    if (active[i] - active[i - 1] > 1) {
      const float v = std::max(near_left[i], near_right[i]);
      if (v < c.threshold) continue;
      const int gap_begin = active[i - 1] + 1;
      const int frame = gap_begin + static_cast<int>(std::lround(c.gap_position * (active[i] - gap_begin)));
      costs[frame] = -static_cast<float>(v / c.threshold);
      continue;
    }
    const float v = score[i];
    if (v < c.threshold || v < left[i] || v < right[i] || score[i - 1] == v) continue;
    if ((last_gap[i] >= 0 && i - last_gap[i] <= radius) || (next_gap[i] >= 0 && next_gap[i] - i <= radius)) continue;
    costs[active[i]] = -static_cast<float>(v / c.threshold);
  }
  return costs;
}

}  // namespace mw::impl

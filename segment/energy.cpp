// The energy detector: unit motions begin and end where the body is (nearly) still, at the minima of a smoothed
// kinetic-energy curve. A minimum is a candidate when it dips well below the peaks on both sides of it; which
// candidates become boundaries is left to choose_boundaries, which keeps the units within their lengths.
#include <algorithm>
#include <deque>

#include "segment/impl/detectors.h"

namespace mw::impl {
namespace {

// out[t] = max of values over [t - radius, t] (left) or [t, t + radius] (right), clipped to the range.
std::vector<float> sliding_max(const std::vector<float>& values, int radius, bool right) {
  const int n = static_cast<int>(values.size());
  std::vector<float> out(n);
  std::deque<int> window;  // indices with decreasing values from the front
  auto push = [&](int i) {
    while (!window.empty() && values[window.back()] <= values[i]) window.pop_back();
    window.push_back(i);
  };
  if (!right) {
    for (int t = 0; t < n; ++t) {
      push(t);
      while (window.front() < t - radius) window.pop_front();
      out[t] = values[window.front()];
    }
  } else {
    for (int t = n - 1; t >= 0; --t) {
      push(t);
      while (window.front() > t + radius) window.pop_front();
      out[t] = values[window.front()];
    }
  }
  return out;
}

}  // namespace

std::vector<float> energy_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                    std::vector<float>& curve) {
  const EnergyOptions& e = options.energy;
  curve = smooth_gaussian_box(signals.energy, e.smoothing_s * signals.frame_rate);
  std::vector<float> costs = forced_cut_costs(curve);
  const int n = static_cast<int>(curve.size());
  const int radius = frames_from_seconds(e.window_s, signals.frame_rate, 1);
  const std::vector<float> left = sliding_max(curve, radius, false);
  const std::vector<float> right = sliding_max(curve, radius, true);
  // Minima, a flat bottom counted once at its middle; the ends of the take are never minima.
  int t = 1;
  while (t < n - 1) {
    if (!(curve[t] < curve[t - 1])) {
      ++t;
      continue;
    }
    int last = t;
    while (last + 1 < n && curve[last + 1] == curve[t]) ++last;
    if (last + 1 >= n || curve[last + 1] < curve[t]) {
      t = last + 1;
      continue;
    }
    const int middle = (t + last) / 2;
    const float peak = std::min(left[t], right[last]);
    const float depth = peak > 0 ? 1.0f - curve[middle] / peak : 0.0f;
    // A deeper dip between livelier peaks is a better boundary; the dip's depth is the reward.
    if (peak >= e.activity_floor && depth >= e.min_depth) costs[middle] = -depth;
    t = last + 1;
  }
  return costs;
}

}  // namespace mw::impl

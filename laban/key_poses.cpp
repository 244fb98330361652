#include "laban/key_poses.h"

#include <algorithm>
#include <cmath>

#include "motion/smoothing.h"

namespace mw {

std::vector<float> smoothed_speed(std::span<const float> trajectory, int frame_count, double frame_rate,
                                  double sigma_s) {
  const std::vector<float> smoothed =
      smooth_gaussian_channels(trajectory.first(3 * static_cast<size_t>(frame_count)), 3, sigma_s * frame_rate);
  std::vector<float> speed(frame_count, 0.0f);
  for (int f = 0; f < frame_count; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, frame_count - 1);
    if (a == b) continue;
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = smoothed[3 * b + c] - smoothed[3 * a + c];
      d2 += d * d;
    }
    speed[f] = static_cast<float>(std::sqrt(d2) * frame_rate / (b - a));
  }
  return speed;
}

std::vector<int> rest_frames(std::span<const float> speed, float min_rise) {
  const int n = static_cast<int>(speed.size());
  std::vector<int> minima;
  for (int i = 1; i + 1 < n; ++i) {
    if (speed[i] <= speed[i - 1] && speed[i] < speed[i + 1]) minima.push_back(i);
  }
  bool changed = true;
  while (changed && minima.size() > 1) {
    changed = false;
    for (size_t k = 0; k + 1 < minima.size(); ++k) {
      const int a = minima[k], b = minima[k + 1];
      const float peak = *std::max_element(speed.begin() + a, speed.begin() + b + 1);
      if (peak - std::max(speed[a], speed[b]) < min_rise) {
        minima.erase(minima.begin() + static_cast<long>(speed[a] > speed[b] ? k : k + 1));
        changed = true;
        break;
      }
    }
  }
  return minima;
}

std::vector<int> merge_rest_frames(const std::vector<std::vector<int>>& per_limb, int window_frames) {
  std::vector<int> all;
  for (const auto& limb : per_limb) all.insert(all.end(), limb.begin(), limb.end());
  std::sort(all.begin(), all.end());
  std::vector<int> keys;
  size_t i = 0;
  while (i < all.size()) {
    const int first = all[i];
    int latest = first;
    while (i < all.size() && all[i] - first <= window_frames) latest = all[i++];
    if (keys.empty() || keys.back() != latest) keys.push_back(latest);
  }
  return keys;
}

std::vector<int> every_n_frames(int frame_count, int n) {
  std::vector<int> keys;
  for (int f = 0; f < frame_count; f += std::max(n, 1)) keys.push_back(f);
  return keys;
}

}  // namespace mw

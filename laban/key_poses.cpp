#include "laban/key_poses.h"

#include <algorithm>
#include <cmath>

namespace mw {

std::vector<float> gaussian_smooth(std::span<const float> signal, double sigma_frames) {
  const int n = static_cast<int>(signal.size());
  if (sigma_frames <= 0 || n == 0) return {signal.begin(), signal.end()};
  // Past the signal's length a wider kernel only repeats the end samples; bounding it here also keeps a huge
  // sigma (an absurd frame rate) from overflowing the int (issue 16).
  const int radius = static_cast<int>(std::min<double>(std::ceil(3 * sigma_frames), n));
  std::vector<double> kernel(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) kernel[k + radius] = std::exp(-0.5 * k * k / (sigma_frames * sigma_frames));
  std::vector<float> out(n);
  for (int i = 0; i < n; ++i) {
    double sum = 0, weight = 0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = std::clamp(i + k, 0, n - 1);
      sum += kernel[k + radius] * signal[j];
      weight += kernel[k + radius];
    }
    out[i] = static_cast<float>(sum / weight);
  }
  return out;
}

std::vector<float> smoothed_speed(std::span<const float> trajectory, int frame_count, double frame_rate,
                                  double sigma_s) {
  std::vector<float> smoothed(3 * frame_count);
  std::vector<float> channel(frame_count);
  for (int c = 0; c < 3; ++c) {
    for (int f = 0; f < frame_count; ++f) channel[f] = trajectory[3 * f + c];
    const std::vector<float> s = gaussian_smooth(channel, sigma_s * frame_rate);
    for (int f = 0; f < frame_count; ++f) smoothed[3 * f + c] = s[f];
  }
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

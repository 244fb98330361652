#include "motion/smoothing.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mw {

std::vector<float> smooth_gaussian(std::span<const float> signal, double sigma_frames) {
  const int n = static_cast<int>(signal.size());
  if (!(sigma_frames > 0) || n == 0) return {signal.begin(), signal.end()};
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

std::vector<float> smooth_gaussian_channels(std::span<const float> samples, int channels, double sigma_frames) {
  assert(channels > 0 && samples.size() % static_cast<size_t>(channels) == 0);
  const size_t count = samples.size() / static_cast<size_t>(channels);
  std::vector<float> out(samples.size());
  std::vector<float> channel(count);
  for (int c = 0; c < channels; ++c) {
    for (size_t i = 0; i < count; ++i) channel[i] = samples[i * channels + c];
    const std::vector<float> smoothed = smooth_gaussian(channel, sigma_frames);
    for (size_t i = 0; i < count; ++i) out[i * channels + c] = smoothed[i];
  }
  return out;
}

}  // namespace mw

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

namespace {

// `smooth` applied to each of the interleaved channels of [samples x channels] on its own.
template <typename Smooth>
std::vector<float> smooth_each_channel(std::span<const float> samples, int channels, Smooth smooth) {
  assert(channels > 0 && samples.size() % static_cast<size_t>(channels) == 0);
  const size_t count = samples.size() / static_cast<size_t>(channels);
  std::vector<float> out(samples.size());
  std::vector<float> channel(count);
  for (int c = 0; c < channels; ++c) {
    for (size_t i = 0; i < count; ++i) channel[i] = samples[i * channels + c];
    const std::vector<float> smoothed = smooth(channel);
    for (size_t i = 0; i < count; ++i) out[i * channels + c] = smoothed[i];
  }
  return out;
}

}  // namespace

std::vector<float> smooth_gaussian_channels(std::span<const float> samples, int channels, double sigma_frames) {
  return smooth_each_channel(samples, channels,
                             [&](const std::vector<float>& channel) { return smooth_gaussian(channel, sigma_frames); });
}

std::vector<float> smooth_gaussian_box_channels(std::span<const float> samples, int channels, double sigma_frames) {
  return smooth_each_channel(
      samples, channels, [&](const std::vector<float>& channel) { return smooth_gaussian_box(channel, sigma_frames); });
}

namespace {

// One pass of a centred box of odd width over `in`, the ends extended by their value.
void box_pass(const std::vector<float>& in, std::vector<float>& out, int radius) {
  const int n = static_cast<int>(in.size());
  out.resize(n);
  if (n == 0) return;
  auto at = [&](int i) { return static_cast<double>(in[std::clamp(i, 0, n - 1)]); };
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) sum += at(i);
  const double width = 2.0 * radius + 1.0;
  for (int i = 0; i < n; ++i) {
    out[i] = static_cast<float>(sum / width);
    sum += at(i + radius + 1) - at(i - radius);
  }
}

}  // namespace

std::vector<float> smooth_gaussian_box(const std::vector<float>& values, double sigma_frames) {
  // Three passes of a box of width w have variance 3 (w^2 - 1) / 12: the nearest odd w to sqrt(4 sigma^2 + 1).
  const double width = std::sqrt(4.0 * sigma_frames * sigma_frames + 1.0);
  const int radius = std::max(0, static_cast<int>(std::lround((width - 1.0) / 2.0)));
  if (radius == 0) return values;
  std::vector<float> a;
  std::vector<float> b;
  box_pass(values, a, radius);
  box_pass(a, b, radius);
  box_pass(b, a, radius);
  return a;
}

}  // namespace mw

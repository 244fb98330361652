#include "motion/smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace mw {
namespace {

TEST(SmoothGaussian, LeavesConstantsAndZeroSigmaAlone) {
  const std::vector<float> constant(50, 2.5f);
  for (float value : smooth_gaussian(constant, 4.0)) EXPECT_NEAR(value, 2.5f, 1e-6f);
  const std::vector<float> noisy = {1, -3, 8, 0.5f, 2};
  EXPECT_EQ(smooth_gaussian(noisy, 0.0), noisy);
  EXPECT_EQ(smooth_gaussian(noisy, -1.0), noisy);
  EXPECT_EQ(smooth_gaussian(noisy, NAN), noisy);
  EXPECT_TRUE(smooth_gaussian(std::vector<float>{}, 3.0).empty());
}

// An impulse far from the ends comes out as the sampled Gaussian: unit sum, the kernel's ratio between neighbours,
// symmetric, and its variance sigma^2.
TEST(SmoothGaussian, ImpulseBecomesTheSampledGaussian) {
  const double sigma = 3.0;
  std::vector<float> impulse(101, 0.0f);
  impulse[50] = 1.0f;
  const std::vector<float> out = smooth_gaussian(impulse, sigma);
  ASSERT_EQ(out.size(), impulse.size());
  EXPECT_NEAR(std::accumulate(out.begin(), out.end(), 0.0), 1.0, 1e-6);
  for (int k = 1; k <= 9; ++k) {
    EXPECT_NEAR(out[50 + k], out[50 - k], 1e-7f) << k;
    EXPECT_NEAR(out[50 + k] / out[50 + k - 1], std::exp(-0.5 * (2 * k - 1) / (sigma * sigma)), 1e-4) << k;
  }
  EXPECT_EQ(out[50 + 10], 0.0f);  // the kernel ends at 3 sigma
  double variance = 0.0;
  for (int i = 0; i < 101; ++i) variance += out[i] * (i - 50.0) * (i - 50.0);
  EXPECT_NEAR(variance, sigma * sigma, 0.05 * sigma * sigma);
}

TEST(SmoothGaussian, KeepsARampAwayFromTheEnds) {
  std::vector<float> ramp(60);
  for (int i = 0; i < 60; ++i) ramp[i] = 0.5f * i;
  const std::vector<float> out = smooth_gaussian(ramp, 2.0);
  for (int i = 6; i < 54; ++i) EXPECT_NEAR(out[i], ramp[i], 1e-4f) << i;
  // At the ends the repeated end samples pull the ramp towards them.
  EXPECT_GT(out[0], ramp[0]);
  EXPECT_LT(out[59], ramp[59]);
}

TEST(SmoothGaussian, HugeSigmaAveragesWithoutOverflow) {
  const std::vector<float> signal = {0, 1, 2, 3, 4};
  // The kernel is cut at the signal's length and flat at such a sigma: each output is the mean of the 11 samples
  // around it, the end samples repeated.
  const std::vector<float> out = smooth_gaussian(signal, 1e12);
  ASSERT_EQ(out.size(), signal.size());
  EXPECT_NEAR(out[0], 14.0f / 11.0f, 1e-5f);  // 0 x6, 1, 2, 3, 4 x2
  EXPECT_NEAR(out[2], 22.0f / 11.0f, 1e-5f);  // 0 x4, 1, 2, 3, 4 x4
  EXPECT_NEAR(out[4], 30.0f / 11.0f, 1e-5f);  // 0 x2, 1, 2, 3, 4 x6
}

TEST(SmoothGaussianChannels, SmoothsEachChannelOnItsOwn) {
  std::vector<float> xyz;
  std::vector<float> x, y, z;
  for (int i = 0; i < 30; ++i) {
    x.push_back(std::sin(0.7f * i));
    y.push_back(i % 3 == 0 ? 1.0f : 0.0f);
    z.push_back(0.1f * i * i);
    xyz.insert(xyz.end(), {x.back(), y.back(), z.back()});
  }
  const std::vector<float> out = smooth_gaussian_channels(xyz, 3, 1.5);
  const std::vector<float> sx = smooth_gaussian(x, 1.5), sy = smooth_gaussian(y, 1.5), sz = smooth_gaussian(z, 1.5);
  ASSERT_EQ(out.size(), xyz.size());
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(out[3 * i], sx[i]);
    EXPECT_EQ(out[3 * i + 1], sy[i]);
    EXPECT_EQ(out[3 * i + 2], sz[i]);
  }
  // The box version (the segmenter's pose low-pass) likewise, channel by channel.
  const std::vector<float> boxed = smooth_gaussian_box_channels(xyz, 3, 2.5);
  const std::vector<float> bx = smooth_gaussian_box(x, 2.5), by = smooth_gaussian_box(y, 2.5),
                           bz = smooth_gaussian_box(z, 2.5);
  ASSERT_EQ(boxed.size(), xyz.size());
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(boxed[3 * i], bx[i]);
    EXPECT_EQ(boxed[3 * i + 1], by[i]);
    EXPECT_EQ(boxed[3 * i + 2], bz[i]);
  }
  EXPECT_NE(boxed, out);
}

// The segmenter's linear-time approximation (three boxes).
TEST(SmoothGaussianBox, KeepsTheSumAndSpreadsAsAGaussian) {
  std::vector<float> impulse(201, 0.0f);
  impulse[100] = 1.0f;
  const std::vector<float> smoothed = smooth_gaussian_box(impulse, 6.0);
  EXPECT_NEAR(std::accumulate(smoothed.begin(), smoothed.end(), 0.0), 1.0, 1e-5);
  double variance = 0.0;
  for (int i = 0; i < 201; ++i) variance += smoothed[i] * (i - 100.0) * (i - 100.0);
  EXPECT_NEAR(std::sqrt(variance), 6.0, 0.5);
  EXPECT_EQ(smooth_gaussian_box(impulse, 0.0), impulse);
  const std::vector<float> flat(50, 2.0f);
  for (float v : smooth_gaussian_box(flat, 4.0)) EXPECT_NEAR(v, 2.0f, 1e-6);
}

}  // namespace
}  // namespace mw

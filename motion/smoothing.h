// Gaussian smoothing of sampled signals: with a sampled kernel, for the score generator's key poses and turns
// (laban/), and as three box filters in linear time, for the segmenter's energy (segment/), whose cost must not grow
// with the width over hours of capture.
#pragma once

#include <span>
#include <vector>

namespace mw {

// Gaussian smoothing with a sampled kernel of radius ceil(3 sigma) (at most the signal's length), the signal's end
// samples repeated beyond its ends; sigma in samples (frames). A sigma of 0 or less leaves the signal as it is.
std::vector<float> smooth_gaussian(std::span<const float> signal, double sigma_frames);

// Gaussian smoothing of standard deviation sigma_frames approximated by three box filters (linear time whatever the
// width); the ends are extended by their value. A sigma that rounds to a box of one sample leaves the signal as it is.
std::vector<float> smooth_gaussian_box(const std::vector<float>& values, double sigma_frames);

// The same on each of the `channels` interleaved channels of [samples x channels] (x, y, z of a trajectory, the
// features of a frame): with the sampled kernel, and with the three boxes.
std::vector<float> smooth_gaussian_channels(std::span<const float> samples, int channels, double sigma_frames);
std::vector<float> smooth_gaussian_box_channels(std::span<const float> samples, int channels, double sigma_frames);

}  // namespace mw

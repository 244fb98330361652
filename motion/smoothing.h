// Gaussian smoothing of sampled signals with a sampled kernel, for the score generator's key poses and turns
// (laban/). The segmenter's energy uses segment's linear-time three-box approximation (smooth_gaussian_box), whose
// cost does not grow with the width over hours of capture.
#pragma once

#include <span>
#include <vector>

namespace mw {

// Gaussian smoothing with a sampled kernel of radius ceil(3 sigma) (at most the signal's length), the signal's end
// samples repeated beyond its ends; sigma in samples (frames). A sigma of 0 or less leaves the signal as it is.
std::vector<float> smooth_gaussian(std::span<const float> signal, double sigma_frames);

// The same on each of the `channels` interleaved channels of [samples x channels] (x, y, z of a trajectory).
std::vector<float> smooth_gaussian_channels(std::span<const float> samples, int channels, double sigma_frames);

}  // namespace mw

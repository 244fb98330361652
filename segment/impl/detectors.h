// The two detectors behind segment_signals (internal to segment/). Each returns one cut cost per frame for
// choose_boundaries: negative at the candidates it found, positive elsewhere (paid only for a forced cut).
#pragma once

#include <vector>

#include "segment/features.h"
#include "segment/segment.h"

namespace mw::impl {

// Forced-cut costs from the smoothed energy curve: 1 at the quietest frame up to 2 at the most active, so a cut
// the maximum length forces falls where the body moves least.
std::vector<float> forced_cut_costs(const std::vector<float>& smoothed_energy);

// Fills `curve` with the smoothed energy and returns the cut costs.
std::vector<float> energy_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                    std::vector<float>& curve);

// Fills `curve` with H / D at the tested frames and returns the cut costs.
std::vector<float> ppca_cut_costs(const BodySignals& signals, const SegmentOptions& options, std::vector<float>& curve);

// Frames from seconds, at least `at_least`.
int frames_from_seconds(double seconds, double frame_rate, int at_least);

}  // namespace mw::impl

// The two detectors behind segment_signals (internal to segment/). Each returns one cut cost per frame for
// choose_boundaries: negative at the candidates it found, positive elsewhere (paid only for a forced cut).
#pragma once

#include <functional>
#include <optional>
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

// Fills `curve` with the smoothed energy and returns the cut costs: the optimal partition's cuts as candidates.
std::vector<float> partition_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                       std::vector<float>& curve);

// The partition method's search, apart from its features (tests compare it with and without pruning).
// Running sums of a [frames x dims] signal and of its squares at grid points 0, step, 2 step, ..., then frames.
struct GridSums {
  std::vector<int> grid;
  int dims = 0;
  std::vector<double> sum;          // [points x dims]: sum over frames [0, grid[k])
  std::vector<double> sum_squares;  // the same of the squares
};
// `row(f, x)` writes frame f's dims values to x.
GridSums grid_sums(int frames, int dims, int step, const std::function<void(int, double*)>& row);

struct PartitionCost {
  std::vector<double> weights;   // per dim
  double floor_variance = 1e-4;  // added to every variance
  double penalty = 100.0;
  double frame_rate = 30.0;
};
// A unit's cost from the sums of x and x^2 at its ends: 0.5 x seconds x sum over dims of w log(variance + floor).
// Concave in the variance, so cutting a unit never raises the total (what PELT's pruning needs).
double gaussian_unit_cost(const double* sum_begin, const double* sum_end, const double* squares_begin,
                          const double* squares_end, int frames, const PartitionCost& cost);

// The grid points that cut [0, frames) into units within the lengths at the least total cost: each unit's
// gaussian_unit_cost plus the penalty. `prune`: PELT (the same answer, faster). Empty when one unit is best;
// nullopt when no cutting into units of whole grid steps fits the lengths.
std::optional<std::vector<int>> optimal_partition(const GridSums& sums, const PartitionCost& cost,
                                                  UnitLengthFrames lengths, bool prune);

// Each cut moved, at frame resolution within reach_frames of where it is (its two units staying within the
// lengths), to the earliest frame at which the cost of its two units is within `tolerance` of their least. The
// unit after a cut is taken to the next cut where it stands before its own placement.
std::vector<int> place_cuts(const std::vector<int>& cuts, int frames, const std::function<void(int, double*)>& row,
                            const PartitionCost& cost, UnitLengthFrames lengths, int reach_frames, double tolerance);

// The most frames any length or window counts: about 26 days at 120 fps, far below int's limit.
inline constexpr int kFrameLimit = 1 << 28;

// Frames from seconds, at least `at_least`, at most kFrameLimit.
int frames_from_seconds(double seconds, double frame_rate, int at_least);

}  // namespace mw::impl

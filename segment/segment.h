// Cutting a take into unit motions. Three methods, all linear in the number of frames:
//   energy: the fine level (steps, gestures): boundaries at the minima of a smoothed kinetic-energy curve.
//   ppca:   the behaviour level, after Barbic et al. 2004, "Segmenting Motion Capture Data into Distinct
//           Behaviors" (section 3.2): a probabilistic PCA model of the frames since the last cut, a cut where the
//           following frames stop fitting it (a peak of their Mahalanobis distance).
//   partition: the behaviour level, as a whole: the cuts that make the take's likeliest piecewise-Gaussian model
//           of pose, travel, turning and energy, one penalty per unit (optimal partitioning with PELT pruning,
//           Killick, Fearnhead and Eckley 2012; the Gaussian cost of Truong, Oudre and Vayatis 2020, section 4.1.1).
// All keep every unit between the minimum and the maximum length. docs/segmentation.md explains the parameters.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"
#include "motion/smoothing.h"
#include "segment/features.h"

namespace mw {

enum class SegmentMethod { Energy, Ppca, Partition };

std::string_view segment_method_name(SegmentMethod method);  // "energy", "ppca", "partition"
std::optional<SegmentMethod> parse_segment_method(std::string_view name);
// Every method's name, in the order of the enum (what a command offers as --method).
std::vector<std::string> segment_method_names();

struct EnergyOptions {
  double smoothing_s = 0.1;  // standard deviation of the Gaussian that smooths the energy curve
  double window_s = 0.6;     // how far on each side of a minimum its surrounding peaks are looked for
  double min_depth = 0.4;    // a minimum counts when it lies this fraction below the lower of its two peaks
  // Peaks below this mean squared speed, (heights / s)^2, are stillness (capture noise), not movement.
  double activity_floor = 0.01;
};

struct PpcaOptions {
  double window_s = 1.25;       // T: the first model's frames and the following frames tested (150 at 120 fps)
  double step_s = 1.0 / 12.0;   // delta: the model grows by this much per test (10 frames at 120 fps)
  double variance_kept = 0.95;  // tau: r principal components keep this fraction of the first model's variance
  double threshold = 2.0;       // R: the rise of H / D from its valley to a peak that makes a cut
  // Where on that rise the cut goes: 1 at the peak (Barbic's rule), 0.5 halfway up from the valley.
  double rise_fraction = 0.75;
  // Lower bound on every variance of the model, as a standard deviation in heights: a direction the model has
  // (almost) not seen counts this much spread, so a few millimetres of novelty do not look like a new behaviour.
  double noise_floor = 0.02;
  // When > 0, the cut goes where the means of this many seconds before and after it differ most, within the rise
  // of H (a change-point localisation), rather than at rise_fraction of the rise.
  double localise_s = 0.0;
};

struct PartitionOptions {
  // What one more unit costs, in nats x seconds of the Gaussian cost: a cut is made where it makes the motion on
  // both sides that much more likely (each side under its own Gaussian) than one Gaussian over both.
  double penalty = 170.0;
  double step_s = 0.1;  // cuts are looked for on this grid
  // Added, squared, to every feature's variance (heights, heights / s or rad / s): a still stretch does not become
  // infinitely likely, so a few millimetres of novelty do not look like a new behaviour.
  double noise_floor = 0.009;
  // The pose features are low-passed by a Gaussian of this standard deviation: what a behaviour holds (where the
  // hands are), not the phase of its cycles.
  double pose_smoothing_s = 0.36;
  // Weights of the pose features by body part, against the root height's 1: head and shoulders; elbows and
  // wrists; knees, ankles and toes.
  double trunk_weight = 0.5;
  double arm_weight = 3.0;
  double leg_weight = 0.8;
  // The root's travel sideways and forwards in the heading frame, measured over this window, and its weight.
  double travel_window_s = 0.8;
  double travel_weight = 3.0;
  // The heading's turning rate over this window, and its weight.
  double turn_window_s = 0.5;
  double turn_weight = 2.0;
  // The root's horizontal speed over this window, and its weight.
  double speed_window_s = 0.2;
  double speed_weight = 3.5;
  // The weight of the square root of the smoothed energy.
  double energy_weight = 1.0;
  // Each cut is then placed, within this reach of where the grid put it, at the earliest frame whose cost (of its
  // two units) is within placement_tolerance (nats x seconds) of the least: where the model finds a pause equally
  // likely on either side, the new behaviour starts where the old one ends. A reach of 0 leaves the grid's cuts.
  double placement_reach_s = 0.5;
  double placement_tolerance = 2.0;
};

// partition's options by name, in the order a clip records them (to_json); the one list of them.
struct PartitionField {
  const char* name;
  double PartitionOptions::*member;
};
std::span<const PartitionField> partition_fields();

struct SegmentOptions {
  SegmentMethod method = SegmentMethod::Energy;
  // No unit is shorter (unless the whole take is) nor longer; in frames the minimum is rounded up and the maximum
  // down. max_length_s is at least twice min_length_s (only when that leaves less than a frame of slack does the
  // maximum give way, by a frame).
  double min_length_s = 0.4;
  double max_length_s = 4.0;
  EnergyOptions energy;
  PpcaOptions ppca;
  PartitionOptions partition;
};

// The unit length rule in frames, the one place it is computed: the minimum rounded up and the maximum down, so that
// every unit is within both in seconds; only when that leaves less than the slack choose_boundaries needs
// (max >= 2 min - 1) does the maximum give way, by a frame.
struct UnitLengthFrames {
  int min_frames = 1;
  int max_frames = 1;
};
UnitLengthFrames unit_length_frames(const SegmentOptions& options, double frame_rate);

// The defaults of a method: energy 0.4..4 s (steps and gestures), ppca 2..60 s and partition 1.5..20 s
// (behaviours).
SegmentOptions default_segment_options(SegmentMethod method);

// The unit length rule: min_length_s > 0 and max_length_s at least twice it, so that every take can be cut into
// units within both. The message names the field and the constraint.
Status check_segment_lengths(const SegmentOptions& options);

// Every field within its range (the lengths by check_segment_lengths); the message names the field and the
// constraint.
Status check_segment_options(const SegmentOptions& options);

// The options as one JSON object, every field of the method in use (what a clip records of how it was made).
std::string to_json(const SegmentOptions& options);

struct SegmentUnit {
  int begin_frame = 0;
  int end_frame = 0;  // exclusive
};

struct Segmentation {
  // Interior boundaries, ascending: a unit starts at each one. Frame 0 and frame_count are not listed.
  std::vector<int> boundaries;
  // The curve the method read, one value per frame: the smoothed energy for energy and partition; for ppca H(K) / D
  // at the frame where each test's window ahead starts (0 where no test was made).
  std::vector<float> curve;

  std::vector<SegmentUnit> units(int frame_count) const;
};

Result<Segmentation> segment_signals(const BodySignals& signals, const SegmentOptions& options);
Result<Segmentation> segment_motion(const Skeleton& skeleton, const Motion& motion, const SegmentOptions& options);

// Chooses boundaries so that every unit is within [min_frames, max_frames] (max_frames >= 2 * min_frames - 1),
// minimising the sum of cut_cost over the chosen frames: a frame with a negative cost is a candidate worth
// cutting at, positive costs are paid only where the maximum length forces a cut. cut_cost has one value per
// frame (index 0 is never a boundary). A take shorter than min_frames stays one unit. Linear time: a dynamic
// programme over frames with a sliding-window minimum.
std::vector<int> choose_boundaries(const std::vector<float>& cut_cost, int min_frames, int max_frames);

}  // namespace mw

// Solving the standard skeleton from markers: one calibration of bone lengths and marker offsets over chosen
// frames, then inverse kinematics frame by frame, both Ceres least-squares problems (a robust loss for mislabelled
// markers, soft joint limits, temporal smoothness). Ceres stays inside markers/marker_solve.cpp.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "markers/marker_set.h"
#include "motion/marker_capture.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

struct MarkerSolveOptions {
  int calibration_frames = 24;      // frames spread over the take, those with the most markers present
  int max_iterations = 25;          // per frame of inverse kinematics
  double robust_scale_m = 0.03;     // Cauchy loss scale: a marker this far off weighs half
  double smoothness = 0.02;         // weight of the frame-to-frame change of each rotation (per radian)
  double joint_limit_weight = 1.0;  // weight of a rotation beyond its soft limit (per radian)
  // The markers are low-pass filtered before solving (a second-order Butterworth run forward and backward, so no
  // lag, over each run of samples without a gap) at this cutoff; 0, or a cutoff at or above 0.45 x the frame rate,
  // leaves them as measured. The stored tracks are never changed.
  double filter_hz = 10.0;
  int threads = 0;  // 0: the machine's cores
};

struct MarkerResidualStats {
  std::string marker;
  int frames = 0;  // frames with a sample (measured or filled)
  double rms_mm = 0.0;
  double max_mm = 0.0;
};

struct BoneLength {
  std::string joint;  // the joint at the bone's end ("LeftLeg": the thigh)
  double length_m = 0.0;
};

struct MarkerSolveReport {
  std::string marker_set;
  std::vector<MarkerResidualStats> markers;  // the set's markers found in the capture
  std::vector<int> worst_marker;             // [frames]: index into `markers`, -1 where no marker was present
  std::vector<float> worst_mm;               // [frames]
  std::vector<int> unconverged_frames;
  std::vector<BoneLength> bone_lengths;
  std::vector<int> calibration_frames;
  // The threads solve spans of the take each from scratch at its start; the frames after a start solved again
  // from the span before, until the two agree (markers/marker_solve.cpp, stitch).
  int stitched_frames = 0;
  double rms_mm = 0.0;  // over every sample of every marker
  double seconds = 0.0;
  int threads = 1;
};

struct SolvedMotion {
  Skeleton skeleton;  // the standard skeleton's joints with the calibrated offsets
  Motion motion;
  MarkerSolveReport report;
};

using SolveProgress = std::function<void(int frames_done, int frame_count)>;

// Solves `capture` (gaps filled or not: missing samples are left out of each frame's problem) with the set's
// markers as `match` found them. Invalid when too few markers match to carry the pelvis and the limbs.
Result<SolvedMotion> solve_markers(const MarkerCapture& capture, const MarkerSetMatch& match,
                                   const MarkerSolveOptions& options = {}, const SolveProgress& progress = {});

// Virtual markers: where each of the set's markers is on `skeleton` (the standard skeleton's joints, any offsets)
// moving as `motion`, every sample Measured. For tests and benchmarks with a known answer.
MarkerCapture place_markers(const Skeleton& skeleton, const Motion& motion, const MarkerSet& set);

}  // namespace mw

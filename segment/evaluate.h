// Boundary evaluation against labelled sessions: precision, recall and F1 of detected boundaries, each label
// boundary matched at most once, inside its tolerance band.
//
// Labels are a CSV file with a header, one row per labelled segment, as data/amc/cmu86/86_01.segments.csv:
//   trial,segment,label,start_frame,end_frame,end_window_lo,end_window_hi
// A file may hold several trials (takes): each trial's rows together, its frames counted from 1 again
// (docs/segmentation.md, "Labels"). Frames are 1-based and inclusive. Each segment's end_frame is a boundary except the
// last segment's, which is the end of the take. end_window_lo/end_window_hi, when given, are the band in which a
// detected boundary is a hit; otherwise the tolerance applies. A detected boundary is the 0-based first frame of a
// unit, which is the 1-based last frame of the unit before it: it is compared with end_frame and the band as it stands.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

struct LabelledBoundary {
  int frame = 0;  // the segment's end_frame (1-based last frame) = the 0-based first frame of the next one
  std::optional<int> window_lo;  // the band from the file, inclusive, when given
  std::optional<int> window_hi;
  std::string label;  // the label of the segment that ends here
  int line = 0;       // in the file
};

struct BoundaryLabels {
  std::string source;                        // the file's name, for messages
  std::string trial;                         // the trial column's value ("" when the file has none)
  int line = 0;                              // the line of the trial's first row
  int frame_count = 0;                       // the last segment's end_frame: the take's length
  std::vector<LabelledBoundary> boundaries;  // ascending; the take's end is not one
};

// Parses the CSV text; errors name source:line:column. Columns are found by name (trial, segment, label and
// start_frame are optional; end_frame is required). Within a trial rows must be in order and contiguous when
// start_frame is given; a trial's rows must be together. One entry per trial, in the file's order.
Result<std::vector<BoundaryLabels>> parse_trial_labels(std::string_view text, std::string_view source);
Result<std::vector<BoundaryLabels>> read_trial_labels(const std::filesystem::path& path);

// As parse_trial_labels, for a file of one trial (a second trial is an error).
Result<BoundaryLabels> parse_boundary_labels(std::string_view text, std::string_view source);
Result<BoundaryLabels> read_boundary_labels(const std::filesystem::path& path);

struct BoundaryMatch {
  int label_frame = 0;
  int band_lo = 0;  // the band used: the file's, or label_frame +- the tolerance in frames
  int band_hi = 0;
  std::optional<int> detected_frame;  // the detected boundary matched to it
};

// Detections, label boundaries and hits, and the scores made from them: of one trial (BoundaryEvaluation) or of
// several (EvaluationTotals). With nothing detected precision is 1 (no false boundary); with nothing labelled
// recall is 1; F1 is 0 when precision + recall is 0.
struct BoundaryCounts {
  int detected = 0;
  int labelled = 0;
  int hits = 0;
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
};

struct BoundaryEvaluation : BoundaryCounts {
  std::vector<BoundaryMatch> matches;  // one per label boundary, in order
  std::vector<int> false_positives;    // detected boundaries matched to no label
};

// Detected boundaries (a frame given twice counts once) are interior frames of a take of `frame_count` frames at
// `frame_rate`. Fails when the labels are for another frame count, or when the tolerance is negative. The matching is a
// maximum one (each label and each detection used at most once): bands taken by their upper end, each given the
// earliest free detection inside it.
Result<BoundaryEvaluation> evaluate_boundaries(const std::vector<int>& detected, const BoundaryLabels& labels,
                                               int frame_count, double frame_rate, double tolerance_s);

// Several trials counted together: detections, label boundaries and hits summed over the trials, precision,
// recall and F1 from the sums (micro-averaged), with the same rules for empty sides as one trial.
struct EvaluationTotals : BoundaryCounts {
  int trials = 0;
};
EvaluationTotals total_evaluations(const std::vector<BoundaryEvaluation>& evaluations);

}  // namespace mw

// Evaluating a segmentation method against labelled takes of the library: what `motionwave segment evaluate`
// does. A labels file may hold several trials (segment/evaluate.h); each trial is the take whose file name, without
// its extension, is the trial's name ("86_01" for 86_01.amc).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/library.h"
#include "motion/result.h"
#include "segment/evaluate.h"
#include "segment/segment.h"

namespace mw::workflow {

struct TrialResult {
  std::string trial;
  int64_t take_id = 0;
  std::string source_name;  // the take's file name
  double frame_rate = 0.0;
  std::vector<int> boundaries;  // detected
  BoundaryEvaluation evaluation;
};

struct SegmentationReport {
  std::vector<TrialResult> trials;   // in the labels file's order
  EvaluationTotals totals;           // over every trial evaluated
  std::vector<std::string> missing;  // trials no take of the library is named after, in the file's order
};

// The take a trial names: the one whose file stem is the trial; fails naming the trial when there is none
// (ErrorKind::NotFound) or more than one.
Result<TakeRecord> find_trial_take(const Library& library, const std::string& trial);

// Segments and evaluates. With `take_id`, only that take: the trial of its name, or the file's only trial
// whatever its name. Without, every trial of the file, each with the take of its name; a trial whose take the
// library lacks is listed in `missing` and the others are evaluated (a labels file may cover sessions not yet
// imported). Fails (naming the trial and the take) when a trial names more than one take, labels are for another
// frame count or a take cannot be segmented.
Result<SegmentationReport> evaluate_segmentation(const Library& library, const std::vector<BoundaryLabels>& trials,
                                                 const SegmentOptions& options, double tolerance_s,
                                                 std::optional<int64_t> take_id = std::nullopt);

}  // namespace mw::workflow

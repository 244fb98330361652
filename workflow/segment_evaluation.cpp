#include "workflow/segment_evaluation.h"

#include <filesystem>

namespace mw::workflow {
namespace {

std::string stem_of(const std::string& source_name) { return std::filesystem::path(source_name).stem().string(); }

Result<TrialResult> evaluate_trial(const Library& library, const TakeRecord& take, const BoundaryLabels& labels,
                                   const SegmentOptions& options, double tolerance_s) {
  const std::string where = "take " + std::to_string(take.id) + " (" + take.source_name + ")";
  if (labels.frame_count != take.frame_count) {
    return Error{labels.source + ": the labels" + (labels.trial.empty() ? "" : " of trial '" + labels.trial + "'") +
                 " are for a take of " + std::to_string(labels.frame_count) + " frames, " + where + " has " +
                 std::to_string(take.frame_count)};
  }
  auto parsed = library.load_motion(take.id);
  if (!parsed) return parsed.error();
  auto segmentation = segment_motion(parsed->skeleton, parsed->motion, options);
  if (!segmentation) return Error{where + ": " + segmentation.error().message};
  auto evaluation =
      evaluate_boundaries(segmentation->boundaries, labels, take.frame_count, take.frame_rate, tolerance_s);
  if (!evaluation) return evaluation.error();
  return TrialResult{labels.trial,          take.id, take.source_name, take.frame_rate, segmentation->boundaries,
                     std::move(*evaluation)};
}

}  // namespace

Result<TakeRecord> find_trial_take(const Library& library, const std::string& trial) {
  auto takes = library.list_takes();
  if (!takes) return takes.error();
  std::optional<TakeRecord> found;
  for (const TakeRecord& take : *takes) {
    if (stem_of(take.source_name) != trial) continue;
    if (found) {
      return Error{"trial '" + trial + "' names more than one take (" + std::to_string(found->id) + " and " +
                   std::to_string(take.id) + ")"};
    }
    found = take;
  }
  if (!found)
    return Error{"no take named '" + trial + "' (a file " + trial + ".*) for that trial", ErrorKind::NotFound};
  return *found;
}

Result<SegmentationReport> evaluate_segmentation(const Library& library, const std::vector<BoundaryLabels>& trials,
                                                 const SegmentOptions& options, double tolerance_s,
                                                 std::optional<int64_t> take_id) {
  SegmentationReport report;
  if (take_id) {
    auto take = library.get_take(*take_id);
    if (!take) return take.error();
    if (trials.empty()) {
      return Error{"no trials to evaluate take " + std::to_string(*take_id) + " against", ErrorKind::Invalid};
    }
    const BoundaryLabels* chosen = trials.size() == 1 ? &trials.front() : nullptr;
    for (const BoundaryLabels& labels : trials) {
      if (labels.trial == stem_of(take->source_name)) chosen = &labels;
    }
    if (!chosen) {
      return Error{trials.front().source + ": no trial named '" + stem_of(take->source_name) + "' for take " +
                   std::to_string(*take_id)};
    }
    auto result = evaluate_trial(library, *take, *chosen, options, tolerance_s);
    if (!result) return result.error();
    report.trials.push_back(std::move(*result));
  } else {
    for (const BoundaryLabels& labels : trials) {
      auto take = find_trial_take(library, labels.trial);
      if (!take && take.error().kind == ErrorKind::NotFound) {
        report.missing.push_back(labels.trial);  // the caller says so after the others' figures
        continue;
      }
      if (!take) return Error{labels.source + ": " + take.error().message};
      auto result = evaluate_trial(library, *take, labels, options, tolerance_s);
      if (!result) return result.error();
      report.trials.push_back(std::move(*result));
    }
  }
  std::vector<BoundaryEvaluation> evaluations;
  for (const TrialResult& trial : report.trials) evaluations.push_back(trial.evaluation);
  report.totals = total_evaluations(evaluations);
  return report;
}

}  // namespace mw::workflow

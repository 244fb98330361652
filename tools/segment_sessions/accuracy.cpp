#include "tools/segment_sessions/accuracy.h"

namespace mw::sessions {

Result<EvaluationTotals> evaluate_takes(const std::vector<LabelledTake>& takes, const SegmentOptions& options,
                                        std::vector<BoundaryEvaluation>* per_trial) {
  std::vector<BoundaryEvaluation> evaluations;
  for (const LabelledTake& take : takes) {
    auto segmentation = segment_signals(take.signals, options);
    if (!segmentation) return Error{take.name + ": " + segmentation.error().message};
    auto evaluation = evaluate_boundaries(segmentation->boundaries, take.labels, take.signals.frame_count,
                                          take.signals.frame_rate, 0.4);
    if (!evaluation) return Error{take.name + ": " + evaluation.error().message};
    evaluations.push_back(std::move(*evaluation));
  }
  const EvaluationTotals totals = total_evaluations(evaluations);
  if (per_trial) *per_trial = std::move(evaluations);
  return totals;
}

#define MW_PARAMETER(label, field)                                                                           \
  SegmentParameter {                                                                                         \
    label, [](const SegmentOptions& o) { return o.field; }, [](SegmentOptions& o, double v) { o.field = v; } \
  }

std::vector<SegmentParameter> method_parameters(SegmentMethod method) {
  std::vector<SegmentParameter> out = {MW_PARAMETER("min_length_s", min_length_s),
                                       MW_PARAMETER("max_length_s", max_length_s),
                                       MW_PARAMETER("smoothing_s", energy.smoothing_s)};
  if (method == SegmentMethod::Energy) {
    out.push_back(MW_PARAMETER("window_s", energy.window_s));
    out.push_back(MW_PARAMETER("min_depth", energy.min_depth));
    out.push_back(MW_PARAMETER("activity_floor", energy.activity_floor));
  } else if (method == SegmentMethod::Partition) {
    for (const PartitionField& field : partition_fields()) {
      const auto member = field.member;
      out.push_back({field.name, [member](const SegmentOptions& o) { return o.partition.*member; },
                     [member](SegmentOptions& o, double v) { o.partition.*member = v; }});
    }
  } else {
    out.push_back(MW_PARAMETER("window_s", ppca.window_s));
    out.push_back(MW_PARAMETER("step_s", ppca.step_s));
    out.push_back(MW_PARAMETER("variance_kept", ppca.variance_kept));
    out.push_back(MW_PARAMETER("threshold", ppca.threshold));
    out.push_back(MW_PARAMETER("rise_fraction", ppca.rise_fraction));
    out.push_back(MW_PARAMETER("noise_floor", ppca.noise_floor));
    out.push_back(MW_PARAMETER("localise_s", ppca.localise_s));
  }
  return out;
}

#undef MW_PARAMETER

}  // namespace mw::sessions

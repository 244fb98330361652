// Precision, recall and F1 of a segmentation method over a set of labelled takes, and how they move when each
// parameter moves by a fraction (the sensitivity table of docs/segmentation.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "motion/result.h"
#include "segment/evaluate.h"
#include "segment/features.h"
#include "segment/segment.h"

namespace mw::sessions {

struct LabelledTake {
  std::string name;
  BodySignals signals;
  BoundaryLabels labels;
};

// F1 over the takes (micro-averaged, segment/evaluate.h); per_trial, when given, receives each take's result.
Result<EvaluationTotals> evaluate_takes(const std::vector<LabelledTake>& takes, const SegmentOptions& options,
                                        std::vector<BoundaryEvaluation>* per_trial = nullptr);

// A parameter of the options by name: its value, and the options with it changed.
struct SegmentParameter {
  std::string name;
  std::function<double(const SegmentOptions&)> get;
  std::function<void(SegmentOptions&, double)> set;
};
// Every parameter the method reads (the lengths included).
std::vector<SegmentParameter> method_parameters(SegmentMethod method);

}  // namespace mw::sessions

// `motionwave segment evaluate take ID --labels FILE.csv` and `motionwave segment evaluate trials --labels FILE.csv`:
// precision, recall and F1 of a method's boundaries against labels, per trial and over all (workflow/
// segment_evaluation.h does the work).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/segment_method_options.h"
#include "workflow/segment_evaluation.h"

namespace mw::cli {
namespace {

struct EvaluateOptionsCli : MethodOptions {
  std::string labels;
  double tolerance_s = 0.5;
};

std::string fixed3(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  return buffer;
}

nlohmann::ordered_json trial_json(const workflow::TrialResult& trial) {
  const BoundaryEvaluation& e = trial.evaluation;
  nlohmann::ordered_json matches = nlohmann::ordered_json::array();
  for (const BoundaryMatch& match : e.matches) {
    matches.push_back({{"label_frame", match.label_frame},
                       {"band", {match.band_lo, match.band_hi}},
                       {"detected_frame", match.detected_frame ? nlohmann::ordered_json(*match.detected_frame)
                                                               : nlohmann::ordered_json(nullptr)}});
  }
  return {{"trial", trial.trial},
          {"take", trial.take_id},
          {"source_name", trial.source_name},
          {"detected", e.detected},
          {"labelled", e.labelled},
          {"hits", e.hits},
          {"precision", e.precision},
          {"recall", e.recall},
          {"f1", e.f1},
          {"boundaries", boundaries_json(trial.boundaries, trial.frame_rate)},
          {"matches", matches},
          {"false_positives", e.false_positives}};
}

void print_json_report(const Context& context, const EvaluateOptionsCli& options, const SegmentOptions& segment,
                       const workflow::SegmentationReport& report, bool one_take) {
  const nlohmann::ordered_json parameters = nlohmann::ordered_json::parse(to_json(segment));
  const EvaluationTotals& t = report.totals;
  nlohmann::ordered_json document;
  if (one_take) {
    // One take: its figures at the top level, as before trials were added.
    document = trial_json(report.trials.front());
  } else {
    nlohmann::ordered_json trials = nlohmann::ordered_json::array();
    for (const workflow::TrialResult& trial : report.trials) trials.push_back(trial_json(trial));
    document = {{"trials", trials},
                {"missing", report.missing},
                {"overall",
                 {{"trials", t.trials},
                  {"detected", t.detected},
                  {"labelled", t.labelled},
                  {"hits", t.hits},
                  {"precision", t.precision},
                  {"recall", t.recall},
                  {"f1", t.f1}}}};
  }
  document["method"] = std::string(segment_method_name(segment.method));
  document["labels"] = options.labels;
  document["tolerance_s"] = options.tolerance_s;
  document["parameters"] = parameters;
  context.print_json(document);
}

void print_trial(std::ostream& out, const workflow::TrialResult& trial, bool details) {
  const BoundaryEvaluation& e = trial.evaluation;
  out << "take " << trial.take_id << " (" << trial.source_name << ")"
      << (trial.trial.empty() ? "" : ", trial " + trial.trial) << ": " << e.detected << " detected, " << e.labelled
      << " labelled, " << e.hits << " hits; precision " << fixed3(e.precision) << "  recall " << fixed3(e.recall)
      << "  F1 " << fixed3(e.f1) << '\n';
  if (!details) return;
  for (const BoundaryMatch& match : e.matches) {
    out << "  label " << match.label_frame << " (band " << match.band_lo << "-" << match.band_hi
        << "): " << (match.detected_frame ? "hit at " + std::to_string(*match.detected_frame) : std::string("missed"))
        << '\n';
  }
  for (int frame : e.false_positives) out << "  false boundary at " << frame << '\n';
}

// One line for the trials not evaluated, said after the others' figures: "L.csv: no take named 'a', 'b' (a file of
// that name, any extension): 2 of 5 trials not evaluated; the figures are the other 3's".
std::string missing_line(const std::string& labels, const workflow::SegmentationReport& report) {
  std::string names;
  for (const std::string& trial : report.missing) names += (names.empty() ? "'" : ", '") + trial + "'";
  const size_t all = report.missing.size() + report.trials.size();
  return labels + ": no take named " + names +
         " (a file of that name, any extension): " + std::to_string(report.missing.size()) + " of " +
         std::to_string(all) + " trials not evaluated; the figures " + "are the other " +
         std::to_string(report.trials.size()) + "'s";
}

int run_evaluate(const Context& context, const EvaluateOptionsCli& options) {
  const bool one_take = options.kind == "take";
  std::optional<int64_t> take_id;
  std::optional<SegmentOptions> segment_options;
  if (one_take) {
    auto parsed = parse_method_options(context, options, "segment evaluate");
    if (!parsed) return kExitUsage;
    take_id = parsed->first;
    segment_options = parsed->second;
  } else {
    if (!options.id.empty()) {
      context.error("segment evaluate trials: takes no id (each trial names its take)");
      return kExitUsage;
    }
    segment_options = parse_segment_options(context, options, "segment evaluate");
    if (!segment_options) return kExitUsage;
  }
  if (!(options.tolerance_s >= 0)) {
    context.error("segment evaluate: --tolerance must be 0 seconds or more");
    return kExitUsage;
  }
  auto trials = read_trial_labels(options.labels);
  if (!trials) {
    context.error(trials.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto report = workflow::evaluate_segmentation(*library, *trials, *segment_options, options.tolerance_s, take_id);
  if (!report) {
    context.error(report.error().message);
    return kExitFailure;
  }
  // Figures for the trials there are, then one line for those the library lacks, exit 1.
  const int status = report->missing.empty() ? kExitOk : kExitFailure;
  if (context.json) {
    print_json_report(context, options, *segment_options, *report, one_take);
    if (!report->missing.empty()) context.error(missing_line(options.labels, *report));
    return status;
  }
  std::ostream& out = *context.out;
  out << segment_method_name(segment_options->method) << " against " << options.labels
      << " (the labels' bands where given, else +-" << fixed3(options.tolerance_s) << " s)\n";
  for (const workflow::TrialResult& trial : report->trials) print_trial(out, trial, one_take);
  const EvaluationTotals& t = report->totals;
  out << "overall (" << t.trials << " trial" << (t.trials == 1 ? "" : "s") << "): " << t.detected << " detected, "
      << t.labelled << " labelled, " << t.hits << " hits; precision " << fixed3(t.precision) << "  recall "
      << fixed3(t.recall) << "  F1 " << fixed3(t.f1) << '\n';
  if (!report->missing.empty()) context.error(missing_line(options.labels, *report));
  return status;
}

}  // namespace

void add_segment_evaluate_command(CLI::App* segment, Context& context, Commands& commands) {
  auto options = std::make_shared<EvaluateOptionsCli>();
  CLI::App* evaluate =
      segment->add_subcommand("evaluate", "Precision, recall and F1 of a method's boundaries against labels");
  add_method_options(evaluate, *options, {"take", "trials"},
                     "take ID (one take), or trials (every trial of the labels, each the take of its name)");
  evaluate
      ->add_option("--labels", options->labels,
                   "Labelled segments, CSV of one or more trials (as data/amc/cmu86/86_01.segments.csv)")
      ->required()
      ->type_name("FILE.csv");
  evaluate
      ->add_option("--tolerance", options->tolerance_s,
                   "Seconds either side of a label boundary that has no band of its own")
      ->type_name("S")
      ->capture_default_str();
  evaluate->footer(
      "A label boundary is a segment's end_frame (1-based), except the last segment's; a detected boundary inside\n"
      "its end_window_lo..end_window_hi band is a hit, or within --tolerance when the row has no band. Each label\n"
      "boundary is matched at most once. With 'trials', each trial is the take whose file name without extension\n"
      "is the trial's name; the overall figures sum the trials' hits. Trials whose take is not in the library are\n"
      "listed after the others' figures (exit 1). Nothing is written.\n"
      "Examples:\n"
      "  motionwave segment evaluate take 7 --labels data/amc/cmu86/86_01.segments.csv --method ppca\n"
      "  motionwave segment evaluate trials --labels data/segment/spliced_sessions.segments.csv --json\n"
      "  motionwave segment evaluate take 7 --labels my_labels.csv --tolerance 0.25 --json");
  commands.push_back({evaluate, [&context, options] { return run_evaluate(context, *options); }});
}

}  // namespace mw::cli

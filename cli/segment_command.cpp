// `motionwave segment take ID [--method energy|ppca] [--min-length S] [--max-length S] [--dry-run]` and
// `motionwave segment evaluate take ID --labels FILE.csv [--tolerance S]`. The algorithms live in segment/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "segment/evaluate.h"
#include "workflow/segment_take.h"

namespace mw::cli {
namespace {

// What both subcommands take to run the segmenter.
struct MethodOptions {
  std::string kind;
  std::string id;
  std::string method = "energy";
  double min_length_s = 0.0;
  double max_length_s = 0.0;
  CLI::Option* min_length = nullptr;  // to tell a given value from the method's default
  CLI::Option* max_length = nullptr;
};

struct SegmentOptionsCli : MethodOptions {
  bool dry_run = false;
  bool force = false;
};

struct EvaluateOptionsCli : MethodOptions {
  std::string labels;
  double tolerance_s = 0.5;
};

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

// The take id and the segmenter's options from the command line; prints the error and returns nullopt.
std::optional<std::pair<int64_t, SegmentOptions>> parse_method_options(const Context& context,
                                                                       const MethodOptions& options,
                                                                       const std::string& command) {
  if (options.kind != "take") {
    context.error(command + ": give 'take ID' (see 'motionwave help segment')");
    return std::nullopt;
  }
  const auto take_id = parse_id(options.id);
  if (!take_id) {
    context.error(command + ": '" + options.id + "' is not a take id (a positive whole number)");
    return std::nullopt;
  }
  const auto method = parse_segment_method(options.method);
  if (!method) {
    context.error(command + ": --method must be energy or ppca, not '" + options.method + "'");
    return std::nullopt;
  }
  SegmentOptions segment_options = default_segment_options(*method);
  if (options.min_length && options.min_length->count() > 0) segment_options.min_length_s = options.min_length_s;
  if (options.max_length && options.max_length->count() > 0) segment_options.max_length_s = options.max_length_s;
  if (!(segment_options.min_length_s > 0)) {
    context.error(command + ": --min-length must be more than 0 seconds");
    return std::nullopt;
  }
  if (!(segment_options.max_length_s >= 2 * segment_options.min_length_s)) {
    context.error(command + ": --max-length (" + fixed(segment_options.max_length_s, 2) +
                  " s) must be at least twice --min-length (" + fixed(segment_options.min_length_s, 2) +
                  " s), so that every take can be cut into units within both");
    return std::nullopt;
  }
  if (auto status = check_segment_options(segment_options); !status) {
    context.error(command + ": " + status.error().message);
    return std::nullopt;
  }
  return std::make_pair(*take_id, segment_options);
}

nlohmann::ordered_json boundaries_json(const std::vector<int>& boundaries, double frame_rate) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (int frame : boundaries) list.push_back({{"frame", frame}, {"time_s", frame / frame_rate}});
  return list;
}

// The saved work a segmentation touched, as JSON: compositions naming a replaced clip, hand-made scores moved or kept.
nlohmann::ordered_json saved_work_json(const workflow::SegmentedTake& result, nlohmann::ordered_json& scores) {
  nlohmann::ordered_json compositions = nlohmann::ordered_json::array();
  for (const CompositionUse& use : result.compositions) {
    compositions.push_back({{"id", use.composition_id}, {"name", use.name}, {"ref", use.ref}, {"pinned", use.pinned}});
  }
  scores = nlohmann::ordered_json::array();
  for (const ScoreMove& move : result.scores) {
    scores.push_back({{"score", move.score_id},
                      {"source", move.source},
                      {"from_clip", move.from_clip},
                      {"to_clip", move.to_clip ? nlohmann::ordered_json(*move.to_clip) : nlohmann::ordered_json()},
                      {"kept", !move.to_clip.has_value()}});
  }
  return compositions;
}

// One warning line per composition or score that named a replaced clip.
void warn_about_saved_work(const Context& context, const workflow::SegmentedTake& result, bool dry_run) {
  for (const CompositionUse& use : result.compositions) {
    const std::string what = "composition " + std::to_string(use.composition_id) + " (" + use.name + ") names " +
                             use.ref + (dry_run ? ", which this would replace; " : ", which this replaced; ");
    context.error("warning: " + what +
                  (use.pinned
                       ? "it is pinned and still exports the same"
                       : "it has no pin, so its reference " + std::string(dry_run ? "would dangle" : "dangles")));
  }
  for (const ScoreMove& move : result.scores) {
    context.error("warning: score " + std::to_string(move.score_id) + " (" + move.source + ") of clip " +
                  std::to_string(move.from_clip) +
                  (move.to_clip ? " moved to clip " + std::to_string(*move.to_clip) + ", the new clip of its frames"
                                : " kept: no new clip has its frames, so clip " + std::to_string(move.from_clip) +
                                      " stays, as a manual clip"));
  }
}

void print_segment_json(const Context& context, const SegmentOptionsCli& options, int64_t take_id, double rate,
                        const SegmentOptions& segment_options, const workflow::SegmentedTake& result) {
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (size_t i = 0; i < result.clips.size(); ++i) {
    const ClipSpec& clip = result.clips[i];
    clips.push_back(
        {{"id", options.dry_run ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(result.clip_ids[i])},
         {"label", clip.label},
         {"begin_frame", clip.begin_frame},
         {"end_frame", clip.end_frame}});
  }
  nlohmann::ordered_json scores;
  nlohmann::ordered_json compositions = saved_work_json(result, scores);
  context.print_json({{"take", take_id},
                      {"method", std::string(segment_method_name(segment_options.method))},
                      {"boundaries", boundaries_json(result.boundaries, rate)},
                      {"clips", clips},
                      {"parameters", nlohmann::ordered_json::parse(to_json(segment_options))},
                      {"dry_run", options.dry_run},
                      {"replaced", result.replaced},
                      {"scored", result.scored},
                      {"compositions", compositions},
                      {"scores", scores}});
}

void print_segment_text(const Context& context, const SegmentOptionsCli& options, const TakeRecord& take,
                        const SegmentOptions& segment_options, const workflow::SegmentedTake& result) {
  std::ostream& out = *context.out;
  const double rate = take.frame_rate;
  double shortest = 0.0;
  double longest = 0.0;
  for (const SegmentUnit& unit : result.units) {
    const double length = (unit.end_frame - unit.begin_frame) / rate;
    shortest = shortest == 0.0 ? length : std::min(shortest, length);
    longest = std::max(longest, length);
  }
  out << "take " << take.id << " (" << take.source_name << "): " << segment_method_name(segment_options.method)
      << " found " << result.boundaries.size() << " boundar" << (result.boundaries.size() == 1 ? "y" : "ies") << ", "
      << result.units.size() << " clip" << (result.units.size() == 1 ? "" : "s") << " of " << fixed(shortest, 2)
      << " to " << fixed(longest, 2) << " s (min " << fixed(segment_options.min_length_s, 2) << " s, max "
      << fixed(segment_options.max_length_s, 2) << " s)\n";
  for (size_t i = 0; i < result.clips.size(); ++i) {
    const ClipSpec& clip = result.clips[i];
    char line[256];
    std::snprintf(line, sizeof line, "  %-8s %-20s frames %6d-%-6d %8.2f-%.2f s\n",
                  options.dry_run ? "-" : ("clip " + std::to_string(result.clip_ids[i])).c_str(), clip.label.c_str(),
                  clip.begin_frame, clip.end_frame, clip.begin_frame / rate, clip.end_frame / rate);
    out << line;
  }
  if (options.dry_run) {
    out << "dry run: nothing written\n";
  } else {
    out << "wrote " << result.clips.size() << " clips; replaced " << result.replaced << " earlier "
        << segment_method_name(segment_options.method) << " clips (manual clips are kept)\n";
  }
}

int run_segment(const Context& context, const SegmentOptionsCli& options) {
  const auto parsed_options = parse_method_options(context, options, "segment");
  if (!parsed_options) return kExitUsage;
  const auto& [take_id, segment_options] = *parsed_options;
  auto library = context.open_library(options.dry_run ? OpenMode::ReadOnly : OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto take = library->get_take(take_id);
  auto parsed = take ? library->load_motion(take_id) : Result<ParsedMotion>(take.error());
  if (!parsed) {
    context.error(parsed.error().message);
    return kExitFailure;
  }
  auto result =
      workflow::segment_take_into_clips(*library, *take, *parsed, segment_options, options.dry_run, options.force);
  if (!result) {
    const bool orphaning = result.error().message.find("would orphan") != std::string::npos;
    context.error("segment take " + std::to_string(take_id) + ": " + result.error().message +
                  (orphaning ? "; --force replaces the clips anyway (check then reports the dangling reference)" : ""));
    return kExitFailure;
  }
  warn_about_saved_work(context, *result, options.dry_run);
  if (context.json) {
    print_segment_json(context, options, take_id, take->frame_rate, segment_options, *result);
  } else {
    print_segment_text(context, options, *take, segment_options, *result);
  }
  return kExitOk;
}

void print_evaluation_json(const Context& context, const EvaluateOptionsCli& options, int64_t take_id,
                           double frame_rate, const SegmentOptions& segment_options, const Segmentation& segmentation,
                           const BoundaryEvaluation& evaluation) {
  nlohmann::ordered_json matches = nlohmann::ordered_json::array();
  for (const BoundaryMatch& match : evaluation.matches) {
    matches.push_back({{"label_frame", match.label_frame},
                       {"band", {match.band_lo, match.band_hi}},
                       {"detected_frame", match.detected_frame ? nlohmann::ordered_json(*match.detected_frame)
                                                               : nlohmann::ordered_json(nullptr)}});
  }
  context.print_json({{"take", take_id},
                      {"method", std::string(segment_method_name(segment_options.method))},
                      {"labels", options.labels},
                      {"tolerance_s", options.tolerance_s},
                      {"detected", evaluation.detected},
                      {"labelled", evaluation.labelled},
                      {"hits", evaluation.hits},
                      {"precision", evaluation.precision},
                      {"recall", evaluation.recall},
                      {"f1", evaluation.f1},
                      {"boundaries", boundaries_json(segmentation.boundaries, frame_rate)},
                      {"matches", matches},
                      {"false_positives", evaluation.false_positives},
                      {"parameters", nlohmann::ordered_json::parse(to_json(segment_options))}});
}

void print_evaluation_text(const Context& context, const EvaluateOptionsCli& options, const TakeRecord& take,
                           const SegmentOptions& segment_options, const BoundaryEvaluation& evaluation) {
  std::ostream& out = *context.out;
  out << "take " << take.id << " (" << take.source_name << "), " << segment_method_name(segment_options.method)
      << ", against " << options.labels << ": " << evaluation.detected << " detected, " << evaluation.labelled
      << " labelled, " << evaluation.hits << " hits\n";
  out << "precision " << fixed(evaluation.precision, 3) << "  recall " << fixed(evaluation.recall, 3) << "  F1 "
      << fixed(evaluation.f1, 3) << "  (the labels' bands where given, else +-" << fixed(options.tolerance_s, 2)
      << " s)\n";
  for (const BoundaryMatch& match : evaluation.matches) {
    out << "  label " << match.label_frame << " (band " << match.band_lo << "-" << match.band_hi
        << "): " << (match.detected_frame ? "hit at " + std::to_string(*match.detected_frame) : std::string("missed"))
        << '\n';
  }
  for (int frame : evaluation.false_positives) out << "  false boundary at " << frame << '\n';
}

int run_evaluate(const Context& context, const EvaluateOptionsCli& options) {
  const auto parsed_options = parse_method_options(context, options, "segment evaluate");
  if (!parsed_options) return kExitUsage;
  const auto& [take_id, segment_options] = *parsed_options;
  if (!(options.tolerance_s >= 0)) {
    context.error("segment evaluate: --tolerance must be 0 seconds or more");
    return kExitUsage;
  }
  auto labels = read_boundary_labels(options.labels);
  if (!labels) {
    context.error(labels.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto take = library->get_take(take_id);
  if (!take) {
    context.error(take.error().message);
    return kExitFailure;
  }
  if (labels->frame_count != take->frame_count) {
    context.error(options.labels + ": the labels are for a take of " + std::to_string(labels->frame_count) +
                  " frames, take " + std::to_string(take_id) + " (" + take->source_name + ") has " +
                  std::to_string(take->frame_count));
    return kExitFailure;
  }
  auto parsed = library->load_motion(take_id);
  auto segmentation =
      parsed ? segment_motion(parsed->skeleton, parsed->motion, segment_options) : Result<Segmentation>(parsed.error());
  if (!segmentation) {
    context.error("segment evaluate take " + std::to_string(take_id) + ": " + segmentation.error().message);
    return kExitFailure;
  }
  auto evaluation =
      evaluate_boundaries(segmentation->boundaries, *labels, take->frame_count, take->frame_rate, options.tolerance_s);
  if (!evaluation) {
    context.error(evaluation.error().message);
    return kExitFailure;
  }
  if (context.json) {
    print_evaluation_json(context, options, take_id, take->frame_rate, segment_options, *segmentation, *evaluation);
  } else {
    print_evaluation_text(context, options, *take, segment_options, *evaluation);
  }
  return kExitOk;
}

void add_method_options(CLI::App* command, MethodOptions& options) {
  command->add_option("kind", options.kind, "What to segment: take")->check(CLI::IsMember({"take"}));
  command->add_option("id", options.id, "The take's id (see 'motionwave list takes')");
  command->add_option("--method", options.method, "energy (fine: steps, gestures) or ppca (behaviours)")
      ->check(CLI::IsMember({"energy", "ppca"}))
      ->capture_default_str();
  options.min_length = command->add_option("--min-length", options.min_length_s,
                                           "Shortest unit in seconds (default: energy 0.4, ppca 2)");
  options.min_length->type_name("S");
  options.max_length = command->add_option("--max-length", options.max_length_s,
                                           "Longest unit in seconds, at least twice the shortest (default: energy 4, "
                                           "ppca 60)");
  options.max_length->type_name("S");
}

}  // namespace

void add_segment_command(CLI::App& app, Context& context, Commands& commands) {
  auto segment_options = std::make_shared<SegmentOptionsCli>();
  CLI::App* segment = app.add_subcommand("segment", "Cut a take into clips (unit motions), or evaluate the cuts");
  add_method_options(segment, *segment_options);
  segment->add_flag("--dry-run", segment_options->dry_run, "Show the clips without writing them");
  segment->add_flag("--force", segment_options->force,
                    "Replace the clips even when a composition saved without a pin names one (it then dangles)");
  segment->footer(
      "Without --dry-run the clips are written in one transaction, replacing the clips this method made for the\n"
      "take before (clips made by hand and by the other method are kept). docs/segmentation.md explains the methods.\n"
      "New clips get new ids. A hand-made score of a replaced clip moves to the new clip of the same frames, or its\n"
      "clip is kept as a manual clip; compositions naming a replaced clip are listed (a pinned one still exports\n"
      "the same; one saved before schema 4 has no pin, and segment refuses to orphan it without --force).\n"
      "Examples:\n"
      "  motionwave segment take 3\n"
      "  motionwave segment take 3 --method ppca --min-length 2 --max-length 30\n"
      "  motionwave segment take 3 --dry-run --json\n"
      "  motionwave segment take 3 --force\n"
      "  motionwave segment evaluate take 7 --labels data/amc/cmu86/86_01.segments.csv --method ppca");

  auto evaluate_options = std::make_shared<EvaluateOptionsCli>();
  CLI::App* evaluate =
      segment->add_subcommand("evaluate", "Precision, recall and F1 of a method's boundaries against labels");
  add_method_options(evaluate, *evaluate_options);
  evaluate
      ->add_option("--labels", evaluate_options->labels,
                   "Labelled segments, CSV (as data/amc/cmu86/86_01.segments.csv)")
      ->required()
      ->type_name("FILE.csv");
  evaluate
      ->add_option("--tolerance", evaluate_options->tolerance_s,
                   "Seconds either side of a label boundary that has no band of its own")
      ->type_name("S")
      ->capture_default_str();
  evaluate->footer(
      "A label boundary is a segment's end_frame (1-based), except the last segment's; a detected boundary inside\n"
      "its end_window_lo..end_window_hi band is a hit, or within --tolerance when the row has no band. Each label\n"
      "boundary is matched at most once. Nothing is written.\n"
      "Examples:\n"
      "  motionwave segment evaluate take 7 --labels data/amc/cmu86/86_01.segments.csv --method ppca\n"
      "  motionwave segment evaluate take 7 --labels my_labels.csv --tolerance 0.25 --json");
  // The innermost parsed command runs: evaluate is listed before segment.
  commands.push_back({evaluate, [&context, evaluate_options] { return run_evaluate(context, *evaluate_options); }});
  commands.push_back({segment, [&context, segment_options] { return run_segment(context, *segment_options); }});
}

}  // namespace mw::cli

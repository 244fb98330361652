// `motionwave segment take ID [--method energy|ppca] [--min-length S] [--max-length S] [--dry-run]`; `segment
// evaluate` is in segment_evaluate_command.cpp. The algorithms live in segment/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/segment_method_options.h"
#include "motion/text_scan.h"
#include "workflow/segment_take.h"

namespace mw::cli {
namespace {

struct SegmentOptionsCli : MethodOptions {
  bool dry_run = false;
  bool force = false;
};

}  // namespace

std::optional<SegmentOptions> parse_segment_options(const Context& context, const MethodOptions& options,
                                                    const std::string& command) {
  const auto method = parse_segment_method(options.method);
  if (!method) {
    context.error(command + ": --method must be one of " + join_text(segment_method_names(), ", ") + ", not '" +
                  options.method + "'");
    return std::nullopt;
  }
  SegmentOptions segment_options = default_segment_options(*method);
  if (options.min_length && options.min_length->count() > 0) segment_options.min_length_s = options.min_length_s;
  if (options.max_length && options.max_length->count() > 0) segment_options.max_length_s = options.max_length_s;
  // The length rule is segment/'s (check_segment_lengths); the command adds which flags set the lengths.
  if (auto status = check_segment_lengths(segment_options); !status) {
    context.error(command + ": " + status.error().message + " (set with --min-length and --max-length)");
    return std::nullopt;
  }
  if (auto status = check_segment_options(segment_options); !status) {
    context.error(command + ": " + status.error().message);
    return std::nullopt;
  }
  return segment_options;
}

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
  auto segment_options = parse_segment_options(context, options, command);
  if (!segment_options) return std::nullopt;
  return std::make_pair(*take_id, *segment_options);
}

nlohmann::ordered_json boundaries_json(const std::vector<int>& boundaries, double frame_rate) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (int frame : boundaries) list.push_back({{"frame", frame}, {"time_s", frame / frame_rate}});
  return list;
}

namespace {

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
      << result.units.size() << " clip" << (result.units.size() == 1 ? "" : "s") << " of " << format_fixed(shortest, 2)
      << " to " << format_fixed(longest, 2) << " s (min " << format_fixed(segment_options.min_length_s, 2) << " s, max "
      << format_fixed(segment_options.max_length_s, 2) << " s)\n";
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
    const bool orphaning = result.error().kind == ErrorKind::Referenced;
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

}  // namespace

void add_method_options(CLI::App* command, MethodOptions& options, const std::vector<std::string>& kinds,
                        const std::string& kind_help) {
  command->add_option("kind", options.kind, kind_help)->check(CLI::IsMember(kinds));
  command->add_option("id", options.id, "The take's id (see 'motionwave list takes')");
  command
      ->add_option("--method", options.method,
                   "energy (fine: steps, gestures), ppca or partition (behaviours; docs/segmentation.md compares them)")
      ->check(CLI::IsMember(segment_method_names()))
      ->capture_default_str();
  options.min_length = command->add_option("--min-length", options.min_length_s,
                                           "Shortest unit in seconds (default: energy 0.4, ppca 2, partition 1.5)");
  options.min_length->type_name("S");
  options.max_length = command->add_option("--max-length", options.max_length_s,
                                           "Longest unit in seconds, at least twice the shortest (default: energy 4, "
                                           "ppca 60, partition 20)");
  options.max_length->type_name("S");
}

void add_segment_command(CLI::App& app, Context& context, Commands& commands) {
  auto segment_options = std::make_shared<SegmentOptionsCli>();
  CLI::App* segment = app.add_subcommand("segment", "Cut a take into clips (unit motions), or evaluate the cuts");
  add_method_options(segment, *segment_options, {"take"}, "What to segment: take");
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
      "  motionwave segment take 3 --method partition\n"
      "  motionwave segment take 3 --dry-run --json\n"
      "  motionwave segment take 3 --force\n"
      "  motionwave segment evaluate take 7 --labels data/amc/cmu86/86_01.segments.csv --method ppca");

  // The innermost parsed command runs: evaluate is listed before segment.
  add_segment_evaluate_command(segment, context, commands);
  commands.push_back({segment, [&context, segment_options] { return run_segment(context, *segment_options); }});
}

}  // namespace mw::cli

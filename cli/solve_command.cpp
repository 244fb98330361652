// `motionwave solve take ID`: the standard skeleton solved from a marker take's markers (workflow/solve_take.h),
// stored as a skeleton take derived from it, with the residual report.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/progress.h"
#include "motion/text_scan.h"
#include "workflow/solve_take.h"

namespace mw::cli {
namespace {

struct SolveCommandOptions {
  std::string take;
  std::string marker_set;
  int threads = 0;
  int calibration_frames = MarkerSolveOptions{}.calibration_frames;
  double filter_hz = MarkerSolveOptions{}.filter_hz;
};

void print_report(const Context& context, const workflow::SolveTakeResult& result) {
  const MarkerSolveReport& report = result.report;
  std::ostream& out = *context.out;
  out << "take " << result.marker_take_id << ": " << result.matched << " of its " << result.marker_count
      << " markers are in the set " << result.marker_set << "; " << result.frame_count << " frames at "
      << format_fixed(result.frame_rate, 0) << " Hz solved in " << format_fixed(report.seconds, 1) << " s on "
      << report.threads << " thread" << (report.threads == 1 ? "" : "s") << "\n"
      << (result.already_there ? "the same motion was solved before: take " : "solved as take ")
      << result.solved_take_id << "\nresidual " << format_fixed(report.rms_mm, 2)
      << " mm RMS over every sample\n\nmarker            frames   RMS mm   max mm\n";
  for (const MarkerResidualStats& marker : report.markers) {
    std::string name = marker.marker;
    name.resize(std::max<size_t>(name.size(), 16), ' ');
    out << name << "  " << marker.frames << "   " << format_fixed(marker.rms_mm, 2) << "   "
        << format_fixed(marker.max_mm, 2) << "\n";
  }
  std::vector<int> frames(report.worst_mm.size());
  for (size_t i = 0; i < frames.size(); ++i) frames[i] = static_cast<int>(i);
  const size_t shown = std::min<size_t>(5, frames.size());
  std::partial_sort(frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(shown), frames.end(),
                    [&](int a, int b) { return report.worst_mm[a] > report.worst_mm[b]; });
  out << "\nworst frames:";
  for (size_t i = 0; i < shown; ++i) {
    const int frame = frames[i];
    const int marker = report.worst_marker[frame];
    out << (i > 0 ? "," : "") << " " << frame << " (" << (marker >= 0 ? report.markers[marker].marker : "-") << " "
        << format_fixed(report.worst_mm[frame], 1) << " mm)";
  }
  out << "\nframes that did not converge: "
      << (report.unconverged_frames.empty() ? "none" : std::to_string(report.unconverged_frames.size())) << "\n"
      << "calibrated bone lengths (the bone ending at each joint), metres:";
  for (size_t i = 0; i < report.bone_lengths.size(); ++i) {
    out << (i % 4 == 0 ? "\n  " : "  ") << report.bone_lengths[i].joint << " "
        << format_fixed(report.bone_lengths[i].length_m, 3);
  }
  out << "\n";
}

int run_solve(const Context& context, const SolveCommandOptions& options) {
  const auto id = parse_id(options.take);
  if (!id) {
    context.error("solve take: '" + options.take + "' is not a take id (a positive whole number)");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  workflow::SolveTakeOptions solve;
  solve.marker_set = options.marker_set;
  solve.solve.threads = options.threads;
  solve.solve.calibration_frames = options.calibration_frames;
  solve.solve.filter_hz = options.filter_hz;
  Progress progress("solve", 0);
  auto result = workflow::solve_marker_take(*library, *id, solve, [&](int done, int total) {
    progress.update(static_cast<size_t>(done), std::to_string(done) + " of " + std::to_string(total) + " frames");
  });
  progress.finish();
  if (!result) {
    context.error("solve: " + result.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json report = nlohmann::ordered_json::parse(workflow::solve_report_json(result->report, true));
    context.print_json({{"marker_take", result->marker_take_id},
                        {"solved_take", result->solved_take_id},
                        {"already_there", result->already_there},
                        {"parameters", nlohmann::ordered_json::parse(result->parameters_json)},
                        {"report", report}});
  } else {
    print_report(context, *result);
  }
  return kExitOk;
}

}  // namespace

void add_solve_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<SolveCommandOptions>();
  CLI::App* solve = app.add_subcommand("solve", "Solve the standard skeleton from a marker take's markers");
  CLI::App* take = solve->add_subcommand("take", "Solve this marker take");
  take->add_option("id", options->take, "The marker take's id")->required();
  take->fallthrough();
  solve
      ->add_option("--markerset", options->marker_set,
                   "A shipped marker set (plug-in-gait, cmu-41, cast, dance-27) or a set's JSON file; by default "
                   "the one shipped set the labels match")
      ->type_name("NAME|FILE");
  solve->add_option("--threads", options->threads, "Threads for the per-frame solve (default: the machine's cores)")
      ->check(CLI::Range(0, 256));
  solve
      ->add_option("--calibration-frames", options->calibration_frames,
                   "Frames spread over the take that calibrate bone lengths and marker offsets")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  solve
      ->add_option("--filter", options->filter_hz,
                   "Low-pass cutoff for the markers before solving, Hz (0: none); the stored tracks never change")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  solve->footer(
      "The solved take is a skeleton take like any imported one (segment, laban generate, index, compose,\n"
      "export), derived from the marker take: show take lists the link both ways, and the parameters and this\n"
      "report are kept with it. Solving again with the same settings finds the same take.\n"
      "Examples:\n"
      "  motionwave solve take 7\n"
      "  motionwave solve take 7 --markerset plug-in-gait --json\n"
      "  motionwave solve take 7 --markerset studio-set.json --threads 2");
  commands.push_back({solve, [&context, options] { return run_solve(context, *options); }});
}

}  // namespace mw::cli

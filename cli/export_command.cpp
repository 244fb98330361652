// `motionwave export take ID --out FILE [--format bvh|original] [--range BEGIN:END]`.
#include <CLI/CLI.hpp>
#include <charconv>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "motion/bvh.h"
#include "motion/motion_ops.h"

namespace mw::cli {
namespace {

struct ExportOptions {
  std::string kind;
  std::string id;
  std::filesystem::path out;
  std::filesystem::path score_out;
  std::string format = "bvh";
  std::string range;
  bool force = false;
};

int run_export(const Context& context, const ExportOptions& options) {
  if (options.kind == "composition") {
    const auto composition_id = parse_id(options.id);
    if (!composition_id) {
      context.error("export composition: '" + options.id + "' is not a composition id (a positive whole number)");
      return kExitUsage;
    }
    if (!options.range.empty() || options.format != "bvh") {
      context.error("export composition: writes BVH (and --score-out); --range and --format do not apply");
      return kExitUsage;
    }
    return export_composition(context, *composition_id, options.out, options.score_out, options.force);
  }
  if (!options.score_out.empty()) {
    context.error("export take: --score-out applies to compositions; use 'motionwave laban export take ID'");
    return kExitUsage;
  }
  const auto take_id = parse_id(options.id);
  if (!take_id) {
    context.error("export take: '" + options.id + "' is not a take id (a positive whole number)");
    return kExitUsage;
  }
  // The output is checked (and its temporary made) before any work.
  auto output = OutputFile::open(context, options.out, options.force);
  if (!output) {
    context.error(output.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::must_exist);
  if (!library) return kExitFailure;
  auto take = library->get_take(*take_id);
  if (!take) {
    context.error(take.error().message);
    return kExitFailure;
  }
  std::string bytes;
  int frames = take->frame_count;
  if (options.format == "original") {
    if (!options.range.empty()) {
      context.error("export: --range applies to --format bvh; the original is written whole");
      return kExitUsage;
    }
    auto original = library->original_bytes(*take_id);
    if (!original) {
      context.error(original.error().message);
      return kExitFailure;
    }
    bytes = std::move(*original);
  } else {
    auto parsed = library->load_motion(*take_id);
    if (!parsed) {
      context.error(parsed.error().message);
      return kExitFailure;
    }
    Motion motion = std::move(parsed->motion);
    if (!options.range.empty()) {
      const auto range = parse_frame_range(options.range, motion.frame_count);
      if (!range) {
        context.error("export: --range '" + options.range + "' is not BEGIN:END in frames, e.g. 0:120");
        return kExitUsage;
      }
      auto part = cut(motion, range->first, range->second);
      if (!part) {
        context.error("export: " + part.error().message);
        return kExitFailure;
      }
      motion = std::move(*part);
    }
    frames = motion.frame_count;
    bytes = write_bvh(parsed->skeleton, motion);
  }
  if (Status status = output->write(bytes); !status || !(status = output->commit())) {
    context.error(status.error().message);
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{"take", *take_id},
                        {"out", options.out.string()},
                        {"format", options.format},
                        {"frames", frames},
                        {"bytes", bytes.size()}});
  } else {
    (output->to_stdout() ? *context.err : *context.out)
        << "Wrote take " << *take_id << " (" << options.format << ", " << frames << " frames, " << bytes.size()
        << " bytes) to " << output->name() << '\n';
  }
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* exporter =
      app.add_subcommand("export", "Write a take as BVH or its original file byte for byte, or re-make a composition");
  exporter->add_option("kind", options->kind, "What to export: take or composition")
      ->required()
      ->check(CLI::IsMember({"take", "composition"}));
  exporter->add_option("id", options->id, "The take's or composition's id")->required();
  exporter->add_option("--score-out", options->score_out, "A composition's spliced score (native JSON)")
      ->type_name("FILE.json");
  exporter->add_option("--out,-o", options->out, "The file to write (- for standard output)")
      ->required()
      ->type_name("FILE");
  add_force_flag(exporter, options->force);
  exporter->add_option("--format", options->format, "bvh (decoded motion, any source format) or original")
      ->check(CLI::IsMember({"bvh", "original"}))
      ->capture_default_str();
  exporter->add_option("--range", options->range, "Frames BEGIN:END, half-open (bvh only)")->type_name("BEGIN:END");
  exporter->footer(
      "Examples:\n"
      "  motionwave export take 3 --out take3.bvh\n"
      "  motionwave export take 3 --out phrase.bvh --range 120:480\n"
      "  motionwave export take 7 --out 86_01.amc --format original\n"
      "  motionwave export composition 1 --out duet.bvh --score-out duet.json\n"
      "  motionwave export take 3 --out take3.bvh --force\n"
      "  motionwave export take 3 --out - | head");
  commands.push_back({exporter, [&context, options] { return run_export(context, *options); }});
}

}  // namespace mw::cli

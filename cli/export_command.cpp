// `motionwave export take|clip ID --out FILE [--format bvh|original|glb] [--range BEGIN:END]
// [--skeleton source|standard] [--body NAME] [--allow-partial]`, and `export composition ID`.
#include <CLI/CLI.hpp>
#include <charconv>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/export_original.h"
#include "cli/output_file.h"
#include "motion/bvh.h"
#include "motion/motion_ops.h"
#include "workflow/motion_encoding.h"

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
  std::string skeleton = "source";
  std::string body;
  bool allow_partial = false;
};

workflow::MotionEncoding encoding_of(const ExportOptions& options) {
  return workflow::MotionEncoding{options.format, options.skeleton, options.body, options.allow_partial};
}

int run_export(const Context& context, const ExportOptions& options) {
  if (options.format == "glb" && options.body.empty()) {
    context.error(
        "export --format glb: name the body to show the motion on, e.g. --body female (motionwave body list)");
    return kExitUsage;
  }
  if (options.format != "glb" && !options.body.empty()) {
    context.error("export: --body applies to --format glb");
    return kExitUsage;
  }
  if (options.kind == "composition") {
    const auto composition_id = parse_id(options.id);
    if (!composition_id) {
      context.error("export composition: '" + options.id + "' is not a composition id (a positive whole number)");
      return kExitUsage;
    }
    if (!options.range.empty() || options.format == "original") {
      context.error(
          "export composition: writes BVH or GLB (and --score-out); --range and --format original do not apply");
      return kExitUsage;
    }
    return export_composition(context, *composition_id, options.out, options.score_out, options.force,
                              encoding_of(options));
  }
  if (!options.score_out.empty()) {
    context.error("export take: --score-out applies to compositions; use 'motionwave laban export take ID'");
    return kExitUsage;
  }
  const auto id = parse_id(options.id);
  if (!id) {
    context.error("export " + options.kind + ": '" + options.id + "' is not a " + options.kind +
                  " id (a positive whole number)");
    return kExitUsage;
  }
  if (options.kind == "take" && options.format == "original" && names_a_folder(options.out)) {
    if (!options.range.empty()) {
      context.error("export: --range applies to --format bvh; the original is written whole");
      return kExitUsage;
    }
    return export_original_files(context, *id, options.out, options.force);
  }
  // The output is checked (and its temporary made) before any work.
  auto output = OutputFile::open(context, options.out, options.force);
  if (!output) {
    context.error(output.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  // A clip is its take's frame range.
  std::optional<std::pair<int, int>> clip_range;
  Result<int64_t> take_id_result = *id;
  if (options.kind == "clip") {
    if (!options.range.empty() || options.format == "original") {
      context.error("export clip: writes the clip's frames as BVH or GLB; --range and --format original do not apply");
      return kExitUsage;
    }
    auto clip = library->get_clip(*id);
    if (!clip) {
      context.error(clip.error().message);
      return kExitFailure;
    }
    take_id_result = clip->take_id;
    clip_range = std::make_pair(clip->begin_frame, clip->end_frame);
  }
  const auto take_id = std::optional<int64_t>(*take_id_result);
  auto take = library->get_take(*take_id);
  if (!take) {
    context.error(take.error().message);
    return kExitFailure;
  }
  std::string bytes, retarget_summary, credit;
  int frames = take->frame_count;
  if (options.format == "original") {
    if (!options.range.empty()) {
      context.error("export: --range applies to --format bvh; the original is written whole");
      return kExitUsage;
    }
    if (!check_single_original_out(context, *take_id, take->source_name, take->companion_files, options.out)) {
      return kExitFailure;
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
    if (clip_range) {
      auto part = extract_frames(motion, clip_range->first, clip_range->second);
      if (!part) {
        context.error("export: " + part.error().message);
        return kExitFailure;
      }
      motion = std::move(*part);
    }
    if (!options.range.empty()) {
      const auto range = parse_frame_range(options.range, motion.frame_count);
      if (!range) {
        context.error("export: --range '" + options.range + "' is not BEGIN:END in frames, e.g. 0:120");
        return kExitUsage;
      }
      auto part = extract_frames(motion, range->first, range->second);
      if (!part) {
        context.error("export: " + part.error().message);
        return kExitFailure;
      }
      motion = std::move(*part);
    }
    frames = motion.frame_count;
    auto encoded = workflow::encode_motion(&*library, parsed->skeleton, motion, encoding_of(options),
                                           options.kind + " " + options.id);
    if (!encoded) {
      context.error(encoded.error().message);
      return kExitFailure;
    }
    bytes = std::move(encoded->bytes);
    retarget_summary = std::move(encoded->retarget_summary);
    credit = std::move(encoded->body_credit);
  }
  if (Status status = output->write(bytes); !status || !(status = output->commit())) {
    context.error(status.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json document = {{options.kind, *id},
                                       {"out", options.out.string()},
                                       {"format", options.format},
                                       {"frames", frames},
                                       {"bytes", bytes.size()}};
    if (!options.body.empty()) document["body"] = options.body;
    if (!retarget_summary.empty()) document["retargeted"] = retarget_summary;
    if (!credit.empty()) document["credit"] = credit;
    context.print_json(document);
  } else {
    std::ostream& report = output->to_stdout() ? *context.err : *context.out;
    report << "Wrote " << options.kind << " " << *id << " (" << options.format
           << (options.body.empty() ? "" : " on body " + options.body) << ", " << frames << " frames, " << bytes.size()
           << " bytes) to " << output->name() << '\n';
    if (!retarget_summary.empty()) report << "retargeted onto the standard skeleton: " << retarget_summary << '\n';
    if (!credit.empty()) report << "credit: " << credit << '\n';
  }
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* exporter = app.add_subcommand(
      "export", "Write a take or clip as BVH, GLB on a body, or its original file; or re-make a composition");
  exporter->add_option("kind", options->kind, "What to export: take, clip or composition")
      ->required()
      ->check(CLI::IsMember({"take", "clip", "composition"}));
  exporter->add_option("id", options->id, "The take's, clip's or composition's id")->required();
  exporter->add_option("--score-out", options->score_out, "A composition's spliced score (native JSON)")
      ->type_name("FILE.json");
  exporter->add_option("--out,-o", options->out, "The file to write (- for standard output)")
      ->required()
      ->type_name("FILE");
  add_force_flag(exporter, options->force);
  exporter
      ->add_option("--format", options->format,
                   "bvh (decoded motion, any source format), original, or glb (a body posed by the motion)")
      ->check(CLI::IsMember({"bvh", "original", "glb"}))
      ->capture_default_str();
  exporter
      ->add_option("--skeleton", options->skeleton, "bvh: the take's own skeleton, or retargeted onto the standard one")
      ->check(CLI::IsMember({"source", "standard"}))
      ->capture_default_str();
  exporter->add_option("--body", options->body, "glb: the library body to show the motion on (motionwave body list)")
      ->type_name("NAME");
  exporter->add_flag("--allow-partial", options->allow_partial,
                     "Retarget a rig that lacks limbs, holding the missing ones at rest");
  exporter->add_option("--range", options->range, "Frames BEGIN:END, half-open (bvh only)")->type_name("BEGIN:END");
  exporter->footer(
      "Examples:\n"
      "  motionwave export take 3 --out take3.bvh\n"
      "  motionwave export take 3 --out phrase.bvh --range 120:480\n"
      "  motionwave export take 7 --out 86_01.amc --format original\n"
      "  motionwave export composition 1 --out duet.bvh --score-out duet.json\n"
      "  motionwave export take 3 --format glb --body female --out take3.glb\n"
      "  motionwave export clip 12 --format glb --body stick --out clip12.glb\n"
      "  motionwave export composition 1 --format glb --body mascot --out duet.glb\n"
      "  motionwave export take 3 --format bvh --skeleton standard --out take3-standard.bvh\n"
      "  motionwave export take 3 --out take3.bvh --force\n"
      "  motionwave export take 3 --out - | head");
  commands.push_back({exporter, [&context, options] { return run_export(context, *options); }});
}

}  // namespace mw::cli

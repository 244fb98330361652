// `motionwave export take|clip ID --out FILE [--format bvh|original|glb] [--range BEGIN:END]
// [--skeleton source|standard] [--body NAME] [--allow-partial]`, `export composition ID`, and `export performance
// ID|NAME --format glb --body NAME` (cli/performance_commands.cpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/examples.h"
#include "cli/export_original.h"
#include "cli/output_file.h"
#include "workflow/item_export.h"
#include "workflow/library_item.h"
#include "workflow/motion_encoding.h"

namespace mw::cli {
namespace {

struct ExportOptions {
  std::string kind;
  std::vector<std::string> args;  // the id; "take 3" for a bag; nothing for the catalogue
  std::string id;
  std::filesystem::path out;
  std::filesystem::path score_out;
  std::string format = "bvh";
  std::string range;
  bool force = false;
  std::string skeleton = "source";
  std::string body;
  bool allow_partial = false;
  std::string publisher;
  bool all = false;
};

workflow::MotionEncoding encoding_of(const ExportOptions& options) {
  return workflow::MotionEncoding{options.format, options.skeleton, options.body, options.allow_partial};
}

// The option combinations that cannot work, as one line each; nullopt when the options make sense together.
std::optional<std::string> export_usage_problem(const ExportOptions& options) {
  const bool catalogue_format = options.format == "dc-xml" || options.format == "csv" || options.format == "json";
  if (options.kind == "catalogue") {
    if (!catalogue_format || !options.args.empty()) {
      return "export catalogue: --format dc-xml, csv or json, and no id (the whole catalogue)";
    }
    return std::nullopt;
  }
  if (catalogue_format) return "export: --format " + options.format + " applies to export catalogue";
  if (!options.publisher.empty() || options.all) {
    return "export: --publisher applies to catalogues and bags, --all to bags";
  }
  if (options.args.size() != 1) return "export " + options.kind + ": give one id";
  if (options.format == "glb" && options.body.empty()) {
    return "export --format glb: name the body to show the motion on, e.g. --body female (motionwave body list)";
  }
  if (options.format != "glb" && !options.body.empty()) return "export: --body applies to --format glb";
  if (options.kind == "performance") {
    if (options.format != "glb" || !options.range.empty() || !options.score_out.empty()) {
      return "export performance: writes one GLB with a figure per dancer: --format glb --body NAME";
    }
    return std::nullopt;
  }
  if (!parse_id(options.id)) {
    return "export " + options.kind + ": '" + options.id + "' is not a " + options.kind +
           " id (a positive whole number)";
  }
  if (options.kind == "composition") {
    if (!options.range.empty() || options.format == "original") {
      return "export composition: writes BVH or GLB (and --score-out); --range and --format original do not apply";
    }
    return std::nullopt;
  }
  if (!options.score_out.empty()) {
    return "export " + options.kind + ": --score-out applies to compositions; use 'motionwave laban export " +
           options.kind + " ID'";
  }
  if (options.format == "original" && !options.range.empty()) {
    return "export: --range applies to --format bvh and glb; the original is written whole";
  }
  if (options.kind == "clip" && options.format == "original") {
    return "export clip: a clip is frames of its take's original file; export the take with --format original, "
           "or the clip's frames with --format bvh or glb";
  }
  return std::nullopt;
}

void print_export_report(const Context& context, const ExportOptions& options, const OutputFile& output,
                         const workflow::EncodedMotion& written) {
  const int64_t id = *parse_id(options.id);
  if (context.json) {
    nlohmann::ordered_json document = {{options.kind, id},
                                       {"out", options.out.string()},
                                       {"format", options.format},
                                       {"frames", written.frames},
                                       {"bytes", written.bytes.size()}};
    if (!options.body.empty()) document["body"] = options.body;
    if (!written.retarget_summary.empty()) document["retargeted"] = written.retarget_summary;
    if (!written.body_credit.empty()) document["credit"] = written.body_credit;
    if (!written.motion_credit.empty()) document["motion_credit"] = written.motion_credit;
    context.print_json(document);
    return;
  }
  std::ostream& report = output.to_stdout() ? *context.err : *context.out;
  report << "Wrote " << options.kind << " " << id << " (" << options.format
         << (options.body.empty() ? "" : " on body " + options.body) << ", " << written.frames << " frames, "
         << written.bytes.size() << " bytes) to " << output.name() << '\n';
  if (!written.retarget_summary.empty()) {
    report << "retargeted onto the standard skeleton: " << written.retarget_summary << '\n';
  }
  if (!written.body_credit.empty()) report << "credit: " << written.body_credit << '\n';
  if (!written.motion_credit.empty()) report << "credit: " << written.motion_credit << '\n';
}

// The take's original file (a single --out file, under any name but another format's), or the item's motion encoded.
Result<workflow::EncodedMotion> export_bytes(const Context& context, const Library& library,
                                             const workflow::LibraryItem& item, const ExportOptions& options,
                                             const std::optional<FrameRange>& range) {
  if (options.format != "original") {
    return workflow::export_item_motion(library, item, range, encoding_of(options), options.kind + " " + options.id);
  }
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(item.take_id));
  if (!check_single_original_out(context, take.id, take.source_name, take.companion_files, options.out)) {
    return Error{};  // reported
  }
  workflow::EncodedMotion original;
  MW_ASSIGN_OR_RETURN(original.bytes, workflow::export_item_original(library, item));
  original.frames = take.frame_count;
  return original;
}

// export take|clip ID: the output is checked (and its temporary made) before any work.
int run_export_item(const Context& context, const ExportOptions& options, int64_t id) {
  auto output = OutputFile::open(context, options.out, options.force);
  if (!output) {
    context.error(output.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  const auto kind = options.kind == "clip" ? ScoreOwner::Kind::Clip : ScoreOwner::Kind::Take;
  auto item = workflow::find_library_item(*library, ScoreOwner{kind, id});
  if (!item) {
    context.error(item.error().message);
    return kExitFailure;
  }
  std::optional<FrameRange> range;
  if (!options.range.empty()) {
    const auto frames = parse_frame_range(options.range, item->frames.frame_count());
    if (!frames) {
      context.error("export: --range '" + options.range + "' is not BEGIN:END in frames, e.g. 0:120");
      return kExitUsage;
    }
    range = FrameRange{frames->first, frames->second};
  }
  auto written = export_bytes(context, *library, *item, options, range);
  if (!written) {
    if (!written.error().message.empty()) context.error("export: " + written.error().message);
    return kExitFailure;
  }
  if (Status status = output->write(written->bytes); !status || !(status = output->commit())) {
    context.error(status.error().message);
    return kExitFailure;
  }
  print_export_report(context, options, *output, *written);
  return kExitOk;
}

int run_export(const Context& context, ExportOptions options) {
  if (options.kind == "bag") return export_bag(context, options.args, options.all, options.out, options.publisher);
  if (options.args.size() == 1) options.id = options.args.front();
  if (options.kind == "catalogue" && options.format == "bvh") options.format = "";  // no default for catalogues
  if (const auto problem = export_usage_problem(options)) {
    context.error(*problem);
    return kExitUsage;
  }
  if (options.kind == "catalogue") {
    return export_catalogue(context, options.format, options.out, options.force, options.publisher);
  }
  if (options.kind == "performance") {
    return export_performance(context, options.id, options.out, options.force, encoding_of(options));
  }
  const int64_t id = *parse_id(options.id);
  if (options.kind == "composition") {
    return export_composition(context, id, options.out, options.score_out, options.force, encoding_of(options));
  }
  if (options.kind == "take" && options.format == "original" && names_a_folder(options.out)) {
    return export_original_files(context, id, options.out, options.force);
  }
  return run_export_item(context, options, id);
}

// How the motion is written: --format, --skeleton, --body, --allow-partial.
void add_encoding_options(CLI::App* exporter, ExportOptions& options) {
  exporter
      ->add_option("--format", options.format,
                   "bvh (decoded motion, any source format), original, or glb (a body posed by the motion); "
                   "catalogues: dc-xml, csv or json")
      ->check(CLI::IsMember({"bvh", "original", "glb", "dc-xml", "csv", "json"}))
      ->capture_default_str();
  exporter
      ->add_option("--skeleton", options.skeleton, "bvh: the take's own skeleton, or retargeted onto the standard one")
      ->check(CLI::IsMember({"source", "standard"}))
      ->capture_default_str();
  exporter->add_option("--body", options.body, "glb: the library body to show the motion on (motionwave body list)")
      ->type_name("NAME");
  exporter->add_flag("--allow-partial", options.allow_partial,
                     "Retarget a rig that lacks limbs, holding the missing ones at rest");
}

}  // namespace

void add_export_command(CLI::App& app, Context& context, Commands& commands) {
  const auto options = std::make_shared<ExportOptions>();
  CLI::App* exporter = app.add_subcommand("export",
                                          "Write a take or clip as BVH, GLB on a body, or its original file; re-make a "
                                          "composition; a performance as one GLB");
  exporter
      ->add_option("kind", options->kind,
                   "What to export: take, clip, composition, performance, catalogue (docs/archival.md) or bag")
      ->required()
      ->check(CLI::IsMember({"take", "clip", "composition", "performance", "catalogue", "bag"}));
  exporter->add_option("id", options->args,
                       "The take's, clip's or composition's id; a performance's id or name; for a bag, take ID, "
                       "dance ID or composition ID");
  exporter->add_option("--publisher", options->publisher, "catalogue, bag: the archive, as Dublin Core's publisher");
  exporter->add_flag("--all", options->all, "bag: the whole library");
  exporter->add_option("--out,-o", options->out, "The file to write (- for standard output); a bag's new folder")
      ->required()
      ->type_name("FILE");
  add_force_flag(exporter, options->force);
  add_encoding_options(exporter, *options);
  exporter->add_option("--range", options->range, "Frames BEGIN:END, half-open, of the take or clip (bvh, glb)")
      ->type_name("BEGIN:END");
  exporter->add_option("--score-out", options->score_out, "A composition's spliced score (native JSON)")
      ->type_name("FILE.json");
  set_examples(exporter, {"motionwave export take 3 --out take3.bvh",
                          "motionwave export take 3 --out phrase.bvh --range 120:480",
                          "motionwave export take 7 --out 86_01.amc --format original",
                          "motionwave export take 7 --out originals/ --format original",
                          "motionwave export clip 12 --out clip12.bvh",
                          "motionwave export clip 12 --out start.bvh --range 0:60",
                          "motionwave export clip 12 --format glb --body stick --out clip12.glb",
                          "motionwave export composition 1 --out duet.bvh --score-out duet.json",
                          "motionwave export take 3 --format glb --body female --out take3.glb",
                          "motionwave export composition 1 --format glb --body mascot --out duet.glb",
                          "motionwave export performance trio --format glb --body female --out trio.glb",
                          "motionwave export take 3 --format bvh --skeleton standard --out take3-standard.bvh",
                          "motionwave export take 3 --out take3.bvh --force",
                          "motionwave export take 3 --out - | head",
                          "motionwave export catalogue --format dc-xml --out catalogue.xml",
                          "motionwave export catalogue --format csv --out catalogue.csv",
                          "motionwave export catalogue --format json --out - --publisher \"Leeds Dance Archive\"",
                          "motionwave export bag dance 2 --out bags/bean-setting",
                          "motionwave export bag take 3 --out bags/take3",
                          "motionwave export bag --all --out bags/all"});
  commands.push_back({exporter, [&context, options] { return run_export(context, *options); }});
}

}  // namespace mw::cli

// `motionwave import PATH... [metadata options] [--manifest FILE.csv] [--unit U]`.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/progress.h"
#include "segment/segment.h"
#include "workflow/import_files.h"
#include "workflow/manifest.h"

namespace mw::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

struct ImportCommandOptions {
  std::vector<std::string> paths;
  std::string manifest;
  std::string unit;
  std::string asf;
  // Catalogue fields, by manifest column name (the command-line flags fill the same map).
  std::map<std::string, std::string> fields;
  std::vector<std::string> performers;
  std::vector<std::string> tags;
  std::vector<std::string> take_tags;
  std::string segment;                    // --segment METHOD: segment each imported take
  std::vector<std::string> local_fields;  // --field NAME=VALUE
  // Marker takes: gap filling (workflow/marker_import.h).
  bool no_fill = false;
  double max_gap_s = 0.0;
  CLI::Option* max_gap = nullptr;  // given: max_gap_s
  std::string marker_set;
};

// What the import did, file by file, as the command reports it.
struct ImportReport {
  nlohmann::ordered_json imported = nlohmann::ordered_json::array();
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  std::vector<workflow::ImportFailure> failed;
};

void record(const Context& context, const workflow::ImportItem& item, const Result<workflow::ImportedFile>& result,
            ImportReport& report) {
  const std::string path = item.path.string();
  if (!result) {
    std::string message = result.error().message;
    // The library says what it lacks; the command says which option gives it.
    if (result.error().kind == ErrorKind::MissingInput) message += " (give it with --asf)";
    report.failed.push_back({path, std::move(message)});
    return;
  }
  if (result->outcome == ImportOutcome::Skipped) {
    report.skipped.push_back({{"path", path},
                              {"reason", "same bytes as take " + std::to_string(result->take_id)},
                              {"take", result->take_id}});
    return;
  }
  for (const std::string& warning : result->warnings) context.error("warning: " + path + ": " + warning);
  if (result->unit_in_doubt) {
    context.error("warning: " + path + ": check the length unit, or give it with --unit (" + result->unit + ")");
  }
  if (result->fill) {
    report.imported.push_back({{"take", result->take_id},
                               {"kind", "marker"},
                               {"name", result->name},
                               {"path", path},
                               {"format", result->marker_kind},
                               {"markers", result->markers},
                               {"frames", result->frames},
                               {"frame_rate", result->frame_rate},
                               {"gap_fill", nlohmann::ordered_json::parse(result->fill->json())}});
    return;
  }
  report.imported.push_back({{"take", result->take_id},
                             {"kind", "skeleton"},
                             {"name", result->name},
                             {"path", path},
                             {"frames", result->frames},
                             {"frame_rate", result->frame_rate},
                             {"joints", result->joints},
                             {"unit", result->unit}});
  if (result->clips) report.imported.back()["clips"] = *result->clips;
  if (!result->segment_error.empty()) {
    report.failed.push_back({path, (item.origin.empty() ? "" : item.origin + ": ") + "take " +
                                       std::to_string(result->take_id) +
                                       " imported, but segmenting it failed: " + result->segment_error});
  }
}

// "imported marker take 3: Qualisys.c3d (C3D, 55 markers, 340 frames at 200 fps; gaps: 4 filled, 1 left, marker
// set cast detected)"
void print_marker_take(const Context& context, const nlohmann::ordered_json& take) {
  const nlohmann::ordered_json& fill = take["gap_fill"];
  std::string gaps = fill["filled"].get<bool>() ? std::to_string(fill["gaps_filled"].get<int>()) + " filled, " +
                                                      std::to_string(fill["gaps_left"].get<int>()) + " left"
                                                : std::to_string(fill["gaps"].get<int>()) + " kept (--no-fill)";
  if (fill.contains("marker_set")) {
    gaps += fill["marker_set"] == "" ? ", spline only (no marker set)"
                                     : ", clusters of " + fill["marker_set"].get<std::string>() + " (" +
                                           fill["marker_set_source"].get<std::string>() + ")";
  }
  *context.out << "imported marker take " << take["take"].get<int64_t>() << ": " << take["name"].get<std::string>()
               << " (" << take["format"].get<std::string>() << ", " << take["markers"].get<int>() << " markers, "
               << take["frames"].get<int>() << " frames at " << take["frame_rate"].get<double>()
               << " fps; gaps: " << gaps << ")\n";
}

void print_report(const Context& context, const ImportReport& report, const std::string& segment, bool interrupted) {
  if (context.json) {
    nlohmann::ordered_json failures = nlohmann::ordered_json::array();
    for (const auto& failure : report.failed) failures.push_back({{"path", failure.path}, {"error", failure.message}});
    nlohmann::ordered_json document = {
        {"imported", report.imported}, {"skipped", report.skipped}, {"failed", failures}};
    if (interrupted) document["interrupted"] = true;
    context.print_json(document);
    return;
  }
  for (const auto& take : report.imported) {
    if (take["kind"] == "marker") {
      print_marker_take(context, take);
      continue;
    }
    *context.out << "imported take " << take["take"].get<int64_t>() << ": " << take["name"].get<std::string>() << " ("
                 << take["frames"].get<int>() << " frames at " << take["frame_rate"].get<double>() << " fps, "
                 << take["joints"].get<int>() << " joints; unit " << take["unit"].get<std::string>() << ")";
    if (take.contains("clips")) *context.out << ", " << take["clips"].get<size_t>() << " clips by " << segment;
    *context.out << '\n';
  }
  for (const auto& skip : report.skipped) {
    *context.out << "skipped " << skip["path"].get<std::string>() << ": " << skip["reason"].get<std::string>() << '\n';
  }
  for (const auto& failure : report.failed) context.error(failure.message);
  *context.out << report.imported.size() << " imported, " << report.skipped.size() << " skipped, "
               << report.failed.size() << " failed\n";
}

int run_import(const Context& context, const ImportCommandOptions& options) {
  // import bag DIR: a BagIt bag made by export bag (docs/archival.md).
  if (options.paths.size() == 2 && options.paths[0] == "bag" && !std::filesystem::exists("bag")) {
    return import_bag(context, options.paths[1]);
  }
  workflow::ImportFileOptions file_options;
  if (!options.unit.empty()) {
    auto unit = parse_length_unit(options.unit);
    if (!unit) {
      context.error("import --unit: " + unit.error().message);
      return kExitUsage;
    }
    file_options.read.unit = *unit;
  }
  if (options.paths.empty() && options.manifest.empty()) {
    context.error("import: give files or folders to import, or --manifest FILE.csv");
    return kExitUsage;
  }
  const bool max_gap_given = options.max_gap != nullptr && options.max_gap->count() > 0;
  if (options.no_fill && (max_gap_given || !options.marker_set.empty())) {
    context.error("import: --no-fill keeps every gap; --max-gap and --markerset apply to filling them");
    return kExitUsage;
  }
  const workflow::ImportRequest request{{options.paths.begin(), options.paths.end()},
                                        options.manifest,
                                        options.fields,
                                        options.performers,
                                        options.tags,
                                        options.take_tags};
  auto plan = workflow::plan_import(request);
  if (!plan) {
    context.error(plan.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  if (!options.asf.empty()) file_options.asf = options.asf;
  if (!options.segment.empty()) file_options.segment = parse_segment_method(options.segment);
  file_options.markers.fill = !options.no_fill;
  if (max_gap_given) file_options.markers.max_gap_s = options.max_gap_s;
  file_options.markers.marker_set = options.marker_set;
  file_options.keep_going = [](std::string_view) { return g_interrupted == 0; };

  g_interrupted = 0;
  auto previous_handler = std::signal(SIGINT, on_interrupt);
  ImportReport report;
  report.failed = plan->failures;
  Progress progress("importing", plan->items.size());
  for (size_t done = 0; done < plan->items.size() && !g_interrupted; ++done) {
    const workflow::ImportItem& item = plan->items[done];
    progress.update(done, item.path.filename().string());
    record(context, item, workflow::import_file(*library, item, file_options), report);
  }
  progress.finish();
  std::signal(SIGINT, previous_handler);
  const bool interrupted = g_interrupted != 0;
  print_report(context, report, options.segment, interrupted);
  if (interrupted) {
    context.error("interrupted: the file being imported was rolled back; the ones before it are kept");
    return 130;
  }
  return report.failed.empty() ? kExitOk : kExitFailure;
}

// What `help import` says after the options.
constexpr const char* kImportFooter =
    "Each file is one transaction: a file that fails leaves the library as it was, the others are still\n"
    "imported (exit status 1 if any failed). The same bytes imported twice are skipped.\n"
    "A C3D or Qualisys TSV file becomes a marker take: its gaps filled (every filled sample marked filled) unless\n"
    "--no-fill; solve it into a skeleton take with 'motionwave solve take ID'.\n"
    "Examples:\n"
    "  motionwave import data/bvh/cmu05 --dance \"Modern dance study\" --genre modern --performer \"CMU subject 5\"\n"
    "  motionwave import data/amc/cmu86/86_01.amc --performer \"CMU subject 86\" --licence \"CMU terms\"\n"
    "  motionwave import walk.bvh --unit cmu --tag walk --tag demo --take-tag rehearsal\n"
    "  motionwave import --manifest catalogue.csv --json\n"
    "  motionwave import data/bvh/cmu05 --dance \"Modern dance study\" --performance \"study ensemble\"\n"
    "  motionwave import data/amc/cmu86 --segment ppca\n"
    "  motionwave import data/c3d/Qualisys.c3d --dance \"Gait study\" --max-gap 0.1\n"
    "  motionwave import session.c3d --markerset cast --performer \"Dancer 2\"\n"
    "  motionwave import data/c3d/Vicon.c3d --no-fill\n"
    "  motionwave import bag bags/bean-setting     # a bag from export bag, validated first\n"
    "  motionwave import solo.bvh --dance Bolero --music-title Bolero --music-composer \"Maurice Ravel\" \\\n"
    "      --rights-holder \"Leeds University\" --accession LU-1998-004 --field collection=\"Spring gala\"";

// The options of marker files (C3D, Qualisys TSV): how their gaps are filled (workflow/marker_import.h).
void add_marker_options(CLI::App* import, ImportCommandOptions& options) {
  options.max_gap = import->add_option(
      "--max-gap", options.max_gap_s,
      "Marker files: fill gaps up to this many seconds by a spline (default 0.25); longer ones from the "
      "marker's rigid cluster when a marker set is known");
  options.max_gap->check(CLI::NonNegativeNumber)->type_name("SECONDS");
  import
      ->add_option("--markerset", options.marker_set,
                   "Marker files: the marker set whose clusters fill longer gaps, a shipped set's name or a JSON file "
                   "(default: the shipped set the labels match, else spline only)")
      ->type_name("NAME|FILE");
  import->add_flag("--no-fill", options.no_fill, "Marker files: keep every gap as missing");
}

}  // namespace

void add_import_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ImportCommandOptions>();
  CLI::App* import = app.add_subcommand(
      "import", "Import BVH, ASF/AMC, C3D and Qualisys TSV files or folders with their catalogue data");
  import->add_option("paths", options->paths,
                     "Files or folders (recursive: .bvh, .amc with its .asf, .c3d and .tsv marker files)");
  auto add_field = [&](const std::string& flag, const std::string& column, const std::string& help) {
    import->add_option(flag, options->fields[column], help);
  };
  add_field("--dance", "dance", "The dance's title (found or created)");
  add_field("--genre", "genre", "The dance's genre");
  add_field("--choreographer", "choreographer", "The dance's choreographer");
  add_field("--tradition", "tradition", "The dance's tradition or school");
  add_field("--dance-notes", "dance_notes", "Notes about the dance");
  import->add_option("--performer", options->performers, "A performer (repeat for several)");
  import->add_option("--tag", options->tags, "A tag for the dance (repeat for several)");
  import->add_option("--take-tag", options->take_tags, "A tag for each imported take itself (repeat for several)");
  add_field("--date", "date", "Capture date, YYYY-MM-DD (or YYYY-MM, YYYY)");
  add_field("--place", "place", "Where it was captured");
  add_field("--capture-system", "capture_system", "The capture system, e.g. \"Vicon MX, 12 cameras\"");
  add_field("--licence", "licence", "Licence and provenance of the data");
  add_field("--notes", "notes", "Notes about this capture session");
  add_field("--performance", "performance",
            "The performance each take joins, by name (created when absent; see 'motionwave help performance')");
  add_field("--performance-offset", "performance_offset", "With --performance: the takes' start in it (0.5s, 500ms)");
  // The archive fields (docs/archival.md), one flag per manifest column: --music-title, --rights-holder, ...
  for (const workflow::ArchiveColumn& column : workflow::archive_columns()) {
    std::string flag = "--" + std::string(column.column);
    std::replace(flag.begin(), flag.end(), '_', '-');
    add_field(flag, std::string(column.column),
              std::string("Archive field: the ") + (column.of_dance ? "dance's " : "take's ") +
                  std::string(column.field) + (column.list ? " (several separated by ';')" : ""));
  }
  add_field("--source", "source", "Where the files came from (default: each file's absolute path)");
  import->add_option("--field", options->local_fields, "A field of the archive's own, NAME=VALUE (repeat)")
      ->type_name("NAME=VALUE");
  import
      ->add_option("--manifest", options->manifest, "CSV with a 'path' column and a column per field (see docs/cli.md)")
      ->type_name("FILE.csv");
  import->add_option("--unit", options->unit, "Length unit of BVH files: m, cm, mm, inch or cmu (default: inferred)");
  import->add_option("--asf", options->asf, "The ASF skeleton for .amc files (default: the .asf beside them)");
  add_marker_options(import, *options);
  import
      ->add_option("--segment", options->segment,
                   "Segment each imported take into clips with this method (energy, ppca or partition, default "
                   "parameters)")
      ->check(CLI::IsMember(segment_method_names()))
      ->type_name("METHOD");
  import->footer(kImportFooter);
  commands.push_back({import, [&context, options] {
                        // Flags never given leave empty strings in the map; drop them so manifest rows see them unset.
                        ImportCommandOptions effective = *options;
                        for (auto it = effective.fields.begin(); it != effective.fields.end();) {
                          it = it->second.empty() ? effective.fields.erase(it) : std::next(it);
                        }
                        for (const std::string& given : options->local_fields) {
                          const size_t equals = given.find('=');
                          const std::string name =
                              equals == std::string::npos ? "" : workflow::local_field_name(given.substr(0, equals));
                          if (name.empty() || equals + 1 >= given.size()) {
                            context.error("import: --field " + given + ": expected NAME=VALUE (collection=Gala)");
                            return kExitUsage;
                          }
                          effective.fields[name] = given.substr(equals + 1);
                        }
                        return run_import(context, effective);
                      }});
}

}  // namespace mw::cli

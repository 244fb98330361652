// `motionwave import PATH... [metadata options] [--manifest FILE.csv] [--unit U]`.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/manifest.h"
#include "cli/progress.h"
#include "cli/segment_command.h"
#include "db/sha256.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"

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
  std::string segment;  // --segment METHOD: segment each imported take
};

// One file to import, with the catalogue fields that apply to it.
struct ImportItem {
  std::filesystem::path path;
  std::map<std::string, std::string> fields;
  std::vector<std::string> performers;
  std::vector<std::string> tags;
  std::string origin;  // "manifest.csv:4" for error messages, or empty
};

bool is_motion_file(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".bvh" || ext == ".amc";
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(';', start), text.size());
    std::string item = text.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) items.push_back(item);
    start = end + 1;
  }
  return items;
}

std::string field(const ImportItem& item, const std::string& name) {
  const auto found = item.fields.find(name);
  return found == item.fields.end() ? std::string() : found->second;
}

TakeMetadata metadata_for(const ImportItem& item) {
  TakeMetadata metadata;
  metadata.dance.title = field(item, "dance");
  metadata.dance.genre = field(item, "genre");
  metadata.dance.choreographer = field(item, "choreographer");
  metadata.dance.tradition = field(item, "tradition");
  metadata.dance.notes = field(item, "dance_notes");
  metadata.dance.tags = item.tags;
  metadata.performers = item.performers;
  metadata.date = field(item, "date");
  metadata.place = field(item, "place");
  metadata.capture_system = field(item, "capture_system");
  metadata.licence = field(item, "licence");
  metadata.notes = field(item, "notes");
  return metadata;
}

// Expands folders (recursively, .bvh and .amc files in name order) into items that share the folder's fields.
void expand(const ImportItem& item, std::vector<ImportItem>& items,
            std::vector<std::pair<std::string, std::string>>& missing) {
  std::error_code ec;
  if (std::filesystem::is_directory(item.path, ec)) {
    std::vector<std::filesystem::path> found;
    for (auto it = std::filesystem::recursive_directory_iterator(item.path, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file() && is_motion_file(it->path())) found.push_back(it->path());
    }
    std::sort(found.begin(), found.end());
    for (const auto& path : found) {
      ImportItem file = item;
      file.path = path;
      items.push_back(std::move(file));
    }
    return;
  }
  if (!std::filesystem::exists(item.path, ec)) {
    missing.emplace_back(item.path.string(), (item.origin.empty() ? "" : item.origin + ": ") +
                                                 std::string("no such file or folder: ") + item.path.string());
    return;
  }
  items.push_back(item);
}

int run_import(const Context& context, const ImportCommandOptions& options) {
  ReadOptions read_options;
  if (!options.unit.empty()) {
    auto unit = parse_length_unit(options.unit);
    if (!unit) {
      context.error("import --unit: " + unit.error().message);
      return kExitUsage;
    }
    read_options.unit = *unit;
  }
  if (options.paths.empty() && options.manifest.empty()) {
    context.error("import: give files or folders to import, or --manifest FILE.csv");
    return kExitUsage;
  }

  ImportItem defaults;
  defaults.fields = options.fields;
  defaults.performers = options.performers;
  defaults.tags = options.tags;
  std::vector<ImportItem> items;
  std::vector<std::pair<std::string, std::string>> failed;  // path, error
  for (const std::string& path : options.paths) {
    ImportItem item = defaults;
    item.path = path;
    expand(item, items, failed);
  }
  if (!options.manifest.empty()) {
    auto rows = read_manifest(options.manifest);
    if (!rows) {
      context.error(rows.error().message);
      return kExitFailure;
    }
    for (const ManifestRow& row : *rows) {
      ImportItem item = defaults;
      item.path = row.path;
      item.origin = options.manifest + ":" + std::to_string(row.line);
      for (const auto& [name, value] : row.fields) {
        if (name == "performer") {
          item.performers = split_list(value);
        } else if (name == "tags") {
          item.tags = split_list(value);
        } else {
          item.fields[name] = value;
        }
      }
      expand(item, items, failed);
    }
  }

  auto library = context.open_library(OpenMode::must_exist);
  if (!library) return kExitFailure;
  const std::optional<SegmentMethod> segment_method =
      options.segment.empty() ? std::nullopt : parse_segment_method(options.segment);

  g_interrupted = 0;
  auto previous_handler = std::signal(SIGINT, on_interrupt);
  nlohmann::ordered_json imported = nlohmann::ordered_json::array();
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  Progress progress("importing", items.size());
  ImportOptions import_options;
  import_options.keep_going = [](std::string_view) { return g_interrupted == 0; };
  size_t done = 0;
  for (const ImportItem& item : items) {
    if (g_interrupted) break;
    progress.update(done, item.path.filename().string());
    const std::string path = item.path.string();
    auto fail = [&](const std::string& message) {
      failed.emplace_back(path, (item.origin.empty() ? "" : item.origin + ": ") + message);
    };
    auto bytes = read_file_bytes(item.path);
    if (!bytes) {
      fail(bytes.error().message);
      ++done;
      continue;
    }
    // The same bytes imported before: skip without parsing.
    auto sha = sha256_hex(*bytes);
    if (sha) {
      auto existing = library->find_take_by_sha256(*sha);
      if (existing && existing->has_value()) {
        skipped.push_back(
            {{"path", path}, {"reason", "same bytes as take " + std::to_string(**existing)}, {"take", **existing}});
        ++done;
        continue;
      }
    }
    ReadOptions item_read = read_options;
    if (const std::string unit_text = field(item, "unit"); !unit_text.empty()) {
      auto unit = parse_length_unit(unit_text);
      if (!unit) {
        fail(unit.error().message);
        ++done;
        continue;
      }
      item_read.unit = *unit;
    }
    Result<ParsedMotion> parsed = Error{};
    std::string asf_name;
    std::string asf_kept;
    std::string ext = item.path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".amc") {
      std::optional<std::filesystem::path> asf;
      if (const std::string a = field(item, "asf"); !a.empty()) asf = a;
      if (!options.asf.empty()) asf = options.asf;
      if (!asf) {
        auto found = find_asf_for(item.path);
        if (!found) {
          fail(found.error().message);
          ++done;
          continue;
        }
        asf = *found;
      }
      auto asf_bytes = read_file_bytes(*asf);
      if (!asf_bytes) {
        fail(asf_bytes.error().message);
        ++done;
        continue;
      }
      parsed = read_asf_amc(*asf_bytes, asf->string(), *bytes, path, item_read);
      // The ASF is archived with the take, byte for byte, as the AMC is.
      asf_name = asf->filename().string();
      asf_kept = std::move(*asf_bytes);
    } else {
      parsed = read_bvh(*bytes, path, item_read);
    }
    if (!parsed) {
      fail(parsed.error().message);
      ++done;
      continue;
    }
    import_options.companion_files.clear();
    if (!asf_name.empty()) import_options.companion_files.push_back({asf_name, asf_kept});
    auto result =
        library->import_take(metadata_for(item), item.path.filename().string(), *bytes, *parsed, import_options);
    ++done;
    if (!result) {
      fail(result.error().message);
      continue;
    }
    if (result->outcome == ImportOutcome::skipped) {
      skipped.push_back({{"path", path},
                         {"reason", "same bytes as take " + std::to_string(result->take_id)},
                         {"take", result->take_id}});
      continue;
    }
    for (const std::string& warning : result->warnings) context.error("warning: " + path + ": " + warning);
    imported.push_back({{"take", result->take_id},
                        {"name", item.path.filename().string()},
                        {"path", path},
                        {"frames", parsed->motion.frame_count},
                        {"frame_rate", parsed->motion.frame_rate},
                        {"joints", parsed->skeleton.joint_count()},
                        {"unit", parsed->unit_source}});
    if (segment_method) {
      // A second transaction: if it fails, the take stays imported without clips and the failure is reported.
      auto segmented = [&]() -> Result<SegmentedTake> {
        auto take = library->get_take(result->take_id);
        if (!take) return take.error();
        return segment_take_into_clips(*library, *take, *parsed, default_segment_options(*segment_method), false);
      }();
      if (!segmented) {
        fail("take " + std::to_string(result->take_id) +
             " imported, but segmenting it failed: " + segmented.error().message);
      } else {
        imported.back()["clips"] = segmented->clip_ids.size();
      }
    }
  }
  progress.finish();
  std::signal(SIGINT, previous_handler);
  const bool interrupted = g_interrupted != 0;

  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  for (const auto& [path, error] : failed) failures.push_back({{"path", path}, {"error", error}});
  if (context.json) {
    nlohmann::ordered_json document = {{"imported", imported}, {"skipped", skipped}, {"failed", failures}};
    if (interrupted) document["interrupted"] = true;
    context.print_json(document);
  } else {
    for (const auto& take : imported) {
      *context.out << "imported take " << take["take"].get<int64_t>() << ": " << take["name"].get<std::string>() << " ("
                   << take["frames"].get<int>() << " frames at " << take["frame_rate"].get<double>() << " fps, "
                   << take["joints"].get<int>() << " joints; unit " << take["unit"].get<std::string>() << ")";
      if (take.contains("clips"))
        *context.out << ", " << take["clips"].get<size_t>() << " clips by " << options.segment;
      *context.out << '\n';
    }
    for (const auto& skip : skipped) {
      *context.out << "skipped " << skip["path"].get<std::string>() << ": " << skip["reason"].get<std::string>()
                   << '\n';
    }
    for (const auto& [path, error] : failed) context.error(error);
    *context.out << imported.size() << " imported, " << skipped.size() << " skipped, " << failed.size() << " failed\n";
  }
  if (interrupted) {
    context.error("interrupted: the file being imported was rolled back; the ones before it are kept");
    return 130;
  }
  return failed.empty() ? kExitOk : kExitFailure;
}

}  // namespace

void add_import_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ImportCommandOptions>();
  CLI::App* import = app.add_subcommand("import", "Import BVH and ASF/AMC files or folders with their catalogue data");
  import->add_option("paths", options->paths, "Files or folders (recursive: .bvh, .amc with its .asf)");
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
  add_field("--date", "date", "Capture date, YYYY-MM-DD (or YYYY-MM, YYYY)");
  add_field("--place", "place", "Where it was captured");
  add_field("--capture-system", "capture_system", "The capture system, e.g. \"Vicon MX, 12 cameras\"");
  add_field("--licence", "licence", "Licence and provenance of the data");
  add_field("--notes", "notes", "Notes about this capture session");
  import
      ->add_option("--manifest", options->manifest, "CSV with a 'path' column and a column per field (see docs/cli.md)")
      ->type_name("FILE.csv");
  import->add_option("--unit", options->unit, "Length unit of BVH files: m, cm, mm, inch or cmu (default: inferred)");
  import->add_option("--asf", options->asf, "The ASF skeleton for .amc files (default: the .asf beside them)");
  import
      ->add_option("--segment", options->segment,
                   "Segment each imported take into clips with this method (energy or ppca, default parameters)")
      ->check(CLI::IsMember({"energy", "ppca"}))
      ->type_name("METHOD");
  import->footer(
      "Each file is one transaction: a file that fails leaves the library as it was, the others are still\n"
      "imported (exit status 1 if any failed). The same bytes imported twice are skipped.\n"
      "Examples:\n"
      "  motionwave import data/bvh/cmu05 --dance \"Modern dance study\" --genre modern --performer \"CMU subject 5\"\n"
      "  motionwave import data/amc/cmu86/86_01.amc --performer \"CMU subject 86\" --licence \"CMU terms\"\n"
      "  motionwave import walk.bvh --unit cmu --tag walk --tag demo\n"
      "  motionwave import --manifest catalogue.csv --json\n"
      "  motionwave import data/amc/cmu86 --segment ppca");
  commands.push_back({import, [&context, options] {
                        // Flags never given leave empty strings in the map; drop them so manifest rows see them unset.
                        ImportCommandOptions effective = *options;
                        for (auto it = effective.fields.begin(); it != effective.fields.end();) {
                          it = it->second.empty() ? effective.fields.erase(it) : std::next(it);
                        }
                        return run_import(context, effective);
                      }});
}

}  // namespace mw::cli

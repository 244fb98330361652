#include "workflow/import_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>

#include "db/sha256.h"
#include "motion/motion_file.h"
#include "motion/text_scan.h"
#include "workflow/manifest.h"
#include "workflow/segment_take.h"

namespace mw::workflow {
namespace {

// The kinds of the format table whose reader gives marker tracks, imported as marker takes.
bool gives_markers(const MotionFormat& format) { return format.kind == "C3D" || format.kind == "Qualisys TSV"; }

// A file a folder's import takes: one of a kind that gives a skeleton or marker tracks (motion/motion_file.h's
// table), not joint positions alone.
bool is_motion_file(const std::filesystem::path& path) {
  const MotionFormat* format = find_motion_format(path);
  return format != nullptr && (format->has_skeleton || gives_markers(*format));
}

// "BVH (.bvh), ASF/AMC (.amc), C3D (.c3d) or Qualisys TSV (.tsv)": what import reads.
std::string importable_format_list() {
  std::vector<std::string> names;
  for (const MotionFormat& format : motion_formats()) {
    if (format.has_skeleton || gives_markers(format)) {
      names.push_back(std::string(format.kind) + " (" + std::string(format.extension) + ")");
    }
  }
  std::string out;
  for (size_t k = 0; k < names.size(); ++k) out += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return out;
}

std::string field(const ImportItem& item, const std::string& name) {
  const auto found = item.fields.find(name);
  return found == item.fields.end() ? std::string() : found->second;
}

std::string with_origin(const ImportItem& item, const std::string& message) {
  return (item.origin.empty() ? "" : item.origin + ": ") + message;
}

// Expands folders (recursively, .bvh and .amc files in name order) into items that share the folder's fields.
void expand(const ImportItem& item, ImportPlan& plan) {
  std::error_code ec;
  if (std::filesystem::is_directory(item.path, ec)) {
    std::vector<std::filesystem::path> found;
    std::vector<std::filesystem::path> others;
    for (auto it = std::filesystem::recursive_directory_iterator(item.path, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (!it->is_regular_file()) continue;
      (is_motion_file(it->path()) ? found : others).push_back(it->path());
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) {
      // A folder that yields nothing is a failure, not "0 imported": say what it held and what is read.
      std::sort(others.begin(), others.end());
      std::string held = others.empty() ? "no files"
                                        : std::to_string(others.size()) + " file(s) of other kinds, such as " +
                                              others.front().filename().string();
      plan.failures.push_back(
          {item.path.string(), with_origin(item, item.path.string() + ": no motion file to import (" + held +
                                                     "); import reads " + importable_format_list())});
      return;
    }
    for (const auto& path : found) {
      ImportItem file = item;
      file.path = path;
      plan.items.push_back(std::move(file));
    }
    return;
  }
  if (!std::filesystem::exists(item.path, ec)) {
    plan.failures.push_back({item.path.string(), with_origin(item, "no such file or folder: " + item.path.string())});
    return;
  }
  plan.items.push_back(item);
}

// The motion read from an item's bytes through the front door (motion/motion_file.h), with every file it was
// read from (an AMC's ASF too, kept with the take byte for byte).
Result<MotionFile> read_item(const ImportItem& item, std::string bytes, const ImportFileOptions& options) {
  ReadOptions read = options.read;
  if (const std::string unit_text = field(item, "unit"); !unit_text.empty()) {
    MW_ASSIGN_OR_RETURN(read.unit, parse_length_unit(unit_text));
  }
  std::optional<std::filesystem::path> companion;
  if (const std::string a = field(item, "asf"); !a.empty()) companion = a;
  if (options.asf) companion = options.asf;
  MW_ASSIGN_OR_RETURN(MotionFile file, read_motion_file(item.path, std::move(bytes), read, companion));
  if (!file.motion && !file.markers) {
    return Error{item.path.string() + ": a " + std::string(file.kind) +
                     " file holds joint positions only, no skeleton, so it is not imported as a take; import " +
                     importable_format_list(),
                 ErrorKind::Invalid};
  }
  return file;
}

// The item's performance_offset: seconds ("0.5", "0.5s", "500ms"), 0 when not given.
Result<double> performance_offset(const ImportItem& item) {
  const std::string given = field(item, "performance_offset");
  std::string_view text = given;
  if (text.empty()) return 0.0;
  double scale = 1.0;
  if (text.ends_with("ms")) {
    text.remove_suffix(2);
    scale = 0.001;
  } else if (text.ends_with("s")) {
    text.remove_suffix(1);
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) || value < 0) {
    return Error{item.path.string() + ": performance_offset \"" + given +
                     "\" is not a time from the performance's start (0.5, 0.5s or 500ms)",
                 ErrorKind::Invalid};
  }
  if (field(item, "performance").empty()) {
    return Error{item.path.string() +
                     ": performance_offset (--performance-offset) is given without a performance (--performance) to "
                     "start in",
                 ErrorKind::Invalid};
  }
  return value * scale;
}

}  // namespace

Result<ImportPlan> plan_import(const ImportRequest& request) {
  ImportItem defaults;
  defaults.fields = request.fields;
  defaults.performers = request.performers;
  defaults.tags = request.tags;
  defaults.take_tags = request.take_tags;
  ImportPlan plan;
  for (const std::filesystem::path& path : request.paths) {
    ImportItem item = defaults;
    item.path = path;
    expand(item, plan);
  }
  if (request.manifest.empty()) return plan;
  MW_ASSIGN_OR_RETURN(const std::vector<ManifestRow> rows, read_manifest(request.manifest));
  for (const ManifestRow& row : rows) {
    ImportItem item = defaults;
    item.path = row.path;
    item.origin = request.manifest.string() + ":" + std::to_string(row.line);
    for (const auto& [name, value] : row.fields) {
      if (name == "performer") {
        item.performers = split_list(value);
      } else if (name == "tags") {
        item.tags = split_list(value);
      } else if (name == "take_tags") {
        item.take_tags = split_list(value);
      } else {
        item.fields[name] = value;
      }
    }
    expand(item, plan);
  }
  return plan;
}

namespace {

// Where a companion file was read from: the ASF named by the row or the option, else the one beside the file.
std::string companion_path(const ImportItem& item, const ImportFileOptions& options, const std::string& name) {
  std::filesystem::path path = item.path.parent_path() / name;
  if (const std::string asf = field(item, "asf"); !asf.empty()) path = asf;
  if (options.asf) path = *options.asf;
  return std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

TakeMetadata import_metadata(const ImportItem& item) {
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
  metadata.tags = item.take_tags;
  metadata.source_path = field(item, "source");
  if (metadata.source_path.empty())
    metadata.source_path = std::filesystem::absolute(item.path).lexically_normal().string();
  const auto& known = manifest_columns();
  for (const ArchiveColumn& column : archive_columns()) {
    const std::string value = field(item, std::string(column.column));
    if (value.empty()) continue;
    std::vector<RecordField>& fields = column.of_dance ? metadata.dance.fields : metadata.fields;
    for (const std::string& one : column.list ? split_list(value) : std::vector<std::string>{value}) {
      fields.push_back({std::string(column.field), one});
    }
  }
  // Every other column is the archive's own: a local field of the take.
  for (const auto& [name, value] : item.fields) {
    if (!value.empty() && std::find(known.begin(), known.end(), name) == known.end()) {
      metadata.fields.push_back({name, value});
    }
  }
  return metadata;
}

namespace {

// A marker file read: its gaps filled as the options say (the filled samples marked), stored as a marker take.
Result<ImportedFile> import_markers(Library& library, const ImportItem& item, MotionFile& read,
                                    const ImportOptions& import_options, const MarkerImportOptions& options,
                                    ImportedFile& out,
                                    const std::function<Result<ImportedFile>(int64_t take_id)>& skipped) {
  MarkerCapture& capture = *read.markers;
  MW_ASSIGN_OR_RETURN(const MarkerFill fill, fill_gaps_for_import(capture, options));
  const MarkerImport how{std::string(read.kind), fill.json()};
  MW_ASSIGN_OR_RETURN(const ImportResult result,
                      library.import_marker_take(import_metadata(item), out.name, read.files.front().bytes, capture,
                                                 how, import_options));
  if (result.outcome == ImportOutcome::Skipped) return skipped(result.take_id);
  out.outcome = result.outcome;
  out.take_id = result.take_id;
  out.frames = capture.frame_count;
  out.frame_rate = capture.frame_rate;
  out.marker_kind = read.kind;
  out.markers = capture.marker_count();
  out.fill = fill;
  out.warnings = result.warnings;
  return out;
}

}  // namespace

Result<ImportedFile> import_file(Library& library, const ImportItem& item, const ImportFileOptions& options) {
  auto fail = [&](const Error& error) { return Error{with_origin(item, error.message), error.kind}; };
  ImportedFile out;
  out.name = item.path.filename().string();
  const auto offset = performance_offset(item);
  if (!offset) return fail(offset.error());
  // A skipped take joins the row's performance all the same (unless it is in it already).
  const auto skipped = [&](int64_t take_id) -> Result<ImportedFile> {
    out.outcome = ImportOutcome::Skipped;
    out.take_id = take_id;
    if (const std::string name = field(item, "performance"); !name.empty()) {
      if (auto joined = library.join_performance(name, {take_id, *offset}); !joined) return fail(joined.error());
    }
    return out;
  };
  auto bytes = read_file_bytes(item.path);
  if (!bytes) return fail(bytes.error());
  // The same bytes imported before: skip without parsing.
  if (auto sha = sha256_hex(*bytes)) {
    auto existing = library.find_take_by_sha256(*sha);
    if (existing && existing->has_value()) return skipped(**existing);
  }
  auto read = read_item(item, std::move(*bytes), options);
  if (!read) return fail(read.error());
  ImportOptions import_options;
  import_options.keep_going = options.keep_going;
  import_options.performance = field(item, "performance");
  import_options.performance_offset_s = *offset;
  for (size_t k = 1; k < read->files.size(); ++k) {
    import_options.companion_files.push_back(
        {read->files[k].name, read->files[k].bytes, companion_path(item, options, read->files[k].name)});
  }
  if (read->markers) {
    auto imported = import_markers(library, item, *read, import_options, options.markers, out, skipped);
    if (!imported) return fail(imported.error());
    return imported;
  }
  const ParsedMotion& parsed = *read->motion;
  auto result = library.import_take(import_metadata(item), out.name, read->files.front().bytes, parsed, import_options);
  if (!result) return fail(result.error());
  if (result->outcome == ImportOutcome::Skipped) return skipped(result->take_id);
  out.outcome = result->outcome;
  out.take_id = result->take_id;
  out.frames = parsed.motion.frame_count;
  out.frame_rate = parsed.motion.frame_rate;
  out.joints = parsed.skeleton.joint_count();
  out.unit = parsed.unit_source;
  out.unit_in_doubt = parsed.unit_in_doubt;
  out.warnings = std::move(result->warnings);
  if (options.segment) {
    // A second transaction: if it fails, the take stays imported without clips and the failure is reported.
    auto segmented = [&]() -> Result<SegmentedTake> {
      MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(result->take_id));
      return segment_take_into_clips(library, take, parsed, default_segment_options(*options.segment), false);
    }();
    if (segmented) {
      out.clips = segmented->clip_ids.size();
    } else {
      out.segment_error = segmented.error().message;
    }
  }
  return out;
}

}  // namespace mw::workflow

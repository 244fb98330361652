// import bag: a bag made by make_library_bag restored into a library, in one write transaction.
#include <map>
#include <nlohmann/json.hpp>

#include "laban/native_json.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/motion_file.h"
#include "motion/units.h"
#include "workflow/bag_export.h"
#include "workflow/marker_import.h"

namespace mw::workflow {
namespace {

using Json = nlohmann::json;

Error bad_bag(const std::string& what) { return Error{"the bag's catalogue.json: " + what, ErrorKind::Invalid}; }

// The payload file at `path`, or an error naming it.
Result<const std::string*> payload_file(const Bag& bag, const std::string& path) {
  const auto found = std::lower_bound(bag.payload.begin(), bag.payload.end(), path,
                                      [](const BagFile& file, const std::string& p) { return file.path < p; });
  if (found == bag.payload.end() || found->path != path) return bad_bag("names data/" + path + ", not in the bag");
  return &found->bytes;
}

std::vector<RecordField> fields_of(const Json& record) {
  std::vector<RecordField> fields;
  for (const Json& field : record.value("fields", Json::array())) {
    fields.push_back({field.value("name", ""), field.value("value", "")});
  }
  return fields;
}

TakeMetadata metadata_of(const Json& record, const Json& dance) {
  TakeMetadata m;
  if (dance.is_object()) {
    m.dance.title = dance.value("title", "");
    m.dance.genre = dance.value("genre", "");
    m.dance.choreographer = dance.value("choreographer", "");
    m.dance.tradition = dance.value("tradition", "");
    m.dance.notes = dance.value("notes", "");
    m.dance.tags = dance.value("tags", std::vector<std::string>{});
    m.dance.fields = fields_of(dance);
  }
  m.performers = record.value("performers", std::vector<std::string>{});
  m.date = record.value("date", "");
  m.place = record.value("place", "");
  m.capture_system = record.value("capture_system", "");
  m.licence = record.value("licence", "");
  m.notes = record.value("notes", "");
  m.tags = record.value("tags", std::vector<std::string>{});
  m.fields = fields_of(record);
  m.source_path = record.value("source_path", "");
  return m;
}

// The motion read again from the originals, as the source library read it (a unit given at import is given again).
Result<ParsedMotion> read_originals(const Json& record, const std::vector<StoredFile>& files) {
  ReadOptions options;
  if (record.value("unit_source", "").starts_with("given")) {
    const double scale = record.value("unit_scale", 1.0);
    for (const std::string_view name : {"m", "cm", "mm", "inch", "cmu"}) {
      const auto unit = parse_length_unit(name);
      if (unit && std::abs(metres_per_unit(*unit) - scale) < 1e-9 * scale) options.unit = *unit;
    }
  }
  const StoredFile& main = files.front();
  if (record.value("format", "") == "bvh") return read_bvh(main.bytes, main.name, options);
  if (files.size() < 2) return bad_bag(main.name + ": an AMC without its ASF");
  return read_asf_amc(files[1].bytes, files[1].name, main.bytes, main.name, options);
}

// A marker take's tracks read again from its original and gap-filled as the source library filled them (the
// record's gap_fill: whether it filled, the longest spline gap, the set it was given or detected).
Result<MarkerImport> read_marker_original(const Json& record, const StoredFile& main, MarkerCapture& capture) {
  MW_ASSIGN_OR_RETURN(MotionFile file, read_motion_file(main.name, main.bytes));
  if (!file.markers) return bad_bag(main.name + ": the record says a marker take, the file holds no markers");
  capture = std::move(*file.markers);
  const Json fill = record.value("gap_fill", Json::object());
  MarkerImportOptions options;
  options.fill = fill.value("filled", false);
  options.max_gap_s = fill.value("max_spline_gap_s", options.max_gap_s);
  if (fill.value("marker_set_source", "") == "given") options.marker_set = fill.value("marker_set", "");
  MW_ASSIGN_OR_RETURN(const MarkerFill filled, fill_gaps_for_import(capture, options));
  return MarkerImport{std::string(file.kind), filled.json()};
}

// "clip:7" -> "clip:12", "take:3:0-240" -> "take:9:0-240" through the maps; a file reference is kept.
Result<std::string> mapped_ref(const std::string& ref, const std::map<int64_t, int64_t>& takes,
                               const std::map<int64_t, int64_t>& clips) {
  const bool clip = ref.starts_with("clip:"), take = ref.starts_with("take:");
  if (!clip && !take) return ref;
  const size_t start = ref.find(':') + 1, end = std::min(ref.find(':', start), ref.size());
  const int64_t id = std::stoll(ref.substr(start, end - start));
  const auto& map = clip ? clips : takes;
  const auto found = map.find(id);
  if (found == map.end()) return bad_bag("a composition names " + ref + ", which is not in the bag");
  return ref.substr(0, start) + std::to_string(found->second) + ref.substr(end);
}

struct Restorer {
  Library& library;
  const Bag& bag;
  BagRestore result;
  std::map<int64_t, int64_t> takes, clips;

  // A skeleton take from its originals as the source library read them, a marker take from its file and gap filling.
  Result<ImportResult> import_files_of(const Json& record, const Json& dance, const std::vector<StoredFile>& files,
                                       const ImportOptions& options) {
    const TakeMetadata metadata = metadata_of(record, dance);
    if (record.value("kind", "skeleton") == "marker") {
      MarkerCapture capture;
      MW_ASSIGN_OR_RETURN(const MarkerImport how, read_marker_original(record, files.front(), capture));
      return library.import_marker_take(metadata, files.front().name, files.front().bytes, capture, how, options);
    }
    MW_ASSIGN_OR_RETURN(const ParsedMotion parsed, read_originals(record, files));
    return library.import_take(metadata, files.front().name, files.front().bytes, parsed, options);
  }

  Status restore_take(const Json& entry) {
    const Json& record = entry.at("record");
    std::vector<StoredFile> files;
    for (const Json& path : entry.at("files")) {
      MW_ASSIGN_OR_RETURN(const std::string* bytes, payload_file(bag, path.get<std::string>()));
      files.push_back({path.get<std::string>().substr(path.get<std::string>().rfind('/') + 1), *bytes});
    }
    if (files.empty()) return bad_bag("a take without files");
    ImportOptions options;
    for (size_t k = 1; k < files.size(); ++k) options.companion_files.push_back({files[k].name, files[k].bytes});
    MW_ASSIGN_OR_RETURN(const ImportResult imported, import_files_of(record, entry.at("dance"), files, options));
    const int64_t old_id = record.at("id");
    takes[old_id] = imported.take_id;
    const bool skipped = imported.outcome == ImportOutcome::Skipped;
    (skipped ? result.skipped_takes : result.takes)++;
    result.lines.push_back("take " + std::to_string(old_id) + " -> take " + std::to_string(imported.take_id) + " (" +
                           files.front().name + (skipped ? ", already in the library" : "") + ")");
    return {};
  }

  Status restore_clip(const Json& clip) {
    const int64_t take = takes.at(clip.at("take").get<int64_t>());
    ClipSpec spec{
        clip.at("begin_frame"), clip.at("end_frame"), clip.value("label", ""), clip.value("method", "manual"),
        clip.at("parameters").is_string() ? clip["parameters"].get<std::string>() : clip["parameters"].dump()};
    // The same clip of a take the library had already is that clip.
    MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> existing, library.list_clips(ClipFilter{take, {}, {}}));
    for (const ClipRecord& have : existing) {
      if (have.begin_frame == spec.begin_frame && have.end_frame == spec.end_frame && have.method == spec.method &&
          have.label == spec.label) {
        clips[clip.at("id")] = have.id;
        return {};
      }
    }
    MW_ASSIGN_OR_RETURN(const int64_t id, library.add_clip(take, spec));
    ClipEdit edit;
    edit.notes = clip.value("notes", "");
    edit.add_tags = clip.value("tags", std::vector<std::string>{});
    MW_TRY(library.edit_clip(id, edit));
    clips[clip.at("id")] = id;
    result.clips++;
    return {};
  }

  Status restore_score(const Json& entry) {
    const std::string owner = entry.at("owner");  // "take-3", "clip-7"
    const bool clip = owner.starts_with("clip-");
    const int64_t old_id = std::stoll(owner.substr(5));
    const auto& map = clip ? clips : takes;
    if (!map.count(old_id)) return bad_bag("a score of " + owner + ", which is not in the bag");
    MW_ASSIGN_OR_RETURN(const std::string* text, payload_file(bag, entry.at("native")));
    MW_ASSIGN_OR_RETURN(const Score score, read_native_json(*text, entry.at("native").get<std::string>()));
    const ScoreOwner mapped{clip ? ScoreOwner::Kind::Clip : ScoreOwner::Kind::Take, map.at(old_id)};
    MW_TRY(library.save_score(mapped, score, entry.value("source", "imported from a bag")));
    result.scores++;
    return {};
  }

  Status restore_composition(const Json& entry) {
    MW_ASSIGN_OR_RETURN(const std::string* text, payload_file(bag, entry.at("recipe")));
    nlohmann::ordered_json recipe = nlohmann::ordered_json::parse(*text, nullptr, false);
    if (recipe.is_discarded() || !recipe.contains("clips")) return bad_bag(entry.value("recipe", "") + ": no recipe");
    for (auto& step : recipe["clips"]) {
      MW_ASSIGN_OR_RETURN(step["ref"], mapped_ref(step.at("ref"), takes, clips));
    }
    std::vector<CompositionSource> pins;
    for (const Json& pin : entry.at("pins")) {
      CompositionSource source;
      source.position = pin.at("position");
      MW_ASSIGN_OR_RETURN(source.ref, mapped_ref(pin.at("ref"), takes, clips));
      source.take_id = takes.at(pin.at("take").get<int64_t>());
      if (!pin.at("clip").is_null() && clips.count(pin["clip"].get<int64_t>())) source.clip_id = clips[pin["clip"]];
      source.begin_frame = pin.at("begin_frame");
      source.end_frame = pin.at("end_frame");
      source.motion_sha256 = pin.at("motion_sha256");
      if (!pin.at("score_json").is_null()) source.score_json = pin["score_json"].get<std::string>();
      pins.push_back(std::move(source));
    }
    MW_ASSIGN_OR_RETURN(const int64_t id,
                        library.save_composition(entry.at("name").get<std::string>(), recipe.dump(), pins));
    result.lines.push_back("composition " + std::to_string(entry.at("id").get<int64_t>()) + " -> composition " +
                           std::to_string(id) + " (" + entry.at("name").get<std::string>() + ")");
    result.compositions++;
    return {};
  }
};

Status restore_all(Restorer& restorer, const Json& catalogue) {
  for (const Json& take : catalogue.at("takes")) MW_TRY(restorer.restore_take(take));
  for (const Json& clip : catalogue.at("clips")) MW_TRY(restorer.restore_clip(clip));
  for (const Json& score : catalogue.at("scores")) MW_TRY(restorer.restore_score(score));
  for (const Json& composition : catalogue.at("compositions")) MW_TRY(restorer.restore_composition(composition));
  return {};
}

}  // namespace

Result<BagRestore> restore_library_bag(Library& library, const Bag& bag) {
  MW_ASSIGN_OR_RETURN(const std::string* text, payload_file(bag, "catalogue.json"));
  const Json catalogue = Json::parse(*text, nullptr, false);
  if (catalogue.is_discarded() || !catalogue.is_object() || catalogue.value("format", "") != "motionwave-bag") {
    return bad_bag("not a MotionWave bag's catalogue (\"format\": \"motionwave-bag\")");
  }
  if (catalogue.value("version", 0) != 1)
    return bad_bag("version " + catalogue.value("version", Json()).dump() + ", this MotionWave reads 1");
  Restorer restorer{library, bag, {}, {}, {}};
  const Status status = library.write_transaction([&]() -> Status {
    try {
      return restore_all(restorer, catalogue);
    } catch (const std::exception& e) {  // a field of the wrong type or missing: nlohmann's at() and get<>()
      return bad_bag(e.what());
    }
  });
  if (!status) return status.error();
  return restorer.result;
}

}  // namespace mw::workflow

// Marker takes (the labelled marker tracks of an optical capture) and takes derived from other takes (a skeleton
// solved from markers): Library::import_marker_take, load_markers, add_derived_take, derived_from, derivations_of.
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/impl/take_import.h"
#include "db/library.h"
#include "db/marker_blob.h"
#include "motion/bvh.h"
#include "motion/text_scan.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

std::string marker_take_refusal(int64_t take_id, std::string_view source_kind, int marker_count) {
  const std::string id = std::to_string(take_id);
  return "take " + id + " is a marker take (" + std::string(source_kind) + ", " + std::to_string(marker_count) +
         (marker_count == 1 ? " marker" : " markers") + "): solve it first: motionwave solve take " + id;
}

namespace {

using nlohmann::json;

// What a reader must have given: markers, frames, a frame rate, arrays of the sizes the counts imply, and a finite
// position wherever a sample is present.
Status check_capture(const MarkerCapture& capture) {
  if (capture.marker_names.empty()) return Error{"markers: the capture has no markers"};
  if (capture.frame_count < 1) return Error{"markers: the capture has no frames"};
  if (const auto problem = frame_rate_problem(capture.frame_rate)) return Error{"markers: " + *problem};
  if (!capture.descriptions.empty() && capture.descriptions.size() != capture.marker_names.size()) {
    return Error{"markers: " + std::to_string(capture.descriptions.size()) + " descriptions for " +
                 std::to_string(capture.marker_names.size()) + " markers"};
  }
  const size_t samples = static_cast<size_t>(capture.frame_count) * capture.marker_names.size();
  if (capture.samples.size() != samples || capture.positions.size() != 3 * samples) {
    return Error{"markers: the tracks do not hold " + std::to_string(capture.frame_count) + " frames of " +
                 std::to_string(capture.marker_names.size()) + " markers"};
  }
  for (size_t i = 0; i < samples; ++i) {
    if (capture.samples[i] == MarkerSample::Missing) continue;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(capture.positions[3 * i + k])) {
        return Error{"markers: " + capture.marker_names[i % capture.marker_names.size()] + " at frame " +
                     std::to_string(i / capture.marker_names.size()) + " is not a finite position"};
      }
    }
  }
  for (size_t m = 0; m < capture.marker_names.size(); ++m) {
    MW_TRY(check_text("marker " + std::to_string(m) + " name", capture.marker_names[m]));
    if (!capture.descriptions.empty()) MW_TRY(check_text("marker description", capture.descriptions[m]));
  }
  for (const MarkerEvent& event : capture.events) {
    MW_TRY(check_text("event label", event.label));
    MW_TRY(check_text("event context", event.context));
    if (!std::isfinite(event.time_s)) return Error{"markers: event " + event.label + " has no finite time"};
  }
  return check_text("capture system", capture.system);
}

std::string markers_json(const MarkerCapture& capture) {
  json markers = json::array();
  for (size_t m = 0; m < capture.marker_names.size(); ++m) {
    markers.push_back({{"name", capture.marker_names[m]},
                       {"description", capture.descriptions.empty() ? std::string() : capture.descriptions[m]}});
  }
  return markers.dump();
}

std::string events_json(const std::vector<MarkerEvent>& events) {
  json out = json::array();
  for (const MarkerEvent& event : events) {
    out.push_back({{"label", event.label}, {"context", event.context}, {"time_s", event.time_s}});
  }
  return out.dump();
}

// A JSON object as the library stores it (canonical: keys sorted, no spaces); `what` names it in the error.
Result<std::string> canonical_object(std::string_view text, std::string_view what) {
  const json parsed = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_object()) return Error{std::string(what) + ": not a JSON object", ErrorKind::Invalid};
  return parsed.dump();
}

Status write_marker_track(sqlite3* db, int64_t take_id, const MarkerCapture& capture, const MarkerImport& how,
                          const std::string& gap_fill, std::string_view blob) {
  MW_ASSIGN_OR_RETURN(
      Statement insert,
      Statement::prepare(db,
                         "INSERT INTO marker_track (take_id, source_kind, format_version, frame_count, marker_count, "
                         "markers, data, events, gap_fill, system, source_up_axis, first_frame, "
                         "analog_channel_count) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)"));
  insert.bind(1, take_id).bind(2, how.source_kind).bind(3, static_cast<int64_t>(kMarkerBlobVersion));
  insert.bind(4, capture.frame_count).bind(5, capture.marker_count()).bind(6, markers_json(capture));
  insert.bind_blob_static(7, blob).bind(8, events_json(capture.events)).bind(9, gap_fill);
  insert.bind(10, capture.system).bind(11, capture.source_up_axis).bind(12, capture.first_frame);
  insert.bind(13, capture.analog_channel_count);
  return insert.run();
}

// The take row's columns and the tracks of a marker take; `capture` and `how` must outlive the import.
Status prepare_marker_take(const MarkerCapture& capture, const MarkerImport& how, PreparedTake& take) {
  auto blob = std::make_shared<std::string>();
  MW_ASSIGN_OR_RETURN(*blob, encode_marker_blob(capture));
  MW_ASSIGN_OR_RETURN(const std::string gap_fill, canonical_object(how.gap_fill_json, "gap-fill settings"));
  take.kind = TakeKind::Marker;
  take.frame_rate = capture.frame_rate;
  take.frame_count = capture.frame_count;
  take.joint_count = 0;
  take.height_m = 0.0;  // no skeleton to stand
  const std::string extension = lower_extension(take.originals.front().name);
  take.source_format = extension.empty() ? to_lower_ascii(how.source_kind) : extension.substr(1);
  take.unit_scale = 1.0;
  take.unit_source = "metres (converted by the " + how.source_kind + " reader)";
  take.write_tracks = [&capture, &how, blob, gap_fill](sqlite3* db, int64_t take_id,
                                                       const ImportStage& stage) -> Status {
    MW_TRY(stage("markers"));
    return write_marker_track(db, take_id, capture, how, gap_fill, *blob);
  };
  return {};
}

}  // namespace

Result<ImportResult> Library::import_marker_take(const TakeMetadata& metadata, std::string_view source_name,
                                                 std::string_view original_bytes, const MarkerCapture& capture,
                                                 const MarkerImport& how, const ImportOptions& options) {
  return impl_->run([&]() -> Result<ImportResult> {
    MW_TRY(impl_->require_writable());
    const std::string name = trim(source_name);
    if (name.empty()) return Error{"importing: the source name is empty"};
    const auto with_name = [&](const Error& error) { return with_context("importing " + name + ": ", error); };
    if (auto status = check_text("source name", name); !status) return with_name(status.error());
    if (how.source_kind.empty()) return with_name(Error{"the kind of marker file is not given"});
    if (auto status = check_capture(capture); !status) return with_name(status.error());
    auto take = prepare_files(metadata, name, original_bytes, options);
    if (!take) return with_name(take.error());
    auto result = import_prepared(impl_->db, *take, options,
                                  [&](PreparedTake& prepared) { return prepare_marker_take(capture, how, prepared); });
    if (!result) return with_name(result.error());
    return result;
  });
}

namespace {

Result<std::vector<MarkerEvent>> read_events(std::string_view text) {
  const json events = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!events.is_array()) return Error{"the events are not a JSON array"};
  std::vector<MarkerEvent> out;
  for (const json& event : events) {
    if (!event.is_object() || !event.value("label", json()).is_string() || !event.value("time_s", json()).is_number())
      return Error{"an event has no label or time"};
    out.push_back(
        {event["label"].get<std::string>(), event.value("context", std::string()), event["time_s"].get<double>()});
  }
  return out;
}

// The capture's names and descriptions from marker_track.markers, one per marker of the blob.
Status read_marker_names(std::string_view text, int marker_count, MarkerCapture& capture) {
  const json markers = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!markers.is_array() || static_cast<int>(markers.size()) != marker_count) {
    return Error{"the marker names are not " + std::to_string(marker_count) + " JSON objects"};
  }
  for (const json& marker : markers) {
    if (!marker.is_object() || !marker.value("name", json()).is_string()) return Error{"a marker has no name"};
    capture.marker_names.push_back(marker["name"].get<std::string>());
    capture.descriptions.push_back(marker.value("description", std::string()));
  }
  return {};
}

// A marker_track row (selected as load_markers selects it, from column 3 on) decoded and checked against its take.
Result<StoredMarkers> decode_marker_row(const Statement& row, int64_t frame_count, double frame_rate) {
  StoredMarkers stored;
  stored.source_kind = row.text(3);
  MW_ASSIGN_OR_RETURN(MarkerTracks tracks, decode_marker_blob(row.blob(7)));
  if (tracks.frame_count != frame_count || tracks.frame_count != row.int64(4) || tracks.marker_count != row.int64(5) ||
      tracks.frame_rate != frame_rate) {
    return Error{"the marker blob's " + std::to_string(tracks.frame_count) + " frames x " +
                 std::to_string(tracks.marker_count) + " markers do not match the record"};
  }
  MarkerCapture& capture = stored.capture;
  MW_TRY(read_marker_names(row.text(6), tracks.marker_count, capture));
  MW_ASSIGN_OR_RETURN(capture.events, read_events(row.text(8)));
  stored.gap_fill_json = row.text(9);
  capture.system = row.text(10);
  capture.source_up_axis = row.text(11);
  capture.first_frame = static_cast<int>(row.int64(12));
  capture.analog_channel_count = static_cast<int>(row.int64(13));
  capture.frame_rate = tracks.frame_rate;
  capture.frame_count = tracks.frame_count;
  capture.positions = std::move(tracks.positions);
  capture.residuals_m = std::move(tracks.residuals_m);
  capture.samples = std::move(tracks.samples);
  return stored;
}

}  // namespace

Result<StoredMarkers> Library::load_markers(int64_t take_id) const {
  return impl_->run([&]() -> Result<StoredMarkers> {
    const std::string where = "take " + std::to_string(take_id) + ": ";
    const auto decode = [&](const Statement& row) -> Result<StoredMarkers> {
      if (row.text(0) != "marker") {
        return Error{"take " + std::to_string(take_id) + " is a skeleton take: it has no marker tracks",
                     ErrorKind::Conflict};
      }
      if (row.is_null(3)) return Error{where + "the marker tracks are missing"};
      auto stored = decode_marker_row(row, row.int64(1), row.real(2));
      if (!stored) return with_context(where, stored.error());
      return stored;
    };
    return get_row<StoredMarkers>(
        impl_->db,
        "SELECT t.kind, t.frame_count, t.frame_rate, m.source_kind, m.frame_count, m.marker_count, m.markers, "
        "m.data, m.events, m.gap_fill, m.system, m.source_up_axis, m.first_frame, m.analog_channel_count FROM take "
        "t LEFT JOIN marker_track m ON m.take_id = t.id WHERE t.id = ?1",
        take_id, no_take_with_id(take_id), decode);
  });
}

namespace {

// The derived take's catalogue record: its source's, but the accession (which names the source's item).
TakeMetadata derived_metadata(const TakeRecord& source) {
  TakeMetadata meta;
  meta.dance.title = source.dance_title;
  meta.performers = source.performers;
  meta.date = source.date;
  meta.place = source.place;
  meta.capture_system = source.capture_system;
  meta.licence = source.licence;
  meta.notes = source.notes;
  meta.tags = source.tags;
  for (const RecordField& field : source.fields) {
    if (field.name != "accession") meta.fields.push_back(field);
  }
  return meta;
}

Status write_derivation(sqlite3* db, int64_t take_id, int64_t source_take_id, std::string_view method,
                        const std::string& parameters, const std::string& report) {
  MW_ASSIGN_OR_RETURN(Statement insert,
                      Statement::prepare(db,
                                         "INSERT INTO take_derivation (take_id, source_take_id, method, parameters, "
                                         "report) VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert.bind(1, take_id).bind(2, source_take_id).bind(3, method).bind(4, parameters).bind(5, report);
  return insert.run();
}

}  // namespace

Result<ImportResult> Library::add_derived_take(int64_t source_take_id, const ParsedMotion& derived,
                                               std::string_view parameters_json, std::string_view report_json,
                                               std::string_view method) {
  return impl_->run([&]() -> Result<ImportResult> {
    MW_TRY(impl_->require_writable());
    const std::string where = "deriving a take from take " + std::to_string(source_take_id) + ": ";
    const auto fail = [&](const Error& error) { return with_context(where, error); };
    if (method.empty()) return fail(Error{"the method is empty", ErrorKind::Invalid});
    if (auto status = check_text("method", method); !status) return fail(status.error());
    auto parameters = canonical_object(parameters_json, "parameters");
    if (!parameters) return fail(parameters.error());
    auto report = canonical_object(report_json, "report");
    if (!report) return fail(report.error());
    if (auto status = check_parsed(derived); !status) return fail(status.error());
    auto source = get_take_record(impl_->db, source_take_id);
    if (!source) return fail(source.error());
    const std::string stem = std::filesystem::path(source->source_name).stem().string();
    const std::string name = stem + (method == kMarkerSolveMethod ? ".solved" : "." + std::string(method)) + ".bvh";
    const std::string bvh = write_bvh(derived.skeleton, derived.motion);
    auto take = prepare_files(derived_metadata(*source), name, bvh, {});
    if (!take) return fail(take.error());
    const std::string unit_source =
        derived.unit_source.empty()
            ? "derived from take " + std::to_string(source_take_id) + " (" + std::string(method) + ")"
            : derived.unit_source;
    const auto encode = [&](PreparedTake& prepared) -> Status {
      MW_TRY(prepare_skeleton_take(derived, prepared));
      prepared.source_format = "bvh";  // its original is the BVH written from it
      prepared.unit_source = unit_source;
      return {};
    };
    const auto link = [&](int64_t take_id) {
      return write_derivation(impl_->db, take_id, source_take_id, method, *parameters, *report);
    };
    auto result = import_prepared(impl_->db, *take, {}, encode, link);
    if (!result) return fail(result.error());
    return result;
  });
}

namespace {

constexpr std::string_view kDerivationColumns =
    "SELECT take_id, source_take_id, method, parameters, report, created_at FROM take_derivation ";

TakeDerivation derivation_from_row(const Statement& s) {
  return TakeDerivation{s.int64(0), s.int64(1), s.text(2), s.text(3), s.text(4), s.text(5)};
}

}  // namespace

Result<std::optional<TakeDerivation>> Library::derived_from(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::optional<TakeDerivation>> {
    sqlite3* db = impl_->db;
    MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Read));
    MW_TRY(take_frame_count(db, take_id));  // the take exists
    MW_ASSIGN_OR_RETURN(Statement statement,
                        Statement::prepare(db, std::string(kDerivationColumns) + "WHERE take_id = ?1"));
    statement.bind(1, take_id);
    MW_ASSIGN_OR_RETURN(const bool row, statement.step());
    if (!row) return std::optional<TakeDerivation>();
    return std::optional<TakeDerivation>(derivation_from_row(statement));
  });
}

Result<std::vector<TakeDerivation>> Library::derivations_of(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::vector<TakeDerivation>> {
    sqlite3* db = impl_->db;
    MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Read));
    MW_TRY(take_frame_count(db, take_id));
    MW_ASSIGN_OR_RETURN(Statement statement, Statement::prepare(db, std::string(kDerivationColumns) +
                                                                        "WHERE source_take_id = ?1 ORDER BY take_id"));
    statement.bind(1, take_id);
    return collect<TakeDerivation>(statement,
                                   [](const Statement& s) -> Result<TakeDerivation> { return derivation_from_row(s); });
  });
}

}  // namespace mw

// Library::import_take: one take with its originals, its dance and performers, in one transaction.
#include "db/library.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <system_error>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/impl/migrations.h"
#include "db/impl/sqlite_util.h"
#include "db/impl/take_import.h"
#include "db/motion_blob.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "laban/native_json.h"
#include "motion/text_scan.h"
#include "motion/units.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace impl {

// ---- text checks -------------------------------------------------------------------------------------------

Status check_date(std::string_view date) {
  if (date.empty()) return {};
  const auto digits = [&](size_t from, size_t count) {
    int value = 0;
    for (size_t i = from; i < from + count; ++i) {
      if (date[i] < '0' || date[i] > '9') return -1;
      value = 10 * value + (date[i] - '0');
    }
    return value;
  };
  const std::string quoted = "date: \"" + std::string(date) + "\"";
  const Error bad{quoted + " is not YYYY, YYYY-MM or YYYY-MM-DD"};
  if (date.size() != 4 && date.size() != 7 && date.size() != 10) return bad;
  const int year = digits(0, 4);
  if (year < 0) return bad;
  if (date.size() == 4) return {};
  if (date[4] != '-' || (date.size() == 10 && date[7] != '-')) return bad;
  const int month = digits(5, 2), day = date.size() == 10 ? digits(8, 2) : 1;
  if (month < 0 || day < 0) return bad;
  // The shape is right from here on: say which number is wrong, not that the shape is ("2012-02-30" is a real
  // shape with a day February lacks).
  if (month < 1 || month > 12) {
    return Error{quoted + ": there is no month " + std::string(date.substr(5, 2)) + " (01 to 12)"};
  }
  static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int days = (month == 2 && !leap) ? 28 : kDays[month - 1];
  if (day < 1 || day > days) {
    return Error{quoted + ": day " + std::string(date.substr(8, 2)) + " is not in that month (" +
                 std::string(date.substr(0, 7)) + " has " + std::to_string(days) + " days)"};
  }
  return {};
}

// Trims every field, checks encodings and the date, and drops repeated tags and performers (the first
// spelling wins, compared case-insensitively as the schema's NOCASE does).
Result<TakeMetadata> normalise(const TakeMetadata& given) {
  TakeMetadata m;
  const auto field = [](std::string_view name, const std::string& value, std::string& out) -> Status {
    out = trim(value);
    return check_text(name, out);
  };
  MW_TRY(field("dance.title", given.dance.title, m.dance.title));
  MW_TRY(field("dance.genre", given.dance.genre, m.dance.genre));
  MW_TRY(field("dance.choreographer", given.dance.choreographer, m.dance.choreographer));
  MW_TRY(field("dance.tradition", given.dance.tradition, m.dance.tradition));
  MW_TRY(field("dance.notes", given.dance.notes, m.dance.notes));
  MW_TRY(field("date", given.date, m.date));
  MW_TRY(field("place", given.place, m.place));
  MW_TRY(field("capture_system", given.capture_system, m.capture_system));
  MW_TRY(field("licence", given.licence, m.licence));
  MW_TRY(field("notes", given.notes, m.notes));
  MW_TRY(field("source_path", given.source_path, m.source_path));
  MW_TRY(check_date(m.date));
  MW_ASSIGN_OR_RETURN(m.dance.fields, normalise_fields("dance", given.dance.fields));
  MW_ASSIGN_OR_RETURN(m.fields, normalise_fields("take", given.fields));
  const auto list = [](std::string_view name, const std::vector<std::string>& values,
                       std::vector<std::string>& out) -> Status {
    for (size_t i = 0; i < values.size(); ++i) {
      const std::string item_name = std::string(name) + "[" + std::to_string(i) + "]";
      std::string value = trim(values[i]);
      MW_TRY(check_text(item_name, value));
      if (value.empty()) return Error{item_name + ": empty"};
      if (std::none_of(out.begin(), out.end(), [&](const std::string& kept) { return iequals(kept, value); })) {
        out.push_back(std::move(value));
      }
    }
    return {};
  };
  MW_TRY(list("dance.tags", given.dance.tags, m.dance.tags));
  MW_TRY(list("performers", given.performers, m.performers));
  MW_TRY(list("tags", given.tags, m.tags));
  if (m.dance.title.empty() &&
      (!m.dance.genre.empty() || !m.dance.choreographer.empty() || !m.dance.tradition.empty() ||
       !m.dance.notes.empty() || !m.dance.tags.empty() || !m.dance.fields.empty())) {
    return Error{"dance: genre, choreographer, tradition, notes, tags or fields given without a title"};
  }
  return m;
}

Status check_parsed(const ParsedMotion& parsed) {
  const Skeleton& skeleton = parsed.skeleton;
  const Motion& motion = parsed.motion;
  if (skeleton.joints.empty()) return Error{"skeleton: no joints"};
  if (motion.joint_count != skeleton.joint_count()) {
    return Error{"motion: " + std::to_string(motion.joint_count) + " joints, the skeleton has " +
                 std::to_string(skeleton.joint_count())};
  }
  if (motion.frame_count < 1) return Error{"motion: no frames"};
  if (const auto problem = frame_rate_problem(motion.frame_rate)) return Error{"motion: " + *problem};
  if (const auto problem = skeleton_limits_problem(skeleton)) return Error{"skeleton: " + *problem};
  if (!(std::isfinite(skeleton.unit_scale) && skeleton.unit_scale > 0)) {
    return Error{"skeleton: unit scale is not a positive number"};
  }
  return {};
}

// ---- import ------------------------------------------------------------------------------------------------

// An existing dance's fields with the import's: a name it lacks is added, a value it has is kept; a relation
// the import adds is kept besides its own; any other value that differs is a warning, as for its columns.
Status merge_dance_fields(sqlite3* db, int64_t dance_id, const std::string& title,
                          const std::vector<RecordField>& given, std::vector<std::string>& warnings, bool& changed) {
  if (given.empty()) return {};
  MW_ASSIGN_OR_RETURN(std::vector<RecordField> fields, read_fields(db, "dance", dance_id));
  bool added = false;
  for (const RecordField& field : given) {
    if (std::find(fields.begin(), fields.end(), field) != fields.end()) continue;
    const auto stored =
        std::find_if(fields.begin(), fields.end(), [&](const RecordField& f) { return f.name == field.name; });
    if (stored != fields.end() && field.name != "relation") {
      warnings.push_back("dance \"" + title + "\": " + field.name + " stays \"" + stored->value +
                         "\" (the import gave \"" + field.value + "\")");
      continue;
    }
    fields.push_back(field);
    added = true;
  }
  if (!added) return {};
  changed = true;
  return write_fields(db, "dance", dance_id, fields);
}

// Finds the dance by title or creates it. An existing dance keeps its values; empty ones are filled in and new
// tags added. `changed` tells whether the dance's text changed (its search rows must then be rewritten).
Result<int64_t> find_or_create_dance(sqlite3* db, const DanceInfo& dance, std::vector<std::string>& warnings,
                                     bool& changed) {
  changed = false;
  auto find =
      Statement::prepare(db, "SELECT id, title, genre, choreographer, tradition, notes FROM dance WHERE title = ?1");
  if (!find) return find.error();
  find->bind(1, dance.title);
  auto row = find->step();
  if (!row) return row.error();
  int64_t dance_id = 0;
  if (!*row) {
    auto insert = Statement::prepare(
        db, "INSERT INTO dance (title, genre, choreographer, tradition, notes) VALUES (?1, ?2, ?3, ?4, ?5)");
    if (!insert) return insert.error();
    insert->bind(1, dance.title).bind(2, dance.genre).bind(3, dance.choreographer).bind(4, dance.tradition);
    insert->bind(5, dance.notes);
    MW_TRY(insert->run());
    dance_id = sqlite3_last_insert_rowid(db);
    MW_TRY(write_fields(db, "dance", dance_id, dance.fields));
    changed = true;
  } else {
    dance_id = find->int64(0);
    const std::string title = find->text(1);
    struct FieldUpdate {
      const char* column;
      std::string stored;
      const std::string& given;
    };
    const FieldUpdate fields[] = {{"genre", find->text(2), dance.genre},
                                  {"choreographer", find->text(3), dance.choreographer},
                                  {"tradition", find->text(4), dance.tradition},
                                  {"notes", find->text(5), dance.notes}};
    for (const FieldUpdate& field : fields) {
      if (field.given.empty() || field.given == field.stored) continue;
      if (!field.stored.empty()) {
        warnings.push_back("dance \"" + title + "\": " + field.column + " stays \"" + field.stored +
                           "\" (the import gave \"" + field.given + "\")");
        continue;
      }
      auto update = Statement::prepare(db, std::string("UPDATE dance SET ") + field.column + " = ?1 WHERE id = ?2");
      if (!update) return update.error();
      update->bind(1, field.given).bind(2, dance_id);
      MW_TRY(update->run());
      changed = true;
    }
  }
  if (*row) MW_TRY(merge_dance_fields(db, dance_id, find->text(1), dance.fields, warnings, changed));
  auto tag = Statement::prepare(db, "INSERT INTO dance_tag (dance_id, tag) VALUES (?1, ?2) ON CONFLICT DO NOTHING");
  if (!tag) return tag.error();
  for (const std::string& value : dance.tags) {
    tag->reset();
    tag->bind(1, dance_id).bind(2, value);
    MW_TRY(tag->run());
    if (sqlite3_changes(db) > 0) changed = true;
  }
  return dance_id;
}

Result<int64_t> find_or_create_performer(sqlite3* db, const std::string& name) {
  auto insert = Statement::prepare(db, "INSERT INTO performer (name) VALUES (?1) ON CONFLICT DO NOTHING");
  if (!insert) return insert.error();
  insert->bind(1, name);
  MW_TRY(insert->run());
  auto find = Statement::prepare(db, "SELECT id FROM performer WHERE name = ?1");
  if (!find) return find.error();
  find->bind(1, name);
  auto row = find->step();
  if (!row) return row.error();
  if (!*row) return Error{"performer \"" + name + "\" vanished"};
  return find->int64(0);
}

}  // namespace impl

namespace {

// The take whose dedup key (migrations.h, take_files_key) is `files_sha256`.
Result<std::optional<int64_t>> take_with_files_key(sqlite3* db, std::string_view files_sha256) {
  auto find = Statement::prepare(db, "SELECT id FROM take WHERE files_sha256 = ?1");
  if (!find) return find.error();
  find->bind(1, files_sha256);
  auto row = find->step();
  if (!row) return row.error();
  if (!*row) return std::optional<int64_t>();
  return std::optional<int64_t>(find->int64(0));
}

}  // namespace

Result<std::optional<int64_t>> Library::find_take_by_sha256(std::string_view sha256) const {
  return impl_->run([&] { return take_with_files_key(impl_->db, sha256); });
}

namespace impl {

Result<PreparedTake> prepare_files(const TakeMetadata& metadata, const std::string& name,
                                   std::string_view original_bytes, const ImportOptions& options) {
  PreparedTake take;
  MW_ASSIGN_OR_RETURN(take.meta, normalise(metadata));
  MW_ASSIGN_OR_RETURN(std::string sha256, sha256_hex(original_bytes));
  take.originals.push_back({name, original_bytes, std::move(sha256), take.meta.source_path});
  for (size_t i = 0; i < options.companion_files.size(); ++i) {
    const CompanionFile& file = options.companion_files[i];
    const std::string field_name = "companion file " + std::to_string(i);
    StoredOriginal companion{trim(file.name), file.bytes, "", trim(file.source_path)};
    if (companion.name.empty()) return Error{field_name + ": the name is empty"};
    MW_TRY(check_text(field_name, companion.name));
    MW_TRY(check_text(field_name + " source path", companion.source_path));
    MW_ASSIGN_OR_RETURN(companion.sha256, sha256_hex(file.bytes));
    take.originals.push_back(std::move(companion));
  }
  std::vector<std::string> file_hashes;
  for (const StoredOriginal& original : take.originals) file_hashes.push_back(original.sha256);
  MW_ASSIGN_OR_RETURN(take.files_key, take_files_key(file_hashes));
  return take;
}

}  // namespace impl

namespace {

Status write_skeleton(sqlite3* db, int64_t take_id, const Skeleton& skeleton, const std::string& json) {
  MW_ASSIGN_OR_RETURN(
      Statement insert,
      Statement::prepare(
          db, "INSERT INTO skeleton (take_id, encoding_version, joint_count, json) VALUES (?1, ?2, ?3, ?4)"));
  insert.bind(1, take_id).bind(2, kSkeletonEncodingVersion).bind(3, skeleton.joint_count()).bind(4, json);
  return insert.run();
}

Status write_motion(sqlite3* db, int64_t take_id, const Motion& motion, std::string_view blob) {
  MW_ASSIGN_OR_RETURN(Statement insert, Statement::prepare(db,
                                                           "INSERT INTO motion (take_id, format_version, "
                                                           "frame_count, joint_count, data) "
                                                           "VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert.bind(1, take_id).bind(2, static_cast<int64_t>(kMotionBlobVersion));
  insert.bind(3, motion.frame_count).bind(4, motion.joint_count).bind_blob_static(5, blob);
  return insert.run();
}

}  // namespace

namespace impl {

// The costly part of a skeleton take, done only for files the library does not hold: the motion and skeleton
// encodings and the standing height.
Status prepare_skeleton_take(const ParsedMotion& parsed, PreparedTake& take) {
  auto motion_blob = std::make_shared<std::string>();
  auto skeleton_json = std::make_shared<std::string>();
  MW_ASSIGN_OR_RETURN(*motion_blob, encode_motion(parsed.motion));
  *skeleton_json = encode_skeleton(parsed.skeleton);
  MW_TRY(decode_skeleton(*skeleton_json));
  // The standing height over the motion, not the rest pose: rigs such as iClone's do not rest standing.
  take.height_m = estimate_standing_height(parsed.skeleton, parsed.motion);
  if (!std::isfinite(take.height_m)) return Error{"skeleton: standing height is not finite"};
  MW_TRY(check_text("unit source", parsed.unit_source));
  MW_TRY(check_text("source format", parsed.skeleton.source_format));
  take.kind = TakeKind::Skeleton;
  take.frame_rate = parsed.motion.frame_rate;
  take.frame_count = parsed.motion.frame_count;
  take.joint_count = parsed.skeleton.joint_count();
  take.source_format = parsed.skeleton.source_format;
  take.unit_scale = parsed.skeleton.unit_scale;
  take.unit_source = parsed.unit_source;
  take.write_tracks = [&parsed, motion_blob, skeleton_json](sqlite3* db, int64_t take_id,
                                                            const ImportStage& stage) -> Status {
    MW_TRY(stage("skeleton"));
    MW_TRY(write_skeleton(db, take_id, parsed.skeleton, *skeleton_json));
    MW_TRY(stage("motion"));
    return write_motion(db, take_id, parsed.motion, *motion_blob);
  };
  return {};
}

}  // namespace impl

namespace {

// The take row with its dance, performers and tags; returns the take's id.
Result<int64_t> write_take_row(sqlite3* db, const PreparedTake& take, std::optional<int64_t> dance_id,
                               const std::vector<int64_t>& performer_ids) {
  const TakeMetadata& meta = take.meta;
  const StoredOriginal& source = take.originals.front();
  MW_ASSIGN_OR_RETURN(
      Statement insert,
      Statement::prepare(
          db,
          "INSERT INTO take (dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count, "
          "joint_count, height_m, source_name, source_format, original_size, sha256, unit_scale, unit_source, "
          "files_sha256, kind) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, "
          "?18)"));
  if (dance_id) {
    insert.bind(1, *dance_id);
  } else {
    insert.bind_null(1);
  }
  insert.bind(2, meta.date).bind(3, meta.place).bind(4, meta.capture_system).bind(5, meta.licence);
  insert.bind(6, meta.notes).bind(7, take.frame_rate).bind(8, take.frame_count);
  insert.bind(9, take.joint_count).bind(10, take.height_m).bind(11, source.name);
  insert.bind(12, take.source_format).bind(13, static_cast<int64_t>(source.bytes.size()));
  insert.bind(14, source.sha256).bind(15, take.unit_scale).bind(16, take.unit_source);
  insert.bind(17, take.files_key).bind(18, take.kind == TakeKind::Marker ? "marker" : "skeleton");
  MW_TRY(insert.run());
  const int64_t take_id = sqlite3_last_insert_rowid(db);
  MW_ASSIGN_OR_RETURN(
      Statement link,
      Statement::prepare(db, "INSERT INTO take_performer (take_id, performer_id, position) VALUES (?1, ?2, ?3)"));
  for (size_t i = 0; i < performer_ids.size(); ++i) {
    link.reset();
    link.bind(1, take_id).bind(2, performer_ids[i]).bind(3, static_cast<int64_t>(i));
    MW_TRY(link.run());
  }
  MW_ASSIGN_OR_RETURN(Statement tag, Statement::prepare(db, "INSERT INTO take_tag (take_id, tag) VALUES (?1, ?2)"));
  for (const std::string& value : meta.tags) {
    tag.reset();
    tag.bind(1, take_id).bind(2, value);
    MW_TRY(tag.run());
  }
  MW_TRY(write_fields(db, "take", take_id, meta.fields));
  return take_id;
}

Status write_originals(sqlite3* db, int64_t take_id, const std::vector<StoredOriginal>& originals) {
  MW_ASSIGN_OR_RETURN(
      Statement insert,
      Statement::prepare(
          db,
          "INSERT INTO original (take_id, position, name, size, sha256, bytes, source_path) VALUES (?1, ?2, ?3, ?4, "
          "?5, ?6, ?7)"));
  for (size_t i = 0; i < originals.size(); ++i) {
    const StoredOriginal& original = originals[i];
    insert.reset();
    insert.bind(1, take_id).bind(2, static_cast<int64_t>(i)).bind(3, original.name);
    insert.bind(4, static_cast<int64_t>(original.bytes.size())).bind(5, original.sha256);
    insert.bind_blob_static(6, original.bytes).bind(7, original.source_path);
    MW_TRY(insert.run());
  }
  return {};
}

// Writes the prepared take inside the caller's write transaction, stage by stage; `stage` may cancel before each.
// Returns the take's id.
Result<int64_t> write_take(sqlite3* db, const PreparedTake& take, const ImportStage& stage,
                           std::vector<std::string>& warnings) {
  MW_TRY(stage("dance"));
  std::optional<int64_t> dance_id;
  bool dance_changed = false;
  if (!take.meta.dance.title.empty()) {
    MW_ASSIGN_OR_RETURN(dance_id, find_or_create_dance(db, take.meta.dance, warnings, dance_changed));
  }
  MW_TRY(stage("performers"));
  std::vector<int64_t> performer_ids;
  for (const std::string& performer : take.meta.performers) {
    MW_ASSIGN_OR_RETURN(const int64_t id, find_or_create_performer(db, performer));
    performer_ids.push_back(id);
  }
  MW_TRY(stage("take"));
  MW_ASSIGN_OR_RETURN(const int64_t take_id, write_take_row(db, take, dance_id, performer_ids));
  MW_TRY(stage("original"));
  MW_TRY(write_originals(db, take_id, take.originals));
  MW_TRY(take.write_tracks(db, take_id, stage));
  MW_TRY(stage("index"));
  MW_TRY(dance_id && dance_changed ? index_dance(db, *dance_id) : index_take(db, take_id));
  MW_TRY(bump_generation(db));
  return take_id;
}

}  // namespace

namespace impl {

Result<ImportResult> import_prepared(sqlite3* db, PreparedTake& take, const ImportOptions& options,
                                     const std::function<Status(PreparedTake&)>& encode,
                                     const std::function<Status(int64_t take_id)>& after) {
  ImportResult result;
  result.sha256 = take.originals.front().sha256;
  // Known files are skipped before the costly encoding and without taking the write lock.
  MW_ASSIGN_OR_RETURN(const std::optional<int64_t> known, take_with_files_key(db, take.files_key));
  if (known) return ImportResult{ImportOutcome::Skipped, *known, result.sha256, {}};
  MW_TRY(encode(take));
  MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Write));
  // Again inside the transaction: another process may have imported the same file meanwhile.
  MW_ASSIGN_OR_RETURN(const std::optional<int64_t> existing, take_with_files_key(db, take.files_key));
  if (existing) return ImportResult{ImportOutcome::Skipped, *existing, result.sha256, {}};  // nothing written
  const ImportStage stage = [&](std::string_view what) -> Status {
    if (options.keep_going && !options.keep_going(what)) {
      return Error{"cancelled at stage \"" + std::string(what) + "\""};
    }
    return {};
  };
  MW_ASSIGN_OR_RETURN(result.take_id, write_take(db, take, stage, result.warnings));
  if (!options.performance.empty()) {
    MW_TRY(join_performance_named(db, options.performance, {result.take_id, options.performance_offset_s}));
  }
  if (after) MW_TRY(after(result.take_id));
  MW_TRY(stage("commit"));
  MW_TRY(transaction.commit());
  return result;
}

}  // namespace impl

Result<ImportResult> Library::import_take(const TakeMetadata& metadata, std::string_view source_name,
                                          std::string_view original_bytes, const ParsedMotion& parsed,
                                          const ImportOptions& options) {
  return impl_->run([&]() -> Result<ImportResult> {
    MW_TRY(impl_->require_writable());
    const std::string name = trim(source_name);
    if (name.empty()) return Error{"importing: the source name is empty"};
    const std::string context = "importing " + name + ": ";
    const auto with_name = [&](const Error& error) { return with_context(context, error); };
    if (auto status = check_text("source name", name); !status) return with_name(status.error());
    // Everything that can be checked or computed without the file comes first: the transaction then only writes.
    if (auto status = check_parsed(parsed); !status) return with_name(status.error());
    auto take = prepare_files(metadata, name, original_bytes, options);
    if (!take) return with_name(take.error());
    auto result = import_prepared(impl_->db, *take, options,
                                  [&](PreparedTake& prepared) { return prepare_skeleton_take(parsed, prepared); });
    if (!result) return with_name(result.error());
    return result;
  });
}

}  // namespace mw

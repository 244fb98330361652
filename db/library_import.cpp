// Library::import_take: one take with its originals, its dance and performers, in one transaction.
#include "db/library.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <system_error>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/impl/migrations.h"
#include "db/impl/sqlite_util.h"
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
  MW_TRY(check_date(m.date));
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
  if (m.dance.title.empty() && (!m.dance.genre.empty() || !m.dance.choreographer.empty() ||
                                !m.dance.tradition.empty() || !m.dance.notes.empty() || !m.dance.tags.empty())) {
    return Error{"dance: genre, choreographer, tradition, notes or tags given without a title"};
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

Result<ImportResult> Library::import_take(const TakeMetadata& metadata, std::string_view source_name,
                                          std::string_view original_bytes, const ParsedMotion& parsed,
                                          const ImportOptions& options) {
  return impl_->run([&]() -> Result<ImportResult> {
    const std::string name = trim(source_name);
    const auto fail = [&](const Error& error) { return Error{"importing " + name + ": " + error.message}; };
    MW_TRY(impl_->require_writable());
    if (name.empty()) return Error{"importing: the source name is empty"};
    if (auto status = check_text("source name", name); !status) return fail(status.error());

    // Everything that can be checked or computed without the file comes first: the transaction then only writes.
    auto meta = normalise(metadata);
    if (!meta) return fail(meta.error());
    if (auto status = check_parsed(parsed); !status) return fail(status.error());
    auto sha256 = sha256_hex(original_bytes);
    if (!sha256) return fail(sha256.error());
    struct Companion {
      std::string name;
      std::string_view bytes;
      std::string sha256;
    };
    std::vector<Companion> companions;
    for (size_t i = 0; i < options.companion_files.size(); ++i) {
      const CompanionFile& file = options.companion_files[i];
      const std::string field_name = "companion file " + std::to_string(i);
      Companion companion{trim(file.name), file.bytes, ""};
      if (companion.name.empty()) return fail(Error{field_name + ": the name is empty"});
      if (auto status = check_text(field_name, companion.name); !status) return fail(status.error());
      auto hash = sha256_hex(file.bytes);
      if (!hash) return fail(hash.error());
      companion.sha256 = std::move(*hash);
      companions.push_back(std::move(companion));
    }
    ImportResult result;
    result.sha256 = *sha256;
    std::vector<std::string> file_hashes{*sha256};
    for (const Companion& companion : companions) file_hashes.push_back(companion.sha256);
    auto files_key = take_files_key(file_hashes);
    if (!files_key) return fail(files_key.error());
    // Known files are skipped before the costly encoding and without taking the write lock.
    auto known = take_with_files_key(impl_->db, *files_key);
    if (!known) return fail(known.error());
    if (*known) {
      result.outcome = ImportOutcome::Skipped;
      result.take_id = **known;
      return result;
    }
    auto motion_blob = encode_motion(parsed.motion);
    if (!motion_blob) return fail(motion_blob.error());
    const std::string skeleton_json = encode_skeleton(parsed.skeleton);
    if (auto check = decode_skeleton(skeleton_json); !check) return fail(check.error());
    // The standing height over the motion, not the rest pose: rigs such as iClone's do not rest standing.
    const double height_m = estimate_standing_height(parsed.skeleton, parsed.motion);
    if (!std::isfinite(height_m)) return fail(Error{"skeleton: standing height is not finite"});
    if (auto status = check_text("unit source", parsed.unit_source); !status) return fail(status.error());
    if (auto status = check_text("source format", parsed.skeleton.source_format); !status) {
      return fail(status.error());
    }

    sqlite3* db = impl_->db;
    const auto stage = [&](std::string_view what) -> Status {
      if (options.keep_going && !options.keep_going(what)) {
        return Error{"importing " + name + ": cancelled at stage \"" + std::string(what) + "\""};
      }
      return {};
    };

    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return fail(transaction.error());
    // Again inside the transaction: another process may have imported the same file meanwhile.
    auto existing = take_with_files_key(db, *files_key);
    if (!existing) return fail(existing.error());
    if (*existing) {
      result.outcome = ImportOutcome::Skipped;
      result.take_id = **existing;
      return result;  // the transaction rolls back: nothing was written
    }

    MW_TRY(stage("dance"));
    std::optional<int64_t> dance_id;
    bool dance_changed = false;
    if (!meta->dance.title.empty()) {
      auto id = find_or_create_dance(db, meta->dance, result.warnings, dance_changed);
      if (!id) return fail(id.error());
      dance_id = *id;
    }

    MW_TRY(stage("performers"));
    std::vector<int64_t> performer_ids;
    for (const std::string& performer : meta->performers) {
      auto id = find_or_create_performer(db, performer);
      if (!id) return fail(id.error());
      performer_ids.push_back(*id);
    }

    MW_TRY(stage("take"));
    {
      auto insert = Statement::prepare(
          db,
          "INSERT INTO take (dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count, "
          "joint_count, height_m, source_name, source_format, original_size, sha256, unit_scale, unit_source, "
          "files_sha256) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)");
      if (!insert) return fail(insert.error());
      if (dance_id) {
        insert->bind(1, *dance_id);
      } else {
        insert->bind_null(1);
      }
      insert->bind(2, meta->date).bind(3, meta->place).bind(4, meta->capture_system).bind(5, meta->licence);
      insert->bind(6, meta->notes).bind(7, parsed.motion.frame_rate).bind(8, parsed.motion.frame_count);
      insert->bind(9, parsed.skeleton.joint_count()).bind(10, height_m).bind(11, name);
      insert->bind(12, parsed.skeleton.source_format).bind(13, static_cast<int64_t>(original_bytes.size()));
      insert->bind(14, *sha256).bind(15, parsed.skeleton.unit_scale).bind(16, parsed.unit_source);
      insert->bind(17, *files_key);
      if (auto status = insert->run(); !status) return fail(status.error());
      result.take_id = sqlite3_last_insert_rowid(db);
      auto link =
          Statement::prepare(db, "INSERT INTO take_performer (take_id, performer_id, position) VALUES (?1, ?2, ?3)");
      if (!link) return fail(link.error());
      for (size_t i = 0; i < performer_ids.size(); ++i) {
        link->reset();
        link->bind(1, result.take_id).bind(2, performer_ids[i]).bind(3, static_cast<int64_t>(i));
        if (auto status = link->run(); !status) return fail(status.error());
      }
      auto tag = Statement::prepare(db, "INSERT INTO take_tag (take_id, tag) VALUES (?1, ?2)");
      if (!tag) return fail(tag.error());
      for (const std::string& value : meta->tags) {
        tag->reset();
        tag->bind(1, result.take_id).bind(2, value);
        if (auto status = tag->run(); !status) return fail(status.error());
      }
    }

    MW_TRY(stage("original"));
    {
      auto insert = Statement::prepare(
          db, "INSERT INTO original (take_id, position, name, size, sha256, bytes) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
      if (!insert) return fail(insert.error());
      const auto store = [&](int64_t position, const std::string& file_name, std::string_view bytes,
                             const std::string& hash) -> Status {
        insert->reset();
        insert->bind(1, result.take_id).bind(2, position).bind(3, file_name);
        insert->bind(4, static_cast<int64_t>(bytes.size())).bind(5, hash).bind_blob_static(6, bytes);
        return insert->run();
      };
      if (auto status = store(0, name, original_bytes, *sha256); !status) return fail(status.error());
      for (size_t i = 0; i < companions.size(); ++i) {
        const Companion& companion = companions[i];
        if (auto status = store(static_cast<int64_t>(i) + 1, companion.name, companion.bytes, companion.sha256);
            !status) {
          return fail(status.error());
        }
      }
    }

    MW_TRY(stage("skeleton"));
    {
      auto insert = Statement::prepare(
          db, "INSERT INTO skeleton (take_id, encoding_version, joint_count, json) VALUES (?1, ?2, ?3, ?4)");
      if (!insert) return fail(insert.error());
      insert->bind(1, result.take_id).bind(2, kSkeletonEncodingVersion).bind(3, parsed.skeleton.joint_count());
      insert->bind(4, skeleton_json);
      if (auto status = insert->run(); !status) return fail(status.error());
    }

    MW_TRY(stage("motion"));
    {
      auto insert = Statement::prepare(db,
                                       "INSERT INTO motion (take_id, format_version, frame_count, joint_count, data) "
                                       "VALUES (?1, ?2, ?3, ?4, ?5)");
      if (!insert) return fail(insert.error());
      insert->bind(1, result.take_id).bind(2, static_cast<int64_t>(kMotionBlobVersion));
      insert->bind(3, parsed.motion.frame_count).bind(4, parsed.motion.joint_count);
      insert->bind_blob_static(5, *motion_blob);
      if (auto status = insert->run(); !status) return fail(status.error());
    }

    MW_TRY(stage("index"));
    if (dance_id && dance_changed) {
      if (auto status = index_dance(db, *dance_id); !status) return fail(status.error());
    } else {
      if (auto status = index_take(db, result.take_id); !status) return fail(status.error());
    }
    if (auto status = bump_generation(db); !status) return fail(status.error());

    MW_TRY(stage("commit"));
    if (auto status = transaction->commit(); !status) return fail(status.error());
    return result;
  });
}

}  // namespace mw

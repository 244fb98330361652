#include "db/library.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <system_error>

#include "db/library_impl.h"
#include "db/migrations.h"
#include "db/motion_blob.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "db/sqlite_util.h"
#include "laban/native_json.h"
#include "motion/text_scan.h"
#include "motion/units.h"

// Returns the error of a Status or Result expression, for the many steps that can each fail.
#define MW_DB_TRY(expression)                                \
  do {                                                       \
    if (auto mw_db_status_ = (expression); !mw_db_status_) { \
      return mw_db_status_.error();                          \
    }                                                        \
  } while (0)

namespace mw {

using db_internal::exec;
using db_internal::query_int;
using db_internal::Statement;
using db_internal::Transaction;

namespace {

using nlohmann::json;

// ---- read-only archives ------------------------------------------------------------------------------------

struct ReadOnlyAccess {
  bool file_read_only = false;    // the user cannot write the file
  bool folder_read_only = false;  // nor create the -wal and -shm beside it
  bool has_wal = false;           // a -wal is there (a library not closed cleanly, or open elsewhere)
};

ReadOnlyAccess read_only_access(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  ReadOnlyAccess access;
  access.file_read_only = ::access(path.c_str(), W_OK) != 0;
  access.folder_read_only = ::access(folder.c_str(), W_OK) != 0;
  std::error_code ec;
  access.has_wal = std::filesystem::exists(path.string() + "-wal", ec);
  return access;
}

// "file:/abs/path?immutable=1", percent-encoding what a URI path may not hold (docs: sqlite.org/uri.html).
std::string immutable_uri(const std::filesystem::path& path) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  std::string uri = "file:";
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (const unsigned char c : absolute) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c >= 0x7f) {
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 15];
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?immutable=1";
}

// ---- text checks -------------------------------------------------------------------------------------------

bool is_valid_utf8(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    int length = 0;
    uint32_t code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      length = 2;
      code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3;
      code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4;
      code = c & 0x07;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    // Overlong forms, surrogates and values beyond Unicode are not UTF-8.
    if ((length == 2 && code < 0x80) || (length == 3 && code < 0x800) || (length == 4 && code < 0x10000) ||
        code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      return false;
    }
    i += length;
  }
  return true;
}

Status check_text(std::string_view field, std::string_view value) {
  if (!is_valid_utf8(value)) return Error{std::string(field) + ": not valid UTF-8"};
  if (value.find('\0') != std::string_view::npos) return Error{std::string(field) + ": contains a NUL character"};
  return {};
}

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
  const Error bad{"date: \"" + std::string(date) + "\" is not YYYY, YYYY-MM or YYYY-MM-DD"};
  if (date.size() != 4 && date.size() != 7 && date.size() != 10) return bad;
  const int year = digits(0, 4);
  if (year < 0) return bad;
  if (date.size() >= 7) {
    if (date[4] != '-') return bad;
    const int month = digits(5, 2);
    if (month < 1 || month > 12) return bad;
    if (date.size() == 10) {
      if (date[7] != '-') return bad;
      const int day = digits(8, 2);
      static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
      const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
      const int days = (month == 2 && !leap) ? 28 : kDays[month - 1];
      if (day < 1 || day > days) return bad;
    }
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
  MW_DB_TRY(field("dance.title", given.dance.title, m.dance.title));
  MW_DB_TRY(field("dance.genre", given.dance.genre, m.dance.genre));
  MW_DB_TRY(field("dance.choreographer", given.dance.choreographer, m.dance.choreographer));
  MW_DB_TRY(field("dance.tradition", given.dance.tradition, m.dance.tradition));
  MW_DB_TRY(field("dance.notes", given.dance.notes, m.dance.notes));
  MW_DB_TRY(field("date", given.date, m.date));
  MW_DB_TRY(field("place", given.place, m.place));
  MW_DB_TRY(field("capture_system", given.capture_system, m.capture_system));
  MW_DB_TRY(field("licence", given.licence, m.licence));
  MW_DB_TRY(field("notes", given.notes, m.notes));
  MW_DB_TRY(check_date(m.date));
  const auto list = [](std::string_view name, const std::vector<std::string>& values,
                       std::vector<std::string>& out) -> Status {
    for (size_t i = 0; i < values.size(); ++i) {
      const std::string item_name = std::string(name) + "[" + std::to_string(i) + "]";
      std::string value = trim(values[i]);
      MW_DB_TRY(check_text(item_name, value));
      if (value.empty()) return Error{item_name + ": empty"};
      if (std::none_of(out.begin(), out.end(), [&](const std::string& kept) { return iequals(kept, value); })) {
        out.push_back(std::move(value));
      }
    }
    return {};
  };
  MW_DB_TRY(list("dance.tags", given.dance.tags, m.dance.tags));
  MW_DB_TRY(list("performers", given.performers, m.performers));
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

// ---- small query helpers -----------------------------------------------------------------------------------

void bind_optional(Statement& statement, int index, const std::optional<std::string>& value) {
  if (value) {
    statement.bind(index, *value);
  } else {
    statement.bind_null(index);
  }
}

Status bump_generation(sqlite3* db) {
  MW_DB_TRY(exec(db, "UPDATE meta SET value = value + 1 WHERE key = 'generation'"));
  if (sqlite3_changes(db) != 1) return Error{"meta: no generation row"};
  return {};
}

Result<std::vector<std::string>> string_column(sqlite3* db, std::string_view sql, int64_t id) {
  auto statement = Statement::prepare(db, sql);
  if (!statement) return statement.error();
  statement->bind(1, id);
  std::vector<std::string> values;
  for (;;) {
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) break;
    values.push_back(statement->text(0));
  }
  return values;
}

Result<std::vector<std::string>> dance_tags(sqlite3* db, int64_t dance_id) {
  return string_column(db, "SELECT tag FROM dance_tag WHERE dance_id = ?1 ORDER BY id", dance_id);
}

Result<std::vector<std::string>> take_performers(sqlite3* db, int64_t take_id) {
  return string_column(db,
                       "SELECT p.name FROM take_performer tp JOIN performer p ON p.id = tp.performer_id "
                       "WHERE tp.take_id = ?1 ORDER BY tp.position",
                       take_id);
}

std::string join(const std::vector<std::string>& values, std::string_view separator) {
  std::string out;
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) out += separator;
    out += values[i];
  }
  return out;
}

// ---- search index ------------------------------------------------------------------------------------------

constexpr const char* kDanceFtsColumns[] = {"title", "genre", "choreographer", "tradition", "notes", "tags"};
constexpr const char* kTakeFtsColumns[] = {"dance_title",    "genre",       "choreographer", "tradition",
                                           "dance_notes",    "tags",        "performers",    "place",
                                           "capture_system", "source_name", "licence",       "notes"};

// The dance_fts row a dance should have: title, genre, choreographer, tradition, notes, tags.
Result<std::vector<std::string>> dance_fts_values(sqlite3* db, int64_t dance_id) {
  auto statement =
      Statement::prepare(db, "SELECT title, genre, choreographer, tradition, notes FROM dance WHERE id = ?1");
  if (!statement) return statement.error();
  statement->bind(1, dance_id);
  auto row = statement->step();
  if (!row) return row.error();
  if (!*row) return Error{"no dance with id " + std::to_string(dance_id)};
  std::vector<std::string> values;
  for (int i = 0; i < 5; ++i) values.push_back(statement->text(i));
  auto tags = dance_tags(db, dance_id);
  if (!tags) return tags.error();
  values.push_back(join(*tags, ", "));
  return values;
}

// The take_fts row a take should have: its dance's text (empty without a dance), then performers, place,
// capture system, source name, licence and notes.
Result<std::vector<std::string>> take_fts_values(sqlite3* db, int64_t take_id) {
  auto statement = Statement::prepare(
      db, "SELECT dance_id, place, capture_system, source_name, licence, notes FROM take WHERE id = ?1");
  if (!statement) return statement.error();
  statement->bind(1, take_id);
  auto row = statement->step();
  if (!row) return row.error();
  if (!*row) return Error{"no take with id " + std::to_string(take_id)};
  std::vector<std::string> values(std::size(kDanceFtsColumns));
  if (!statement->is_null(0)) {
    auto dance = dance_fts_values(db, statement->int64(0));
    if (!dance) return dance.error();
    values = std::move(*dance);
  }
  auto performers = take_performers(db, take_id);
  if (!performers) return performers.error();
  values.push_back(join(*performers, ", "));
  for (int i = 1; i < 6; ++i) values.push_back(statement->text(i));
  return values;
}

template <size_t N>
Status write_fts_row(sqlite3* db, std::string_view table, const char* const (&columns)[N], int64_t rowid,
                     const std::vector<std::string>& values) {
  assert(values.size() == N);
  auto remove = Statement::prepare(db, "DELETE FROM " + std::string(table) + " WHERE rowid = ?1");
  if (!remove) return remove.error();
  remove->bind(1, rowid);
  MW_DB_TRY(remove->run());
  std::string sql = "INSERT INTO " + std::string(table) + " (rowid";
  for (const char* column : columns) sql += std::string(", ") + column;
  sql += ") VALUES (?1";
  for (size_t i = 0; i < N; ++i) sql += ", ?" + std::to_string(i + 2);
  sql += ")";
  auto insert = Statement::prepare(db, sql);
  if (!insert) return insert.error();
  insert->bind(1, rowid);
  for (size_t i = 0; i < N; ++i) insert->bind(static_cast<int>(i) + 2, values[i]);
  return insert->run();
}

Status index_take(sqlite3* db, int64_t take_id) {
  auto values = take_fts_values(db, take_id);
  if (!values) return values.error();
  return write_fts_row(db, "take_fts", kTakeFtsColumns, take_id, *values);
}

// A dance's text is repeated in its takes' rows, so those are rewritten with it.
Status index_dance(sqlite3* db, int64_t dance_id) {
  auto values = dance_fts_values(db, dance_id);
  if (!values) return values.error();
  MW_DB_TRY(write_fts_row(db, "dance_fts", kDanceFtsColumns, dance_id, *values));
  auto takes = Statement::prepare(db, "SELECT id FROM take WHERE dance_id = ?1 ORDER BY id");
  if (!takes) return takes.error();
  takes->bind(1, dance_id);
  std::vector<int64_t> ids;
  for (;;) {
    auto row = takes->step();
    if (!row) return row.error();
    if (!*row) break;
    ids.push_back(takes->int64(0));
  }
  for (int64_t id : ids) MW_DB_TRY(index_take(db, id));
  return {};
}

// The stored row of an FTS table, or nullopt when it has none.
Result<std::optional<std::vector<std::string>>> stored_fts_row(sqlite3* db, std::string_view table, int64_t rowid) {
  auto statement = Statement::prepare(db, "SELECT * FROM " + std::string(table) + " WHERE rowid = ?1");
  if (!statement) return statement.error();
  statement->bind(1, rowid);
  auto row = statement->step();
  if (!row) return row.error();
  if (!*row) return std::optional<std::vector<std::string>>();
  std::vector<std::string> values;
  for (int i = 0; i < statement->column_count(); ++i) values.push_back(statement->text(i));
  return std::optional<std::vector<std::string>>(std::move(values));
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
    MW_DB_TRY(insert->run());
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
      MW_DB_TRY(update->run());
      changed = true;
    }
  }
  auto tag = Statement::prepare(db, "INSERT INTO dance_tag (dance_id, tag) VALUES (?1, ?2) ON CONFLICT DO NOTHING");
  if (!tag) return tag.error();
  for (const std::string& value : dance.tags) {
    tag->reset();
    tag->bind(1, dance_id).bind(2, value);
    MW_DB_TRY(tag->run());
    if (sqlite3_changes(db) > 0) changed = true;
  }
  return dance_id;
}

Result<int64_t> find_or_create_performer(sqlite3* db, const std::string& name) {
  auto insert = Statement::prepare(db, "INSERT INTO performer (name) VALUES (?1) ON CONFLICT DO NOTHING");
  if (!insert) return insert.error();
  insert->bind(1, name);
  MW_DB_TRY(insert->run());
  auto find = Statement::prepare(db, "SELECT id FROM performer WHERE name = ?1");
  if (!find) return find.error();
  find->bind(1, name);
  auto row = find->step();
  if (!row) return row.error();
  if (!*row) return Error{"performer \"" + name + "\" vanished"};
  return find->int64(0);
}

Result<std::optional<int64_t>> take_with_sha256(sqlite3* db, std::string_view sha256) {
  auto find = Statement::prepare(db, "SELECT id FROM take WHERE sha256 = ?1");
  if (!find) return find.error();
  find->bind(1, sha256);
  auto row = find->step();
  if (!row) return row.error();
  if (!*row) return std::optional<int64_t>();
  return std::optional<int64_t>(find->int64(0));
}

// ---- reading records ---------------------------------------------------------------------------------------

constexpr std::string_view kTakeColumns =
    "SELECT t.id, t.dance_id, ifnull(d.title, ''), t.date, t.place, t.capture_system, t.licence, t.notes, "
    "t.frame_rate, t.frame_count, t.joint_count, t.height_m, t.source_name, t.source_format, t.original_size, "
    "t.sha256, t.unit_scale, t.unit_source, t.created_at, (SELECT count(*) FROM clip c WHERE c.take_id = t.id) "
    "FROM take t LEFT JOIN dance d ON d.id = t.dance_id ";

Result<TakeRecord> take_from_row(sqlite3* db, const Statement& s) {
  TakeRecord take;
  take.id = s.int64(0);
  if (!s.is_null(1)) take.dance_id = s.int64(1);
  take.dance_title = s.text(2);
  take.date = s.text(3);
  take.place = s.text(4);
  take.capture_system = s.text(5);
  take.licence = s.text(6);
  take.notes = s.text(7);
  take.frame_rate = s.real(8);
  take.frame_count = static_cast<int>(s.int64(9));
  take.joint_count = static_cast<int>(s.int64(10));
  take.height_m = s.real(11);
  take.source_name = s.text(12);
  take.source_format = s.text(13);
  take.original_size = s.int64(14);
  take.sha256 = s.text(15);
  take.unit_scale = s.real(16);
  take.unit_source = s.text(17);
  take.created_at = s.text(18);
  take.clip_count = static_cast<int>(s.int64(19));
  auto performers = take_performers(db, take.id);
  if (!performers) return performers.error();
  take.performers = std::move(*performers);
  auto companions =
      string_column(db, "SELECT name FROM original WHERE take_id = ?1 AND position > 0 ORDER BY position", take.id);
  if (!companions) return companions.error();
  take.companion_files = std::move(*companions);
  return take;
}

constexpr std::string_view kDanceColumns =
    "SELECT d.id, d.title, d.genre, d.choreographer, d.tradition, d.notes, "
    "(SELECT count(*) FROM take t WHERE t.dance_id = d.id) FROM dance d ";

Result<DanceRecord> dance_from_row(sqlite3* db, const Statement& s) {
  DanceRecord dance;
  dance.id = s.int64(0);
  dance.info.title = s.text(1);
  dance.info.genre = s.text(2);
  dance.info.choreographer = s.text(3);
  dance.info.tradition = s.text(4);
  dance.info.notes = s.text(5);
  dance.take_count = static_cast<int>(s.int64(6));
  auto tags = dance_tags(db, dance.id);
  if (!tags) return tags.error();
  dance.info.tags = std::move(*tags);
  return dance;
}

constexpr std::string_view kClipColumns =
    "SELECT id, take_id, begin_frame, end_frame, label, method, parameters, created_at FROM clip ";

ClipRecord clip_from_row(const Statement& s) {
  ClipRecord clip;
  clip.id = s.int64(0);
  clip.take_id = s.int64(1);
  clip.begin_frame = static_cast<int>(s.int64(2));
  clip.end_frame = static_cast<int>(s.int64(3));
  clip.label = s.text(4);
  clip.method = s.text(5);
  clip.parameters_json = s.text(6);
  clip.created_at = s.text(7);
  return clip;
}

// Steps `statement` to the end, converting every row with `convert`.
template <class T, class Convert>
Result<std::vector<T>> collect(Statement& statement, Convert&& convert) {
  std::vector<T> items;
  for (;;) {
    auto row = statement.step();
    if (!row) return row.error();
    if (!*row) break;
    Result<T> item = convert(statement);
    if (!item) return item.error();
    items.push_back(std::move(*item));
  }
  return items;
}

// ---- clips -------------------------------------------------------------------------------------------------

Result<int> take_frame_count(sqlite3* db, int64_t take_id) {
  auto statement = Statement::prepare(db, "SELECT frame_count FROM take WHERE id = ?1");
  if (!statement) return statement.error();
  statement->bind(1, take_id);
  auto row = statement->step();
  if (!row) return row.error();
  if (!*row) return Error{"no take with id " + std::to_string(take_id)};
  return static_cast<int>(statement->int64(0));
}

// Checks a clip against its take's length; returns its parameters as canonical JSON (sorted keys).
Result<std::string> check_clip(const ClipSpec& clip, int frame_count) {
  const std::string where = "clip [" + std::to_string(clip.begin_frame) + ", " + std::to_string(clip.end_frame) + ")";
  if (clip.begin_frame < 0 || clip.begin_frame >= clip.end_frame || clip.end_frame > frame_count) {
    return Error{where + ": not a non-empty range inside the take's " + std::to_string(frame_count) + " frames"};
  }
  if (trim(clip.method).empty() || trim(clip.method) != clip.method) {
    return Error{where + ": method \"" + clip.method + "\" is empty or has surrounding white space"};
  }
  MW_DB_TRY(check_text(where + ": method", clip.method));
  MW_DB_TRY(check_text(where + ": label", clip.label));
  const json parameters = json::parse(clip.parameters_json, nullptr, /*allow_exceptions=*/false);
  if (parameters.is_discarded() || !parameters.is_object()) {
    return Error{where + ": parameters are not a JSON object"};
  }
  return parameters.dump(-1, ' ', false, json::error_handler_t::replace);
}

Result<int64_t> insert_clip(sqlite3* db, int64_t take_id, const ClipSpec& clip, const std::string& parameters) {
  auto insert = Statement::prepare(
      db,
      "INSERT INTO clip (take_id, begin_frame, end_frame, label, method, parameters) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  if (!insert) return insert.error();
  insert->bind(1, take_id).bind(2, clip.begin_frame).bind(3, clip.end_frame).bind(4, clip.label);
  insert->bind(5, clip.method).bind(6, parameters);
  MW_DB_TRY(insert->run());
  return sqlite3_last_insert_rowid(db);
}

// ---- dump --------------------------------------------------------------------------------------------------

std::string quote_identifier(std::string_view name) {
  std::string out = "\"";
  for (char c : name) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

std::string quote_text(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

Result<std::string> format_value(const Statement& s, int column) {
  switch (s.column_type(column)) {
    case SQLITE_NULL:
      return std::string("NULL");
    case SQLITE_INTEGER:
      return std::to_string(s.int64(column));
    case SQLITE_FLOAT: {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.17g", s.real(column));
      return std::string(buffer);
    }
    case SQLITE_TEXT:
      return quote_text(s.text(column));
    default: {
      const std::string_view bytes = s.blob(column);
      static constexpr char kHex[] = "0123456789abcdef";
      if (bytes.size() <= 32) {
        std::string out = "x'";
        for (char byte : bytes) {
          out += kHex[static_cast<unsigned char>(byte) >> 4];
          out += kHex[static_cast<unsigned char>(byte) & 0xF];
        }
        return out + "'";
      }
      auto hash = sha256_hex(bytes);
      if (!hash) return hash.error();
      return "blob(" + std::to_string(bytes.size()) + " bytes, sha256 " + *hash + ")";
    }
  }
}

}  // namespace

// ---- Library -----------------------------------------------------------------------------------------------

Library::Library(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Library::Library(Library&&) noexcept = default;
Library& Library::operator=(Library&&) noexcept = default;
Library::~Library() = default;

const std::filesystem::path& Library::path() const { return impl_->path; }
int Library::schema_version() const { return impl_->schema_version; }

Result<Library> Library::open(const std::filesystem::path& path, OpenMode mode) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->label = path.string();
  impl->read_only = mode == OpenMode::read_only;
  const Impl& view = *impl;
  auto opened = view.run([&]() -> Status {
    std::error_code error;
    const bool exists = std::filesystem::exists(path, error);
    // A symbolic link loop, a folder we may not enter: say so, rather than "no such file".
    if (error && error != std::errc::no_such_file_or_directory) return Error{"cannot reach it: " + error.message()};
    if (!exists && mode != OpenMode::create_if_missing) return Error{"no such library file"};
    if (exists && std::filesystem::is_directory(path, error)) return Error{"is a directory, not a library file"};
    if (!exists && !path.parent_path().empty() && !std::filesystem::is_directory(path.parent_path(), error)) {
      return Error{"cannot create the library: the directory " + path.parent_path().string() + " does not exist"};
    }
    const ReadOnlyAccess access = exists ? read_only_access(path) : ReadOnlyAccess{};
    // An archive on read-only media or a file the user cannot write is opened read-only: reading commands work
    // and every write is refused by require_writable with one line.
    if (access.file_read_only || access.folder_read_only) impl->read_only = true;
    int flags = SQLITE_OPEN_EXRESCODE;
    flags |= impl->read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
    if (mode == OpenMode::create_if_missing && !impl->read_only) flags |= SQLITE_OPEN_CREATE;
    std::string name = impl->label;
    if (impl->read_only && access.folder_read_only && !access.has_wal) {
      // WAL mode needs a -shm beside the file; in a folder nobody can write, a cleanly closed library (no -wal)
      // is opened immutable, which needs none.
      name = immutable_uri(path);
      flags |= SQLITE_OPEN_URI;
    }
    if (sqlite3_open_v2(name.c_str(), &impl->db, flags, nullptr) != SQLITE_OK) {
      return db_internal::sqlite_error(impl->db, "cannot open");
    }
    sqlite3* db = impl->db;
    sqlite3_busy_timeout(db, 5000);
    MW_DB_TRY(exec(db, "PRAGMA foreign_keys = ON"));

    // Identify the file before changing anything in it.
    auto application_id = query_int(db, "PRAGMA application_id");
    if (!application_id) return Error{"not a SQLite database (" + application_id.error().message + ")"};
    auto version = query_int(db, "PRAGMA user_version");
    if (!version) return version.error();
    auto objects = query_int(db, "SELECT count(*) FROM sqlite_schema");
    if (!objects) return objects.error();
    const bool empty = *application_id == 0 && *version == 0 && *objects == 0;
    if (!empty && *application_id != db_internal::kApplicationId) {
      return Error{"not a MotionWave library (another SQLite database)"};
    }
    if (empty && mode != OpenMode::create_if_missing) {
      return Error{"not a MotionWave library (an empty database); create it first"};
    }
    if (*version > kLibrarySchemaVersion) {
      return Error{"the library's schema version " + std::to_string(*version) +
                   " is newer than this MotionWave supports (" + std::to_string(kLibrarySchemaVersion) +
                   "); open it with a newer motionwave"};
    }
    if (impl->read_only) {
      if (*version < kLibrarySchemaVersion) {
        return Error{"schema version " + std::to_string(*version) + " needs migrating to " +
                     std::to_string(kLibrarySchemaVersion) + "; open it once for writing"};
      }
    } else {
      {
        auto journal = Statement::prepare(db, "PRAGMA journal_mode = WAL");
        if (!journal) return journal.error();
        auto row = journal->step();
        if (!row) return Error{"cannot switch to WAL: " + row.error().message};
        if (!*row || journal->text(0) != "wal") return Error{"cannot switch to WAL journal mode"};
      }  // the statement is finalised before the migrations begin their transactions
      MW_DB_TRY(db_internal::run_migrations(db, db_internal::migrations()));
    }
    impl->schema_version = kLibrarySchemaVersion;
    return {};
  });
  if (!opened) return opened.error();
  return Library(std::move(impl));
}

Result<int64_t> Library::generation() const {
  return impl_->run([&] { return query_int(impl_->db, "SELECT value FROM meta WHERE key = 'generation'"); });
}

Result<std::optional<int64_t>> Library::find_take_by_sha256(std::string_view sha256) const {
  return impl_->run([&] { return take_with_sha256(impl_->db, sha256); });
}

Result<ImportResult> Library::import_take(const TakeMetadata& metadata, std::string_view source_name,
                                          std::string_view original_bytes, const ParsedMotion& parsed,
                                          const ImportOptions& options) {
  return impl_->run([&]() -> Result<ImportResult> {
    const std::string name = trim(source_name);
    const auto fail = [&](const Error& error) { return Error{"importing " + name + ": " + error.message}; };
    MW_DB_TRY(impl_->require_writable());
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
    // A known file is skipped before the costly encoding and without taking the write lock.
    auto known = take_with_sha256(impl_->db, *sha256);
    if (!known) return fail(known.error());
    if (*known) {
      result.outcome = ImportOutcome::skipped;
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

    auto transaction = Transaction::begin(db, Transaction::Kind::write);
    if (!transaction) return fail(transaction.error());
    // Again inside the transaction: another process may have imported the same file meanwhile.
    auto existing = take_with_sha256(db, *sha256);
    if (!existing) return fail(existing.error());
    if (*existing) {
      result.outcome = ImportOutcome::skipped;
      result.take_id = **existing;
      return result;  // the transaction rolls back: nothing was written
    }

    MW_DB_TRY(stage("dance"));
    std::optional<int64_t> dance_id;
    bool dance_changed = false;
    if (!meta->dance.title.empty()) {
      auto id = find_or_create_dance(db, meta->dance, result.warnings, dance_changed);
      if (!id) return fail(id.error());
      dance_id = *id;
    }

    MW_DB_TRY(stage("performers"));
    std::vector<int64_t> performer_ids;
    for (const std::string& performer : meta->performers) {
      auto id = find_or_create_performer(db, performer);
      if (!id) return fail(id.error());
      performer_ids.push_back(*id);
    }

    MW_DB_TRY(stage("take"));
    {
      auto insert = Statement::prepare(
          db,
          "INSERT INTO take (dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count, "
          "joint_count, height_m, source_name, source_format, original_size, sha256, unit_scale, unit_source) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)");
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
    }

    MW_DB_TRY(stage("original"));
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

    MW_DB_TRY(stage("skeleton"));
    {
      auto insert = Statement::prepare(
          db, "INSERT INTO skeleton (take_id, encoding_version, joint_count, json) VALUES (?1, ?2, ?3, ?4)");
      if (!insert) return fail(insert.error());
      insert->bind(1, result.take_id).bind(2, kSkeletonEncodingVersion).bind(3, parsed.skeleton.joint_count());
      insert->bind(4, skeleton_json);
      if (auto status = insert->run(); !status) return fail(status.error());
    }

    MW_DB_TRY(stage("motion"));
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

    MW_DB_TRY(stage("index"));
    if (dance_id && dance_changed) {
      if (auto status = index_dance(db, *dance_id); !status) return fail(status.error());
    } else {
      if (auto status = index_take(db, result.take_id); !status) return fail(status.error());
    }
    if (auto status = bump_generation(db); !status) return fail(status.error());

    MW_DB_TRY(stage("commit"));
    if (auto status = transaction->commit(); !status) return fail(status.error());
    return result;
  });
}

Result<std::vector<TakeRecord>> Library::list_takes(const TakeFilter& filter) const {
  return impl_->run([&]() -> Result<std::vector<TakeRecord>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    auto statement =
        Statement::prepare(db, std::string(kTakeColumns) +
                                   "WHERE (?1 IS NULL OR d.genre = ?1 COLLATE NOCASE) "
                                   "AND (?2 IS NULL OR EXISTS (SELECT 1 FROM take_performer tp JOIN performer p "
                                   "ON p.id = tp.performer_id WHERE tp.take_id = t.id AND p.name = ?2)) "
                                   "AND (?3 IS NULL OR d.title = ?3) ORDER BY t.id");
    if (!statement) return statement.error();
    bind_optional(*statement, 1, filter.genre);
    bind_optional(*statement, 2, filter.performer);
    bind_optional(*statement, 3, filter.dance);
    return collect<TakeRecord>(*statement, [&](const Statement& s) { return take_from_row(db, s); });
  });
}

Result<std::vector<DanceRecord>> Library::list_dances() const {
  return impl_->run([&]() -> Result<std::vector<DanceRecord>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    auto statement = Statement::prepare(db, std::string(kDanceColumns) + "ORDER BY d.title, d.id");
    if (!statement) return statement.error();
    return collect<DanceRecord>(*statement, [&](const Statement& s) { return dance_from_row(db, s); });
  });
}

Result<std::vector<ClipRecord>> Library::list_clips(const ClipFilter& filter) const {
  return impl_->run([&]() -> Result<std::vector<ClipRecord>> {
    auto statement = Statement::prepare(impl_->db, std::string(kClipColumns) +
                                                       "WHERE (?1 IS NULL OR take_id = ?1) "
                                                       "AND (?2 IS NULL OR method = ?2) "
                                                       "AND (?3 IS NULL OR label = ?3) "
                                                       "ORDER BY take_id, begin_frame, id");
    if (!statement) return statement.error();
    if (filter.take_id) {
      statement->bind(1, *filter.take_id);
    } else {
      statement->bind_null(1);
    }
    bind_optional(*statement, 2, filter.method);
    bind_optional(*statement, 3, filter.label);
    return collect<ClipRecord>(*statement, [](const Statement& s) -> Result<ClipRecord> { return clip_from_row(s); });
  });
}

Result<TakeRecord> Library::get_take(int64_t take_id) const {
  return impl_->run([&]() -> Result<TakeRecord> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    auto statement = Statement::prepare(db, std::string(kTakeColumns) + "WHERE t.id = ?1");
    if (!statement) return statement.error();
    statement->bind(1, take_id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return Error{"no take with id " + std::to_string(take_id)};
    return take_from_row(db, *statement);
  });
}

Result<DanceRecord> Library::get_dance(int64_t dance_id) const {
  return impl_->run([&]() -> Result<DanceRecord> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    auto statement = Statement::prepare(db, std::string(kDanceColumns) + "WHERE d.id = ?1");
    if (!statement) return statement.error();
    statement->bind(1, dance_id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return Error{"no dance with id " + std::to_string(dance_id)};
    return dance_from_row(db, *statement);
  });
}

Result<ClipRecord> Library::get_clip(int64_t clip_id) const {
  return impl_->run([&]() -> Result<ClipRecord> {
    auto statement = Statement::prepare(impl_->db, std::string(kClipColumns) + "WHERE id = ?1");
    if (!statement) return statement.error();
    statement->bind(1, clip_id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return Error{"no clip with id " + std::to_string(clip_id)};
    return clip_from_row(*statement);
  });
}

std::string fts_query_from_text(std::string_view text) {
  std::string query;
  size_t i = 0;
  // ASCII white space and control characters separate words (a NUL would end FTS5's string early).
  const auto separator = [](char c) { return static_cast<unsigned char>(c) <= 0x20 || c == 0x7F; };
  while (i < text.size()) {
    while (i < text.size() && separator(text[i])) ++i;
    const size_t begin = i;
    while (i < text.size() && !separator(text[i])) ++i;
    std::string_view word = text.substr(begin, i - begin);
    bool prefix = false;
    while (!word.empty() && word.back() == '*') {
      word.remove_suffix(1);
      prefix = true;
    }
    if (word.empty()) continue;
    if (!query.empty()) query += ' ';
    query += '"';
    for (char c : word) {
      query += c;
      if (c == '"') query += '"';
    }
    query += '"';
    if (prefix) query += '*';
  }
  return query;
}

Result<std::vector<SearchHit>> Library::search(std::string_view text, int limit) const {
  return impl_->run([&]() -> Result<std::vector<SearchHit>> {
    std::vector<SearchHit> hits;
    const std::string query = fts_query_from_text(text);
    if (query.empty() || limit <= 0) return hits;
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    {
      auto statement = Statement::prepare(
          db,
          "SELECT d.id, d.title, snippet(dance_fts, -1, '[', ']', '...', 12), bm25(dance_fts) FROM dance_fts "
          "JOIN dance d ON d.id = dance_fts.rowid WHERE dance_fts MATCH ?1 ORDER BY bm25(dance_fts), d.id LIMIT ?2");
      if (!statement) return statement.error();
      statement->bind(1, query).bind(2, limit);
      auto rows = collect<SearchHit>(*statement, [](const Statement& s) -> Result<SearchHit> {
        return SearchHit{SearchHit::Kind::dance, s.int64(0), s.text(1), "", s.text(2), s.real(3)};
      });
      if (!rows) return rows.error();
      hits = std::move(*rows);
    }
    {
      auto statement = Statement::prepare(
          db,
          "SELECT t.id, ifnull(d.title, ''), t.source_name, snippet(take_fts, -1, '[', ']', '...', 12), "
          "bm25(take_fts) FROM take_fts JOIN take t ON t.id = take_fts.rowid LEFT JOIN dance d ON d.id = t.dance_id "
          "WHERE take_fts MATCH ?1 ORDER BY bm25(take_fts), t.id LIMIT ?2");
      if (!statement) return statement.error();
      statement->bind(1, query).bind(2, limit);
      auto rows = collect<SearchHit>(*statement, [](const Statement& s) -> Result<SearchHit> {
        return SearchHit{SearchHit::Kind::take, s.int64(0), s.text(1), s.text(2), s.text(3), s.real(4)};
      });
      if (!rows) return rows.error();
      hits.insert(hits.end(), rows->begin(), rows->end());
    }
    std::stable_sort(hits.begin(), hits.end(), [](const SearchHit& a, const SearchHit& b) {
      if (a.rank != b.rank) return a.rank < b.rank;
      if (a.kind != b.kind) return a.kind == SearchHit::Kind::dance;
      return a.id < b.id;
    });
    if (hits.size() > static_cast<size_t>(limit)) hits.resize(static_cast<size_t>(limit));
    return hits;
  });
}

Result<ParsedMotion> Library::load_motion(int64_t take_id) const {
  return impl_->run([&]() -> Result<ParsedMotion> {
    sqlite3* db = impl_->db;
    const std::string where = "take " + std::to_string(take_id) + ": ";
    auto statement = Statement::prepare(
        db,
        "SELECT t.frame_count, t.joint_count, t.frame_rate, t.unit_source, s.json, m.data FROM take t "
        "LEFT JOIN skeleton s ON s.take_id = t.id LEFT JOIN motion m ON m.take_id = t.id WHERE t.id = ?1");
    if (!statement) return statement.error();
    statement->bind(1, take_id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return Error{"no take with id " + std::to_string(take_id)};
    if (statement->is_null(4) || statement->is_null(5)) return Error{where + "the skeleton or motion is missing"};
    ParsedMotion parsed;
    parsed.unit_source = statement->text(3);
    auto skeleton = decode_skeleton(statement->text(4));
    if (!skeleton) return Error{where + skeleton.error().message};
    auto motion = decode_motion(statement->blob(5));
    if (!motion) return Error{where + motion.error().message};
    if (motion->frame_count != statement->int64(0) || motion->joint_count != statement->int64(1) ||
        skeleton->joint_count() != motion->joint_count || motion->frame_rate != statement->real(2)) {
      return Error{where + "the motion's " + std::to_string(motion->frame_count) + " frames x " +
                   std::to_string(motion->joint_count) + " joints do not match the record"};
    }
    parsed.skeleton = std::move(*skeleton);
    parsed.motion = std::move(*motion);
    return parsed;
  });
}

Result<std::string> Library::original_bytes(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::string> {
    auto statement = Statement::prepare(
        impl_->db,
        "SELECT t.sha256, o.bytes FROM take t LEFT JOIN original o ON o.take_id = t.id AND o.position = 0 "
        "WHERE t.id = ?1");
    if (!statement) return statement.error();
    statement->bind(1, take_id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return Error{"no take with id " + std::to_string(take_id)};
    const std::string where = "take " + std::to_string(take_id) + ": ";
    if (statement->is_null(1)) return Error{where + "the original bytes are missing"};
    std::string bytes(statement->blob(1));
    // Never hand out damaged bytes as the original.
    auto hash = sha256_hex(bytes);
    if (!hash) return hash.error();
    if (*hash != statement->text(0)) return Error{where + "the original bytes do not match their SHA-256; run check"};
    return bytes;
  });
}

Result<std::vector<StoredFile>> Library::companion_files(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::vector<StoredFile>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    if (auto frames = take_frame_count(db, take_id); !frames) return frames.error();  // the take exists
    auto statement = Statement::prepare(
        db, "SELECT name, sha256, bytes FROM original WHERE take_id = ?1 AND position > 0 ORDER BY position");
    if (!statement) return statement.error();
    statement->bind(1, take_id);
    return collect<StoredFile>(*statement, [&](const Statement& s) -> Result<StoredFile> {
      StoredFile file{s.text(0), std::string(s.blob(2))};
      auto hash = sha256_hex(file.bytes);
      if (!hash) return hash.error();
      if (*hash != s.text(1)) {
        return Error{"take " + std::to_string(take_id) + ": companion file " + file.name +
                     " does not match its SHA-256; run check"};
      }
      return file;
    });
  });
}

namespace {

std::string owner_label(const ScoreOwner& owner) {
  return std::string(owner.kind == ScoreOwner::Kind::take ? "take " : "clip ") + std::to_string(owner.id);
}

const char* owner_column(const ScoreOwner& owner) {
  return owner.kind == ScoreOwner::Kind::take ? "take_id" : "clip_id";
}

// The owner's take, and that the owner exists.
Result<int64_t> owner_take(sqlite3* db, const ScoreOwner& owner) {
  auto statement =
      Statement::prepare(db, owner.kind == ScoreOwner::Kind::take ? "SELECT id FROM take WHERE id = ?1"
                                                                  : "SELECT take_id FROM clip WHERE id = ?1");
  if (!statement) return statement.error();
  statement->bind(1, owner.id);
  auto row = statement->step();
  if (!row) return row.error();
  if (!*row) return Error{"no " + owner_label(owner)};
  return statement->int64(0);
}

Result<Score> decode_score(const std::string& document, int64_t score_id) {
  auto score = read_native_json(document, "score " + std::to_string(score_id));
  if (!score) return score.error();
  return std::move(*score);
}

// Writes the owner's score (native JSON and symbol rows), replacing its previous one, inside the caller's
// transaction. The score must validate. Returns the score's id.
Result<int64_t> write_score(sqlite3* db, const ScoreOwner& owner, const Score& score, std::string_view source) {
  if (auto valid = validate_score(score); !valid)
    return Error{"score of " + owner_label(owner) + ": " + valid.error().message};
  auto take = owner_take(db, owner);
  if (!take) return take.error();
  auto remove = Statement::prepare(db, std::string("DELETE FROM score WHERE ") + owner_column(owner) + " = ?1");
  if (!remove) return remove.error();
  remove->bind(1, owner.id);
  MW_DB_TRY(remove->run());
  auto insert = Statement::prepare(db, std::string("INSERT INTO score (") + owner_column(owner) +
                                           ", source, document, symbol_count) VALUES (?1, ?2, ?3, ?4)");
  if (!insert) return insert.error();
  const std::string document = write_native_json(score);
  insert->bind(1, owner.id).bind(2, source).bind(3, document).bind(4, static_cast<int64_t>(score.symbols.size()));
  MW_DB_TRY(insert->run());
  const int64_t score_id = sqlite3_last_insert_rowid(db);
  auto symbol = Statement::prepare(
      db,
      "INSERT INTO score_symbol (score_id, part, direction, level, start_s, end_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  if (!symbol) return symbol.error();
  for (const Symbol& s : score.symbols) {
    symbol->reset();
    symbol->bind(1, score_id).bind(2, body_part_name(s.part)).bind(3, direction_name(s.direction));
    symbol->bind(4, level_name(s.level)).bind(5, s.start_s).bind(6, s.end_s());
    MW_DB_TRY(symbol->run());
  }
  return score_id;
}

}  // namespace

Result<int64_t> Library::add_clip(int64_t take_id, const ClipSpec& clip) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_DB_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::write);
    if (!transaction) return transaction.error();
    auto frames = take_frame_count(db, take_id);
    if (!frames) return frames.error();
    auto parameters = check_clip(clip, *frames);
    if (!parameters) return parameters.error();
    auto id = insert_clip(db, take_id, clip, *parameters);
    if (!id) return id.error();
    MW_DB_TRY(bump_generation(db));
    MW_DB_TRY(transaction->commit());
    return *id;
  });
}

Result<ClipReplacement> Library::replace_clips_made_by(int64_t take_id, std::string_view method,
                                                       const std::vector<ClipSpec>& clips) {
  return impl_->run([&]() -> Result<ClipReplacement> {
    MW_DB_TRY(impl_->require_writable());
    if (method.empty() || method == kManualClipMethod) {
      return Error{"replacing clips: method \"" + std::string(method) + "\" is not a segmenter's name"};
    }
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::write);
    if (!transaction) return transaction.error();
    auto frames = take_frame_count(db, take_id);
    if (!frames) return frames.error();
    std::vector<std::string> parameters;
    for (const ClipSpec& clip : clips) {
      if (clip.method != method) {
        return Error{"replacing clips made by " + std::string(method) + ": a clip says it was made by \"" +
                     clip.method + "\""};
      }
      auto canonical = check_clip(clip, *frames);
      if (!canonical) return canonical.error();
      parameters.push_back(std::move(*canonical));
    }
    auto remove = Statement::prepare(db, "DELETE FROM clip WHERE take_id = ?1 AND method = ?2");
    if (!remove) return remove.error();
    remove->bind(1, take_id).bind(2, method);
    MW_DB_TRY(remove->run());
    ClipReplacement replacement;
    replacement.replaced = sqlite3_changes(db);
    for (size_t i = 0; i < clips.size(); ++i) {
      auto id = insert_clip(db, take_id, clips[i], parameters[i]);
      if (!id) return id.error();
      replacement.ids.push_back(*id);
      // The clip and its score are one write: a score that fails leaves no clip of this call behind.
      if (clips[i].score) {
        Score score = *clips[i].score;
        score.clip_id = *id;
        auto score_id = write_score(db, ScoreOwner{ScoreOwner::Kind::clip, *id}, score, clips[i].score_source);
        if (!score_id) return score_id.error();
      }
    }
    MW_DB_TRY(bump_generation(db));
    MW_DB_TRY(transaction->commit());
    return replacement;
  });
}

Status Library::remove_clip(int64_t clip_id) {
  return impl_->run([&]() -> Status {
    MW_DB_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::write);
    if (!transaction) return transaction.error();
    auto remove = Statement::prepare(db, "DELETE FROM clip WHERE id = ?1");
    if (!remove) return remove.error();
    remove->bind(1, clip_id);
    MW_DB_TRY(remove->run());
    if (sqlite3_changes(db) != 1) return Error{"no clip with id " + std::to_string(clip_id)};
    MW_DB_TRY(bump_generation(db));
    return transaction->commit();
  });
}

Result<std::vector<CheckProblem>> Library::check() const {
  return impl_->run([&]() -> Result<std::vector<CheckProblem>> {
    sqlite3* db = impl_->db;
    std::vector<CheckProblem> problems;
    const auto problem = [&](int64_t take_id, std::string what) { problems.push_back({take_id, std::move(what)}); };
    // A write transaction (never committed) when possible, for FTS5's own integrity check, which is an INSERT.
    auto transaction = Transaction::begin(db, impl_->read_only ? Transaction::Kind::read : Transaction::Kind::write);
    if (!transaction) return transaction.error();

    {
      auto statement = Statement::prepare(db, "PRAGMA integrity_check");
      if (!statement) return statement.error();
      for (;;) {
        auto row = statement->step();
        if (!row) return row.error();
        if (!*row) break;
        if (const std::string line = statement->text(0); line != "ok") problem(0, "SQLite integrity: " + line);
      }
    }
    {
      auto statement = Statement::prepare(db, "PRAGMA foreign_key_check");
      if (!statement) return statement.error();
      for (;;) {
        auto row = statement->step();
        if (!row) return row.error();
        if (!*row) break;
        problem(0, "foreign key: row " + statement->text(1) + " of " + statement->text(0) +
                       " refers to a missing row of " + statement->text(2));
      }
    }
    if (auto generation = query_int(db, "SELECT value FROM meta WHERE key = 'generation'"); !generation) {
      problem(0, "meta: no generation counter (" + generation.error().message + ")");
    }
    if (!impl_->read_only) {
      for (const char* table : {"dance_fts", "take_fts"}) {
        const std::string sql = std::string("INSERT INTO ") + table + "(" + table + ") VALUES ('integrity-check')";
        if (auto status = exec(db, sql); !status) problem(0, std::string(table) + ": " + status.error().message);
      }
    }

    auto takes = Statement::prepare(
        db,
        "SELECT id, frame_count, joint_count, frame_rate, unit_scale, sha256, original_size, source_name "
        "FROM take ORDER BY id");
    if (!takes) return takes.error();
    for (;;) {
      auto row = takes->step();
      if (!row) return row.error();
      if (!*row) break;
      const int64_t id = takes->int64(0);
      const int64_t frames = takes->int64(1);
      const int64_t joints = takes->int64(2);
      const double frame_rate = takes->real(3);
      const double unit_scale = takes->real(4);
      const std::string sha256 = takes->text(5);
      const int64_t size = takes->int64(6);
      const std::string source_name = takes->text(7);
      const std::string where = "take " + std::to_string(id) + " (" + source_name + "): ";

      auto originals = Statement::prepare(
          db, "SELECT position, name, size, sha256, bytes FROM original WHERE take_id = ?1 ORDER BY position");
      if (!originals) return originals.error();
      originals->bind(1, id);
      bool has_main = false;
      for (;;) {
        auto original_row = originals->step();
        if (!original_row) return original_row.error();
        if (!*original_row) break;
        const int64_t position = originals->int64(0);
        const std::string file = originals->text(1);
        const std::string_view bytes = originals->blob(4);
        const std::string what = position == 0 ? "the original" : "companion file " + file;
        auto hash = sha256_hex(bytes);
        if (!hash) return hash.error();
        // The imported file is checked against the take's record, a companion against its own row.
        const std::string expected_hash = position == 0 ? sha256 : originals->text(3);
        const int64_t expected_size = position == 0 ? size : originals->int64(2);
        if (*hash != expected_hash) {
          problem(id, where + what + " bytes hash to " + *hash + ", the record says " + expected_hash);
        }
        if (static_cast<int64_t>(bytes.size()) != expected_size) {
          problem(id, where + what + " is " + std::to_string(bytes.size()) + " bytes, the record says " +
                          std::to_string(expected_size));
        }
        if (position == 0) {
          has_main = true;
          if (originals->text(3) != sha256 || originals->int64(2) != size || file != source_name) {
            problem(id, where + "the original's row disagrees with the take's name, size or SHA-256");
          }
        }
      }
      if (!has_main) problem(id, where + "the original bytes are missing");

      int skeleton_joints = -1;
      auto skeleton =
          Statement::prepare(db, "SELECT encoding_version, joint_count, json FROM skeleton WHERE take_id = ?1");
      if (!skeleton) return skeleton.error();
      skeleton->bind(1, id);
      auto skeleton_row = skeleton->step();
      if (!skeleton_row) return skeleton_row.error();
      if (!*skeleton_row) {
        problem(id, where + "the skeleton is missing");
      } else if (auto decoded = decode_skeleton(skeleton->text(2)); !decoded) {
        problem(id, where + decoded.error().message);
      } else {
        skeleton_joints = decoded->joint_count();
        if (skeleton_joints != joints || skeleton->int64(1) != joints) {
          problem(id, where + "the skeleton has " + std::to_string(skeleton_joints) + " joints, the record says " +
                          std::to_string(joints));
        }
        if (skeleton->int64(0) != kSkeletonEncodingVersion) problem(id, where + "skeleton encoding_version is wrong");
        if (decoded->unit_scale != unit_scale) problem(id, where + "the skeleton's unit scale differs from the record");
      }

      auto motion = Statement::prepare(
          db, "SELECT format_version, frame_count, joint_count, data FROM motion WHERE take_id = ?1");
      if (!motion) return motion.error();
      motion->bind(1, id);
      auto motion_row = motion->step();
      if (!motion_row) return motion_row.error();
      if (!*motion_row) {
        problem(id, where + "the motion is missing");
      } else if (auto decoded = decode_motion(motion->blob(3)); !decoded) {
        problem(id, where + decoded.error().message);
      } else if (decoded->frame_count != frames || decoded->joint_count != joints || motion->int64(1) != frames ||
                 motion->int64(2) != joints || decoded->frame_rate != frame_rate ||
                 motion->int64(0) != kMotionBlobVersion) {
        problem(id, where + "the motion blob's " + std::to_string(decoded->frame_count) + " frames x " +
                        std::to_string(decoded->joint_count) + " joints at " + std::to_string(decoded->frame_rate) +
                        " fps do not match the record's " + std::to_string(frames) + " x " + std::to_string(joints));
      }

      auto expected = take_fts_values(db, id);
      if (!expected) return expected.error();
      auto stored = stored_fts_row(db, "take_fts", id);
      if (!stored) return stored.error();
      if (!*stored || **stored != *expected) problem(id, where + "the search index is out of step with the record");
    }

    {
      auto clips = Statement::prepare(
          db,
          "SELECT c.id, c.take_id, c.begin_frame, c.end_frame, t.frame_count FROM clip c JOIN take t "
          "ON t.id = c.take_id WHERE c.begin_frame < 0 OR c.end_frame <= c.begin_frame OR "
          "c.end_frame > t.frame_count ORDER BY c.id");
      if (!clips) return clips.error();
      for (;;) {
        auto row = clips->step();
        if (!row) return row.error();
        if (!*row) break;
        problem(clips->int64(1), "clip " + std::to_string(clips->int64(0)) + ": frames [" + clips->text(2) + ", " +
                                     clips->text(3) + ") are not inside its take's " + clips->text(4));
      }
    }

    {
      auto dances = Statement::prepare(db, "SELECT id, title FROM dance ORDER BY id");
      if (!dances) return dances.error();
      for (;;) {
        auto row = dances->step();
        if (!row) return row.error();
        if (!*row) break;
        const int64_t id = dances->int64(0);
        auto expected = dance_fts_values(db, id);
        if (!expected) return expected.error();
        auto stored = stored_fts_row(db, "dance_fts", id);
        if (!stored) return stored.error();
        if (!*stored || **stored != *expected) {
          problem(0, "dance " + std::to_string(id) + " (" + dances->text(1) + "): the search index is out of step");
        }
      }
    }
    for (const auto& [table, records] : {std::pair{"dance_fts", "dance"}, std::pair{"take_fts", "take"}}) {
      auto orphans = Statement::prepare(db, std::string("SELECT rowid FROM ") + table +
                                                " WHERE rowid NOT IN (SELECT id FROM " + records + ") ORDER BY rowid");
      if (!orphans) return orphans.error();
      for (;;) {
        auto row = orphans->step();
        if (!row) return row.error();
        if (!*row) break;
        problem(0, std::string(table) + ": row " + orphans->text(0) + " has no " + records);
      }
    }
    // Every score decodes, validates, and its symbol rows are the document's symbols.
    {
      auto scores = Statement::prepare(
          db,
          "SELECT s.id, coalesce(s.take_id, c.take_id, 0), s.document, s.symbol_count, "
          "(SELECT count(*) FROM score_symbol y WHERE y.score_id = s.id) FROM score s LEFT JOIN clip c ON c.id = "
          "s.clip_id ORDER BY s.id");
      if (!scores) return scores.error();
      for (;;) {
        auto row = scores->step();
        if (!row) return row.error();
        if (!*row) break;
        const std::string label = "score " + scores->text(0);
        auto score = read_native_json(scores->text(2), label);
        if (!score) {
          problem(scores->int64(1), label + " does not decode: " + score.error().message);
          continue;
        }
        if (auto valid = validate_score(*score); !valid)
          problem(scores->int64(1), label + ": " + valid.error().message);
        const int64_t symbols = static_cast<int64_t>(score->symbols.size());
        if (symbols != scores->int64(3) || symbols != scores->int64(4)) {
          problem(scores->int64(1), label + ": " + std::to_string(symbols) + " symbols in the document, " +
                                        scores->text(3) + " recorded, " + scores->text(4) + " rows");
        }
      }
    }
    return problems;
  });
}

Result<std::string> Library::dump() const {
  return impl_->run([&]() -> Result<std::string> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::read);
    if (!transaction) return transaction.error();
    std::string out;
    for (const char* pragma : {"user_version", "application_id"}) {
      auto value = query_int(db, std::string("PRAGMA ") + pragma);
      if (!value) return value.error();
      out += std::string(pragma) + " " + std::to_string(*value) + "\n";
    }
    std::vector<std::string> tables;
    {
      auto schema = Statement::prepare(db, "SELECT type, name, ifnull(sql, '') FROM sqlite_schema ORDER BY type, name");
      if (!schema) return schema.error();
      for (;;) {
        auto row = schema->step();
        if (!row) return row.error();
        if (!*row) break;
        out += "schema " + schema->text(0) + " " + schema->text(1) + ": " + schema->text(2) + "\n";
        if (schema->text(0) == "table" && schema->text(1).rfind("sqlite_", 0) != 0) tables.push_back(schema->text(1));
      }
    }
    for (const std::string& table : tables) {
      auto probe = Statement::prepare(db, "SELECT * FROM " + quote_identifier(table));
      if (!probe) return probe.error();
      const int columns = probe->column_count();
      std::string sql = "SELECT * FROM " + quote_identifier(table) + " ORDER BY ";
      for (int i = 1; i <= columns; ++i) sql += (i > 1 ? ", " : "") + std::to_string(i);
      auto statement = Statement::prepare(db, sql);
      if (!statement) return statement.error();
      out += "table " + table + " (";
      for (int i = 0; i < columns; ++i) out += (i ? ", " : "") + statement->column_name(i);
      out += ")\n";
      for (;;) {
        auto row = statement->step();
        if (!row) return row.error();
        if (!*row) break;
        out += " ";
        for (int i = 0; i < columns; ++i) {
          auto value = format_value(*statement, i);
          if (!value) return value.error();
          out += (i ? ", " : "") + *value;
        }
        out += "\n";
      }
    }
    return out;
  });
}

// ---- scores and compositions ---------------------------------------------------------------------------------

Result<int64_t> Library::save_score(const ScoreOwner& owner, const Score& score, std::string_view source) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_DB_TRY(impl_->require_writable());
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::write);
    if (!transaction) return transaction.error();
    auto score_id = write_score(impl_->db, owner, score, source);
    if (!score_id) return score_id.error();
    MW_DB_TRY(transaction->commit());
    return *score_id;
  });
}

Result<std::optional<Score>> Library::load_score(const ScoreOwner& owner) const {
  return impl_->run([&]() -> Result<std::optional<Score>> {
    sqlite3* db = impl_->db;
    auto take = owner_take(db, owner);
    if (!take) return take.error();
    auto statement =
        Statement::prepare(db, std::string("SELECT id, document FROM score WHERE ") + owner_column(owner) + " = ?1");
    if (!statement) return statement.error();
    statement->bind(1, owner.id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return std::optional<Score>();
    auto score = decode_score(statement->text(1), statement->int64(0));
    if (!score) return score.error();
    return std::optional<Score>(std::move(*score));
  });
}

Result<std::vector<StoredScore>> Library::list_scores() const {
  return impl_->run([&]() -> Result<std::vector<StoredScore>> {
    auto statement = Statement::prepare(
        impl_->db,
        "SELECT s.id, s.take_id, s.clip_id, coalesce(s.take_id, c.take_id), s.source, s.document FROM score s "
        "LEFT JOIN clip c ON c.id = s.clip_id ORDER BY coalesce(s.take_id, c.take_id), s.clip_id IS NOT NULL, "
        "c.begin_frame, s.id");
    if (!statement) return statement.error();
    std::vector<StoredScore> scores;
    for (;;) {
      auto row = statement->step();
      if (!row) return row.error();
      if (!*row) break;
      StoredScore stored;
      stored.id = statement->int64(0);
      stored.owner = statement->is_null(1) ? ScoreOwner{ScoreOwner::Kind::clip, statement->int64(2)}
                                           : ScoreOwner{ScoreOwner::Kind::take, statement->int64(1)};
      stored.take_id = statement->int64(3);
      stored.source = statement->text(4);
      auto score = decode_score(statement->text(5), stored.id);
      if (!score) return score.error();
      stored.score = std::move(*score);
      scores.push_back(std::move(stored));
    }
    return scores;
  });
}

Result<int64_t> Library::save_composition(std::string_view name, std::string_view recipe_json) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_DB_TRY(impl_->require_writable());
    if (name.empty()) return Error{"a composition needs a name"};
    if (!nlohmann::json::accept(recipe_json))
      return Error{"composition " + std::string(name) + ": the recipe is not JSON"};
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::write);
    if (!transaction) return transaction.error();
    auto existing = Statement::prepare(db, "SELECT id FROM composition WHERE name = ?1");
    if (!existing) return existing.error();
    existing->bind(1, name);
    auto row = existing->step();
    if (!row) return row.error();
    if (*row) {
      return Error{"a composition named \"" + std::string(name) + "\" exists (id " +
                   std::to_string(existing->int64(0)) + "): choose another name"};
    }
    auto insert = Statement::prepare(db, "INSERT INTO composition (name, recipe) VALUES (?1, ?2)");
    if (!insert) return insert.error();
    insert->bind(1, name).bind(2, recipe_json);
    MW_DB_TRY(insert->run());
    const int64_t id = sqlite3_last_insert_rowid(db);
    MW_DB_TRY(transaction->commit());
    return id;
  });
}

namespace {

constexpr std::string_view kCompositionColumns = "SELECT id, name, recipe, created_at FROM composition ";

CompositionRecord composition_from_row(const Statement& s) {
  return CompositionRecord{s.int64(0), s.text(1), s.text(2), s.text(3)};
}

}  // namespace

Result<CompositionRecord> Library::get_composition(int64_t composition_id) const {
  return impl_->run([&]() -> Result<CompositionRecord> {
    auto statement = Statement::prepare(impl_->db, std::string(kCompositionColumns) + "WHERE id = ?1");
    if (!statement) return statement.error();
    statement->bind(1, composition_id);
    auto row = statement->step();
    if (!row) return row.error();
    if (!*row) return Error{"no composition with id " + std::to_string(composition_id)};
    return composition_from_row(*statement);
  });
}

Result<std::vector<CompositionRecord>> Library::list_compositions() const {
  return impl_->run([&]() -> Result<std::vector<CompositionRecord>> {
    auto statement = Statement::prepare(impl_->db, std::string(kCompositionColumns) + "ORDER BY id");
    if (!statement) return statement.error();
    std::vector<CompositionRecord> list;
    for (;;) {
      auto row = statement->step();
      if (!row) return row.error();
      if (!*row) break;
      list.push_back(composition_from_row(*statement));
    }
    return list;
  });
}

}  // namespace mw

#undef MW_DB_TRY

// Helpers shared by the files that implement Library (db/impl/library_internal.h).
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
#include "motion/utf8.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace impl {

Status check_text(std::string_view field, std::string_view value) {
  if (first_invalid_utf8(value)) return Error{std::string(field) + ": not valid UTF-8"};
  if (value.find('\0') != std::string_view::npos) return Error{std::string(field) + ": contains a NUL character"};
  return {};
}

// ---- small query helpers -----------------------------------------------------------------------------------

Status bump_generation(sqlite3* db) {
  MW_TRY(exec(db, "UPDATE meta SET value = value + 1 WHERE key = 'generation'"));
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

Result<std::vector<int64_t>> id_column(sqlite3* db, std::string_view sql, int64_t id) {
  auto statement = Statement::prepare(db, sql);
  if (!statement) return statement.error();
  statement->bind(1, id);
  std::vector<int64_t> values;
  for (;;) {
    MW_ASSIGN_OR_RETURN(const bool row, statement->step());
    if (!row) break;
    values.push_back(statement->int64(0));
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

Result<int> take_frame_count(sqlite3* db, int64_t take_id) {
  return get_row<int>(db, "SELECT frame_count FROM take WHERE id = ?1", take_id, no_take_with_id(take_id),
                      [](const Statement& row) { return static_cast<int>(row.int64(0)); });
}

std::string no_take_with_id(int64_t take_id) { return "no take with id " + std::to_string(take_id); }

Result<int> skeleton_take_frame_count(sqlite3* db, int64_t take_id) {
  return get_row<int>(
      db,
      "SELECT t.frame_count, t.kind, ifnull(m.source_kind, ''), ifnull(m.marker_count, 0) FROM take "
      "t LEFT JOIN marker_track m ON m.take_id = t.id WHERE t.id = ?1",
      take_id, no_take_with_id(take_id), [&](const Statement& row) -> Result<int> {
        if (row.text(1) == "marker") {
          return Error{marker_take_refusal(take_id, row.text(2), static_cast<int>(row.int64(3))), ErrorKind::Conflict};
        }
        return static_cast<int>(row.int64(0));
      });
}

}  // namespace impl

}  // namespace mw

// The full-text search index (FTS5) kept in step with dances and takes, and Library::search.
#include "db/library.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>
#include <utility>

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

// ---- search index ------------------------------------------------------------------------------------------

constexpr const char* kDanceFtsColumns[] = {"title", "genre", "choreographer", "tradition", "notes", "tags", "fields"};
constexpr const char* kTakeFtsColumns[] = {"dance_title", "genre",          "choreographer", "tradition",
                                           "dance_notes", "tags",           "dance_fields",  "performers",
                                           "place",       "capture_system", "source_name",   "licence",
                                           "notes",       "take_tags",      "take_fields"};

// The text of a record's archive and local fields, one "name: value" per field, and for a take its source path.
Result<std::string> fields_text(sqlite3* db, std::string_view owner, int64_t id) {
  const std::string sql = "SELECT name || ': ' || value FROM " + std::string(owner) + "_field WHERE " +
                          std::string(owner) + "_id = ?1 ORDER BY position";
  MW_ASSIGN_OR_RETURN(std::vector<std::string> lines, string_column(db, sql, id));
  if (owner == "take") {
    MW_ASSIGN_OR_RETURN(
        std::vector<std::string> paths,
        string_column(db, "SELECT source_path FROM original WHERE take_id = ?1 AND source_path <> '' ORDER BY position",
                      id));
    lines.insert(lines.end(), paths.begin(), paths.end());
  }
  return join_text(lines, "\n");
}

// The dance_fts row a dance should have: title, genre, choreographer, tradition, notes, tags, fields.
Result<std::vector<std::string>> dance_fts_values(sqlite3* db, int64_t dance_id) {
  MW_ASSIGN_OR_RETURN(std::vector<std::string> values,
                      get_row<std::vector<std::string>>(
                          db, "SELECT title, genre, choreographer, tradition, notes FROM dance WHERE id = ?1", dance_id,
                          "no dance with id " + std::to_string(dance_id), [](const Statement& row) {
                            std::vector<std::string> texts;
                            for (int i = 0; i < 5; ++i) texts.push_back(row.text(i));
                            return texts;
                          }));
  auto tags = dance_tags(db, dance_id);
  if (!tags) return tags.error();
  values.push_back(join_text(*tags, ", "));
  MW_ASSIGN_OR_RETURN(std::string fields, fields_text(db, "dance", dance_id));
  values.push_back(std::move(fields));
  return values;
}

// The take_fts row a take should have: its dance's text (empty without a dance), then performers, place,
// capture system, source name, licence, notes and the take's own tags.
Result<std::vector<std::string>> take_fts_values(sqlite3* db, int64_t take_id) {
  struct TakeText {
    std::optional<int64_t> dance_id;
    std::vector<std::string> fields;  // place, capture system, source name, licence, notes
  };
  MW_ASSIGN_OR_RETURN(
      const TakeText take,
      get_row<TakeText>(db,
                        "SELECT dance_id, place, capture_system, source_name, licence, notes FROM take WHERE id = ?1",
                        take_id, no_take_with_id(take_id), [](const Statement& row) {
                          TakeText text;
                          if (!row.is_null(0)) text.dance_id = row.int64(0);
                          for (int i = 1; i < 6; ++i) text.fields.push_back(row.text(i));
                          return text;
                        }));
  std::vector<std::string> values(std::size(kDanceFtsColumns));
  if (take.dance_id) {
    auto dance = dance_fts_values(db, *take.dance_id);
    if (!dance) return dance.error();
    values = std::move(*dance);
  }
  auto performers = take_performers(db, take_id);
  if (!performers) return performers.error();
  values.push_back(join_text(*performers, ", "));
  values.insert(values.end(), take.fields.begin(), take.fields.end());
  auto tags = string_column(db, "SELECT tag FROM take_tag WHERE take_id = ?1 ORDER BY id", take_id);
  if (!tags) return tags.error();
  values.push_back(join_text(*tags, ", "));
  MW_ASSIGN_OR_RETURN(std::string fields, fields_text(db, "take", take_id));
  values.push_back(std::move(fields));
  return values;
}

template <size_t N>
Status write_fts_row(sqlite3* db, std::string_view table, const char* const (&columns)[N], int64_t rowid,
                     const std::vector<std::string>& values) {
  assert(values.size() == N);
  auto remove = Statement::prepare(db, "DELETE FROM " + std::string(table) + " WHERE rowid = ?1");
  if (!remove) return remove.error();
  remove->bind(1, rowid);
  MW_TRY(remove->run());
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
  MW_TRY(write_fts_row(db, "dance_fts", kDanceFtsColumns, dance_id, *values));
  MW_ASSIGN_OR_RETURN(const std::vector<int64_t> ids,
                      id_column(db, "SELECT id FROM take WHERE dance_id = ?1 ORDER BY id", dance_id));
  for (int64_t id : ids) MW_TRY(index_take(db, id));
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

}  // namespace impl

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

namespace {

// The FTS5 query `query` restricted to a take row's own columns (not those it repeats from its dance).
std::string own_take_text_query(const std::string& query) {
  std::string columns;
  for (size_t i = std::size(kDanceFtsColumns); i < std::size(kTakeFtsColumns); ++i) {
    columns += (columns.empty() ? "" : " ") + std::string(kTakeFtsColumns[i]);
  }
  return "{" + columns + "} : (" + query + ")";
}

}  // namespace

Result<std::vector<SearchHit>> Library::search(std::string_view text, int limit) const {
  return impl_->run([&]() -> Result<std::vector<SearchHit>> {
    std::vector<SearchHit> hits;
    std::set<int64_t> inherited_takes;  // takes that match only through their dance's text
    const std::string query = fts_query_from_text(text);
    if (query.empty() || limit <= 0) return hits;
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    {
      auto statement = Statement::prepare(
          db,
          "SELECT d.id, d.title, snippet(dance_fts, -1, '[', ']', '...', 12), bm25(dance_fts) FROM dance_fts "
          "JOIN dance d ON d.id = dance_fts.rowid WHERE dance_fts MATCH ?1 ORDER BY bm25(dance_fts), d.id LIMIT ?2");
      if (!statement) return statement.error();
      statement->bind(1, query).bind(2, limit);
      auto rows = collect<SearchHit>(*statement, [](const Statement& s) -> Result<SearchHit> {
        return SearchHit{SearchHit::Kind::Dance, s.int64(0), s.text(1), "", s.text(2), s.real(3)};
      });
      if (!rows) return rows.error();
      hits = std::move(*rows);
    }
    {
      // A take that matches in its own text (performers, place, notes, tags, ...) is `inherited = 0`; one that
      // matches only through its dance's text, which every take of the dance repeats, is 1.
      auto statement = Statement::prepare(
          db,
          "SELECT t.id, ifnull(d.title, ''), t.source_name, snippet(take_fts, -1, '[', ']', '...', 12), "
          "bm25(take_fts), t.id NOT IN (SELECT rowid FROM take_fts WHERE take_fts MATCH ?3) AS inherited "
          "FROM take_fts JOIN take t ON t.id = take_fts.rowid LEFT JOIN dance d ON d.id = t.dance_id "
          "WHERE take_fts MATCH ?1 ORDER BY inherited, bm25(take_fts), t.id LIMIT ?2");
      if (!statement) return statement.error();
      statement->bind(1, query).bind(2, limit).bind(3, own_take_text_query(query));
      auto rows =
          collect<std::pair<SearchHit, bool>>(*statement, [](const Statement& s) -> Result<std::pair<SearchHit, bool>> {
            return std::pair{SearchHit{SearchHit::Kind::Take, s.int64(0), s.text(1), s.text(2), s.text(3), s.real(4)},
                             s.int64(5) != 0};
          });
      if (!rows) return rows.error();
      for (const auto& [hit, inherited] : *rows) {
        if (inherited) inherited_takes.insert(hit.id);
        hits.push_back(hit);
      }
    }
    // What carries the words itself first: takes that do, then dances, then takes that have them from their dance;
    // by bm25 within each.
    const auto tier = [&inherited_takes](const SearchHit& hit) {
      return hit.kind == SearchHit::Kind::Dance ? 1 : (inherited_takes.count(hit.id) ? 2 : 0);
    };
    std::stable_sort(hits.begin(), hits.end(), [&tier](const SearchHit& a, const SearchHit& b) {
      if (tier(a) != tier(b)) return tier(a) < tier(b);
      if (a.rank != b.rank) return a.rank < b.rank;
      return a.id < b.id;
    });
    if (hits.size() > static_cast<size_t>(limit)) hits.resize(static_cast<size_t>(limit));
    return hits;
  });
}

}  // namespace mw

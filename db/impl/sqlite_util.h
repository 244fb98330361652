// Internal to db/: thin RAII wrappers over the SQLite C API, so that every failure becomes an mw::Error and no
// statement or transaction outlives an early return. Not part of the public API (it includes sqlite3.h).
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "motion/result.h"

namespace mw::impl {

// "what: sqlite's message" for the last failure on `db`.
Error sqlite_error(sqlite3* db, std::string_view what);

// A prepared statement. Bind errors are remembered and reported by the next step(), so call sites stay short.
class Statement {
 public:
  static Result<Statement> prepare(sqlite3* db, std::string_view sql);

  Statement(Statement&& other) noexcept
      : db_(std::exchange(other.db_, nullptr)), stmt_(std::exchange(other.stmt_, nullptr)), bind_rc_(other.bind_rc_) {}
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite. Text and blobs are copied (SQLITE_TRANSIENT) unless `bind_blob_static`.
  Statement& bind(int index, int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind_null(int index);
  Statement& bind_blob(int index, std::string_view bytes);
  // The caller keeps `bytes` alive until the statement is reset or destroyed: avoids copying large originals.
  Statement& bind_blob_static(int index, std::string_view bytes);

  // true: a row is available; false: done.
  Result<bool> step();
  // Steps to completion, for statements that return no rows.
  Status run();
  void reset();

  int column_count() const;
  int column_type(int column) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
  bool is_null(int column) const { return column_type(column) == SQLITE_NULL; }
  int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  // Valid until the next step, reset or destruction.
  std::string_view blob(int column) const;
  std::string column_name(int column) const;

 private:
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  void note_bind(int rc) {
    if (bind_rc_ == SQLITE_OK) bind_rc_ = rc;
  }

  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  int bind_rc_ = SQLITE_OK;
};

// Runs one or more statements that return no rows.
Status exec(sqlite3* db, std::string_view sql);

// Runs a query that returns exactly one integer (PRAGMA user_version, SELECT count(*)).
Result<int64_t> query_int(sqlite3* db, std::string_view sql);

// A transaction that rolls back unless committed: every early return, error or exception leaves the file as it
// was. Writers begin IMMEDIATE so that two writers fail at BEGIN (busy) instead of deadlocking at the first write.
// A reader begun while a transaction is open (Library::read_transaction) joins it: it commits and rolls back
// nothing, so that the outer one keeps one snapshot for all its reads. A writer cannot join: it is refused.
class Transaction {
 public:
  enum class Kind { Read, Write };
  static Result<Transaction> begin(sqlite3* db, Kind kind);

  Transaction(Transaction&& other) noexcept
      : db_(std::exchange(other.db_, nullptr)), joined_(std::exchange(other.joined_, false)) {}
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  Status commit();

 private:
  explicit Transaction(sqlite3* db) : db_(db) {}
  sqlite3* db_ = nullptr;  // null once committed or rolled back, and for a joined reader
  bool joined_ = false;    // a reader inside an outer transaction: committing it is the outer one's business
};

}  // namespace mw::impl

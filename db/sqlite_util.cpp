#include "db/impl/sqlite_util.h"

#include <climits>

namespace mw::impl {

Error sqlite_error(sqlite3* db, std::string_view what) {
  std::string message(what);
  message += ": ";
  message += db ? sqlite3_errmsg(db) : "out of memory";
  const bool full = db && (sqlite3_extended_errcode(db) & 0xff) == SQLITE_FULL;
  return Error{std::move(message), full ? ErrorKind::NoSpace : ErrorKind::Failed};
}

Result<Statement> Statement::prepare(sqlite3* db, std::string_view sql) {
  if (sql.size() > static_cast<size_t>(INT_MAX)) return Error{"SQL text too long"};
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(stmt);
    return sqlite_error(db, "preparing a statement");
  }
  return Statement(db, stmt);
}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = std::exchange(other.db_, nullptr);
    stmt_ = std::exchange(other.stmt_, nullptr);
    bind_rc_ = other.bind_rc_;
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, int64_t value) {
  note_bind(sqlite3_bind_int64(stmt_, index, value));
  return *this;
}

Statement& Statement::bind(int index, double value) {
  note_bind(sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::bind(int index, std::string_view text) {
  note_bind(sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::bind_null(int index) {
  note_bind(sqlite3_bind_null(stmt_, index));
  return *this;
}

Statement& Statement::bind_blob(int index, std::string_view bytes) {
  // A zero-length blob still binds as a blob (not NULL) because the pointer is never null.
  note_bind(sqlite3_bind_blob64(stmt_, index, bytes.empty() ? "" : bytes.data(), bytes.size(), SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::bind_blob_static(int index, std::string_view bytes) {
  note_bind(sqlite3_bind_blob64(stmt_, index, bytes.empty() ? "" : bytes.data(), bytes.size(), SQLITE_STATIC));
  return *this;
}

Result<bool> Statement::step() {
  if (bind_rc_ != SQLITE_OK) {
    std::string message = "binding a parameter: ";
    message += sqlite3_errstr(bind_rc_);
    return Error{std::move(message)};
  }
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return sqlite_error(db_, "running a statement");
}

Status Statement::run() {
  for (;;) {
    auto row = step();
    if (!row) return row.error();
    if (!*row) return {};
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  bind_rc_ = SQLITE_OK;
}

int Statement::column_count() const { return sqlite3_column_count(stmt_); }
int Statement::column_type(int column) const { return sqlite3_column_type(stmt_, column); }
int64_t Statement::int64(int column) const { return sqlite3_column_int64(stmt_, column); }
double Statement::real(int column) const { return sqlite3_column_double(stmt_, column); }

std::string Statement::text(int column) const {
  const auto* data = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  return data ? std::string(data, static_cast<size_t>(size)) : std::string();
}

std::string_view Statement::blob(int column) const {
  const auto* data = static_cast<const char*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  return data ? std::string_view(data, static_cast<size_t>(size)) : std::string_view();
}

std::string Statement::column_name(int column) const {
  const char* name = sqlite3_column_name(stmt_, column);
  return name ? name : "";
}

Status exec(sqlite3* db, std::string_view sql) {
  const std::string text(sql);  // sqlite3_exec wants a terminated string
  char* message = nullptr;
  const int rc = sqlite3_exec(db, text.c_str(), nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return {};
  std::string what = message ? message : sqlite3_errstr(rc);
  sqlite3_free(message);
  return Error{std::move(what), (rc & 0xff) == SQLITE_FULL ? ErrorKind::NoSpace : ErrorKind::Failed};
}

Result<int64_t> query_int(sqlite3* db, std::string_view sql) {
  auto statement = Statement::prepare(db, sql);
  if (!statement) return statement.error();
  auto row = statement->step();
  if (!row) return row.error();
  if (!*row) return Error{"query returned no row: " + std::string(sql)};
  return statement->int64(0);
}

Result<Transaction> Transaction::begin(sqlite3* db, Kind kind) {
  if (!sqlite3_get_autocommit(db)) {
    // Inside an outer transaction a reader joins it, and a writer joins an outer write (Library::write_transaction):
    // the outer one commits or rolls back everything.
    if (kind == Kind::Write && sqlite3_txn_state(db, "main") != SQLITE_TXN_WRITE) {
      return Error{"beginning a transaction: a write cannot run inside a read transaction"};
    }
    Transaction joined(nullptr);
    joined.joined_ = true;
    return joined;
  }
  if (auto status = exec(db, kind == Kind::Write ? "BEGIN IMMEDIATE" : "BEGIN"); !status) {
    return Error{"beginning a transaction: " + status.error().message};
  }
  return Transaction(db);
}

Transaction::~Transaction() {
  // A failed statement may already have rolled back; ROLLBACK then reports an error we have nothing to do with.
  if (db_ && !sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

Status Transaction::commit() {
  if (joined_) return {};
  if (!db_) return Error{"committing: the transaction is no longer active"};
  if (auto status = exec(db_, "COMMIT"); !status) return with_context("committing: ", status.error());
  db_ = nullptr;
  return {};
}

}  // namespace mw::impl

// Library::dump: every row of the file as text, in a deterministic order.
#include <cstdio>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"
#include "db/sha256.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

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

Result<std::string> Library::dump() const {
  return impl_->run([&]() -> Result<std::string> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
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

}  // namespace mw

// Library::check (the whole file verified) and Library::dump (every row as text).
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

namespace {

using nlohmann::json;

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

Result<std::vector<CheckProblem>> Library::check() const {
  return impl_->run([&]() -> Result<std::vector<CheckProblem>> {
    sqlite3* db = impl_->db;
    std::vector<CheckProblem> problems;
    const auto problem = [&](int64_t take_id, std::string what) { problems.push_back({take_id, std::move(what)}); };
    // A write transaction (never committed) when possible, for FTS5's own integrity check, which is an INSERT.
    auto transaction = Transaction::begin(db, impl_->read_only ? Transaction::Kind::Read : Transaction::Kind::Write);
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

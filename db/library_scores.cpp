// Scores of takes and clips, and compositions (recipes under a unique name).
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

std::string owner_label(const ScoreOwner& owner) {
  return std::string(owner.kind == ScoreOwner::Kind::Take ? "take " : "clip ") + std::to_string(owner.id);
}

const char* owner_column(const ScoreOwner& owner) {
  return owner.kind == ScoreOwner::Kind::Take ? "take_id" : "clip_id";
}

// The owner's take, and that the owner exists.
Result<int64_t> owner_take(sqlite3* db, const ScoreOwner& owner) {
  return get_row<int64_t>(db,
                          owner.kind == ScoreOwner::Kind::Take ? "SELECT id FROM take WHERE id = ?1"
                                                               : "SELECT take_id FROM clip WHERE id = ?1",
                          owner.id, "no " + owner_label(owner), [](const Statement& row) { return row.int64(0); });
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
  MW_TRY(remove->run());
  auto insert = Statement::prepare(db, std::string("INSERT INTO score (") + owner_column(owner) +
                                           ", source, document, symbol_count) VALUES (?1, ?2, ?3, ?4)");
  if (!insert) return insert.error();
  const std::string document = write_native_json(score);
  insert->bind(1, owner.id).bind(2, source).bind(3, document).bind(4, static_cast<int64_t>(score.symbols.size()));
  MW_TRY(insert->run());
  const int64_t score_id = sqlite3_last_insert_rowid(db);
  auto symbol = Statement::prepare(
      db,
      "INSERT INTO score_symbol (score_id, part, direction, level, start_s, end_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  if (!symbol) return symbol.error();
  for (const Symbol& s : score.symbols) {
    symbol->reset();
    symbol->bind(1, score_id).bind(2, body_part_name(s.part)).bind(3, direction_name(s.direction));
    symbol->bind(4, level_name(s.level)).bind(5, s.start_s).bind(6, s.end_s());
    MW_TRY(symbol->run());
  }
  return score_id;
}

}  // namespace impl

Result<int64_t> Library::save_score(const ScoreOwner& owner, const Score& score, std::string_view source) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_TRY(impl_->require_writable());
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto score_id = write_score(impl_->db, owner, score, source);
    if (!score_id) return score_id.error();
    MW_TRY(transaction->commit());
    return *score_id;
  });
}

Result<std::vector<int64_t>> Library::save_scores(const std::vector<OwnedScore>& scores) {
  return impl_->run([&]() -> Result<std::vector<int64_t>> {
    MW_TRY(impl_->require_writable());
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    std::vector<int64_t> ids;
    for (const OwnedScore& owned : scores) {
      auto score_id = write_score(impl_->db, owned.owner, owned.score, owned.source);
      if (!score_id) return score_id.error();
      ids.push_back(*score_id);
    }
    MW_TRY(transaction->commit());
    return ids;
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
      stored.owner = statement->is_null(1) ? ScoreOwner{ScoreOwner::Kind::Clip, statement->int64(2)}
                                           : ScoreOwner{ScoreOwner::Kind::Take, statement->int64(1)};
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

Result<int64_t> Library::save_composition(std::string_view name, std::string_view recipe_json,
                                          const std::vector<CompositionSource>& sources) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_TRY(impl_->require_writable());
    if (name.empty()) return Error{"a composition needs a name", ErrorKind::Invalid};
    if (!nlohmann::json::accept(recipe_json))
      return Error{"composition " + std::string(name) + ": the recipe is not JSON", ErrorKind::Invalid};
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto existing = Statement::prepare(db, "SELECT id FROM composition WHERE name = ?1");
    if (!existing) return existing.error();
    existing->bind(1, name);
    auto row = existing->step();
    if (!row) return row.error();
    if (*row) {
      return Error{"a composition named \"" + std::string(name) + "\" exists (id " +
                       std::to_string(existing->int64(0)) + "): choose another name",
                   ErrorKind::Conflict};
    }
    auto insert = Statement::prepare(db, "INSERT INTO composition (name, recipe) VALUES (?1, ?2)");
    if (!insert) return insert.error();
    insert->bind(1, name).bind(2, recipe_json);
    MW_TRY(insert->run());
    const int64_t id = sqlite3_last_insert_rowid(db);
    MW_TRY(write_composition_sources(db, id, sources));
    MW_TRY(transaction->commit());
    return id;
  });
}

}  // namespace mw

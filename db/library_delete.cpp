// Deleting takes, clips, scores and compositions: each one transaction, refused while something refers to the row
// unless cascading, and reporting every row that goes.
#include <algorithm>
#include <set>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

struct ScoreRow {
  int64_t id = 0;
  std::string line;  // "score 5 of clip 7 (imported: x.json)"
};

// The scores of the take (its own and its clips'), of one clip, or the score itself (`owner` nullopt).
Result<std::vector<ScoreRow>> scores_of(sqlite3* db, const std::optional<ScoreOwner>& item, int64_t id) {
  auto statement =
      Statement::prepare(db, !item ? "SELECT id, take_id, clip_id, source FROM score WHERE id = ?1"
                             : item->kind == ScoreOwner::Kind::Take
                                 ? "SELECT id, take_id, clip_id, source FROM score WHERE take_id = ?1 OR clip_id IN "
                                   "(SELECT id FROM clip WHERE take_id = ?1) ORDER BY id"
                                 : "SELECT id, take_id, clip_id, source FROM score WHERE clip_id = ?1 ORDER BY id");
  if (!statement) return statement.error();
  statement->bind(1, id);
  return collect<ScoreRow>(*statement, [](const Statement& s) -> Result<ScoreRow> {
    const std::string owner = s.is_null(1) ? "clip " + s.text(2) : "take " + s.text(1);
    return ScoreRow{s.int64(0), "score " + s.text(0) + " of " + owner + " (" + s.text(3) + ")"};
  });
}

struct ClipRow {
  int64_t id = 0;
  std::string line;  // "clip 4 [0, 30) of take 1"
};

Result<std::vector<ClipRow>> clips_of_take(sqlite3* db, int64_t take_id) {
  auto statement = Statement::prepare(db, "SELECT id, begin_frame, end_frame FROM clip WHERE take_id = ?1 ORDER BY id");
  if (!statement) return statement.error();
  statement->bind(1, take_id);
  return collect<ClipRow>(*statement, [&](const Statement& s) -> Result<ClipRow> {
    return ClipRow{s.int64(0),
                   "clip " + s.text(0) + " [" + s.text(1) + ", " + s.text(2) + ") of take " + std::to_string(take_id)};
  });
}

std::string use_line(const CompositionUse& use) {
  return composition_label(use.composition_id, use.name) + (use.pinned ? ", pinned to " : ", naming ") + use.ref;
}

// Deletes each composition of `uses` once (its pins go with it), listing it in `removed`.
Status delete_compositions(sqlite3* db, const std::vector<CompositionUse>& uses, std::vector<std::string>& removed) {
  std::set<int64_t> done;
  auto remove = Statement::prepare(db, "DELETE FROM composition WHERE id = ?1");
  if (!remove) return remove.error();
  for (const CompositionUse& use : uses) {
    if (!done.insert(use.composition_id).second) continue;
    remove->reset();
    remove->bind(1, use.composition_id);
    MW_TRY(remove->run());
    removed.push_back(composition_label(use.composition_id, use.name));
  }
  return {};
}

Status delete_row(sqlite3* db, std::string_view table, int64_t id) {
  auto remove = Statement::prepare(db, "DELETE FROM " + std::string(table) + " WHERE id = ?1");
  if (!remove) return remove.error();
  remove->bind(1, id);
  MW_TRY(remove->run());
  if (sqlite3_changes(db) != 1)
    return Error{"no " + std::string(table) + " with id " + std::to_string(id), ErrorKind::NotFound};
  return {};
}

// "take 3 from performance 1 (trio)" when the take is in one: deleting the take removes it from its performance.
Status note_performance_of(sqlite3* db, int64_t take_id, std::vector<std::string>& removed) {
  auto statement = Statement::prepare(db,
                                      "SELECT p.id, p.name FROM performance_take m JOIN performance p ON p.id = "
                                      "m.performance_id WHERE m.take_id = ?1");
  if (!statement) return statement.error();
  statement->bind(1, take_id);
  MW_ASSIGN_OR_RETURN(const bool row, statement->step());
  if (row) {
    removed.push_back("take " + std::to_string(take_id) + " from " +
                      performance_label(statement->int64(0), statement->text(1)));
  }
  return {};
}

// The links of a take to the takes it was derived from or that were derived from it: they go with it (the other
// take stays, and is noted).
Status note_derivations_of(sqlite3* db, int64_t take_id, Deletion& deletion) {
  auto statement = Statement::prepare(db,
                                      "SELECT take_id, source_take_id, method FROM take_derivation WHERE take_id = ?1 "
                                      "OR source_take_id = ?1 ORDER BY take_id");
  if (!statement) return statement.error();
  statement->bind(1, take_id);
  for (;;) {
    MW_ASSIGN_OR_RETURN(const bool row, statement->step());
    if (!row) return {};
    const int64_t derived = statement->int64(0);
    const int64_t other = derived == take_id ? statement->int64(1) : derived;
    deletion.removed.push_back("the link of take " + statement->text(0) + " to its source, take " + statement->text(1) +
                               " (" + statement->text(2) + ")");
    deletion.notes.push_back("take " + std::to_string(other) + " stays");
  }
}

// "still referenced by 3 clips, 2 scores and composition 1 (phrase)"
std::string reference_summary(size_t clips, size_t scores, const std::vector<std::string>& compositions) {
  std::vector<std::string> parts;
  if (clips) parts.push_back(std::to_string(clips) + (clips == 1 ? " clip" : " clips"));
  if (scores) parts.push_back(std::to_string(scores) + (scores == 1 ? " score" : " scores"));
  parts.insert(parts.end(), compositions.begin(), compositions.end());
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
  return out;
}

}  // namespace

Result<Deletion> Library::delete_take(int64_t take_id, bool cascade) {
  return impl_->run([&]() -> Result<Deletion> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_TRY(take_frame_count(db, take_id));  // the take exists
    MW_ASSIGN_OR_RETURN(const std::vector<ClipRow> clips, clips_of_take(db, take_id));
    MW_ASSIGN_OR_RETURN(const std::vector<ScoreRow> scores,
                        scores_of(db, ScoreOwner{ScoreOwner::Kind::Take, take_id}, take_id));
    std::vector<int64_t> clip_ids;
    for (const ClipRow& clip : clips) clip_ids.push_back(clip.id);
    MW_ASSIGN_OR_RETURN(const std::vector<CompositionUse> uses, compositions_naming(db, clip_ids, take_id));
    std::vector<std::string> use_lines;  // each composition once
    for (const CompositionUse& use : uses) {
      const std::string label = composition_label(use.composition_id, use.name);
      if (std::find(use_lines.begin(), use_lines.end(), label) == use_lines.end()) use_lines.push_back(label);
    }
    if (!cascade && (!clips.empty() || !scores.empty() || !uses.empty())) {
      return Error{"take " + std::to_string(take_id) + " is still referenced by " +
                       reference_summary(clips.size(), scores.size(), use_lines),
                   ErrorKind::Referenced};
    }
    Deletion deletion;
    MW_TRY(delete_compositions(db, uses, deletion.removed));
    for (const ScoreRow& score : scores) deletion.removed.push_back(score.line);
    for (const ClipRow& clip : clips) deletion.removed.push_back(clip.line);
    MW_TRY(note_performance_of(db, take_id, deletion.removed));
    MW_TRY(note_derivations_of(db, take_id, deletion));
    MW_ASSIGN_OR_RETURN(const int64_t marker,
                        query_int(db, "SELECT count(*) FROM marker_track WHERE take_id = " + std::to_string(take_id)));
    // Its originals, skeleton, motion or marker tracks, derivation links, performers' credits, tags, clips, scores and
    // place in a performance go with it (ON DELETE CASCADE).
    MW_TRY(delete_row(db, "take", take_id));
    deletion.removed.push_back("take " + std::to_string(take_id) + " with its original files, " +
                               (marker > 0 ? "marker tracks" : "skeleton and motion"));
    auto unindex = Statement::prepare(db, "DELETE FROM take_fts WHERE rowid = ?1");
    if (!unindex) return unindex.error();
    unindex->bind(1, take_id);
    MW_TRY(unindex->run());
    MW_TRY(bump_generation(db));
    MW_TRY(transaction->commit());
    return deletion;
  });
}

Result<Deletion> Library::delete_clip(int64_t clip_id, bool cascade) {
  return impl_->run([&]() -> Result<Deletion> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const std::vector<ScoreRow> scores,
                        scores_of(db, ScoreOwner{ScoreOwner::Kind::Clip, clip_id}, clip_id));
    MW_ASSIGN_OR_RETURN(const std::vector<CompositionUse> uses, compositions_naming(db, {clip_id}, std::nullopt));
    Deletion deletion;
    std::vector<CompositionUse> orphaned;
    std::vector<std::string> orphan_lines;
    for (const CompositionUse& use : uses) {
      if (use.pinned) {
        deletion.notes.push_back(composition_label(use.composition_id, use.name) + " keeps its pin of " + use.ref +
                                 " and still exports the same");
      } else {
        orphaned.push_back(use);
        orphan_lines.push_back(use_line(use) + " without a pin");
      }
    }
    if (!cascade && (!scores.empty() || !orphaned.empty())) {
      MW_TRY(delete_row(db, "clip", clip_id));  // says "no clip with id N" when there is none
      return Error{"clip " + std::to_string(clip_id) + " is still referenced by " +
                       reference_summary(0, scores.size(), orphan_lines),
                   ErrorKind::Referenced};
    }
    MW_TRY(delete_compositions(db, orphaned, deletion.removed));
    for (const ScoreRow& score : scores) deletion.removed.push_back(score.line);
    MW_TRY(delete_row(db, "clip", clip_id));
    deletion.removed.push_back("clip " + std::to_string(clip_id));
    MW_TRY(bump_generation(db));
    MW_TRY(transaction->commit());
    return deletion;
  });
}

Result<Deletion> Library::delete_score(int64_t score_id) {
  return impl_->run([&]() -> Result<Deletion> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const std::vector<ScoreRow> scores, scores_of(db, std::nullopt, score_id));
    MW_TRY(delete_row(db, "score", score_id));  // its symbol rows go with it
    Deletion deletion;
    for (const ScoreRow& score : scores) deletion.removed.push_back(score.line);
    MW_TRY(transaction->commit());
    return deletion;
  });
}

Result<Deletion> Library::delete_composition(int64_t composition_id) {
  return impl_->run([&]() -> Result<Deletion> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const CompositionRecord composition, read_composition_record(db, composition_id));
    MW_TRY(delete_row(db, "composition", composition_id));  // its pins go with it
    Deletion deletion;
    deletion.removed.push_back(composition_label(composition.id, composition.name));
    MW_TRY(transaction->commit());
    return deletion;
  });
}

Result<Deletion> Library::delete_dance(int64_t dance_id) {
  return impl_->run([&]() -> Result<Deletion> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Write));
    MW_ASSIGN_OR_RETURN(const DanceRecord dance, get_dance_record(db, dance_id));
    if (dance.take_count > 0) {
      return Error{"dance " + std::to_string(dance_id) + " (" + dance.info.title + ") still has " +
                       std::to_string(dance.take_count) + (dance.take_count == 1 ? " take" : " takes") +
                       "; move them to another dance with edit take ID --dance TITLE first",
                   ErrorKind::Referenced};
    }
    MW_TRY(delete_row(db, "dance", dance_id));  // its tags and fields go with it
    MW_ASSIGN_OR_RETURN(Statement unindex, Statement::prepare(db, "DELETE FROM dance_fts WHERE rowid = ?1"));
    unindex.bind(1, dance_id);
    MW_TRY(unindex.run());
    Deletion deletion;
    deletion.removed.push_back("dance " + std::to_string(dance_id) + " (" + dance.info.title + ")");
    MW_TRY(transaction.commit());
    return deletion;
  });
}

}  // namespace mw

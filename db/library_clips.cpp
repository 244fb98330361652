// Clips: ranges of a take, added by hand, replaced by a segmenter (with their scores), removed.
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
#include "motion/frame_range.h"
#include "motion/text_scan.h"
#include "motion/units.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

using nlohmann::json;

// ---- clips -------------------------------------------------------------------------------------------------

// Checks a clip against its take's length; returns its parameters as canonical JSON (sorted keys).
Result<std::string> check_clip(const ClipSpec& clip, int frame_count) {
  const std::string where = "clip [" + std::to_string(clip.begin_frame) + ", " + std::to_string(clip.end_frame) + ")";
  if (clip.begin_frame < 0 || clip.begin_frame >= clip.end_frame || clip.end_frame > frame_count) {
    return Error{where + ": not a non-empty range inside the take's " + std::to_string(frame_count) + " frames"};
  }
  if (trim(clip.method).empty() || trim(clip.method) != clip.method) {
    return Error{where + ": method \"" + clip.method + "\" is empty or has surrounding white space"};
  }
  MW_TRY(check_text(where + ": method", clip.method));
  MW_TRY(check_text(where + ": label", clip.label));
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
  MW_TRY(insert->run());
  return sqlite3_last_insert_rowid(db);
}

// A score of a clip about to be replaced that was not made by segmenting (notated by hand, imported, generated).
struct HandScore {
  int64_t id = 0;
  int64_t clip_id = 0;
  FrameRange frames;
  std::string source;
  std::string document;
};

Result<std::vector<HandScore>> hand_scores_of(sqlite3* db, int64_t take_id, std::string_view method) {
  auto statement = Statement::prepare(
      db,
      "SELECT s.id, s.clip_id, c.begin_frame, c.end_frame, s.source, s.document FROM score s JOIN clip c ON "
      "c.id = s.clip_id WHERE c.take_id = ?1 AND c.method = ?2 AND s.source NOT LIKE 'segmented from %' "
      "ORDER BY s.id");
  if (!statement) return statement.error();
  statement->bind(1, take_id).bind(2, method);
  return collect<HandScore>(*statement, [](const Statement& s) -> Result<HandScore> {
    return HandScore{
        s.int64(0), s.int64(1), {static_cast<int>(s.int64(2)), static_cast<int>(s.int64(3))}, s.text(4), s.text(5)};
  });
}

// The new clip of exactly these frames, if any.
std::optional<size_t> clip_with_frames(const std::vector<ClipSpec>& clips, const FrameRange& frames) {
  for (size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].begin_frame == frames.begin && clips[i].end_frame == frames.end) return i;
  }
  return std::nullopt;
}

// Keeps the clips of hand-made scores that no new clip can take (they become manual clips), before the old clips
// are removed; returns the scores to move once the new clips exist.
Result<std::vector<HandScore>> keep_or_plan_moves(sqlite3* db, const std::vector<HandScore>& scores,
                                                  const std::vector<ClipSpec>& clips, ClipReplacement& replacement) {
  std::vector<HandScore> moves;
  auto keep = Statement::prepare(db, "UPDATE clip SET method = 'manual' WHERE id = ?1");
  if (!keep) return keep.error();
  for (const HandScore& score : scores) {
    if (clip_with_frames(clips, score.frames)) {
      moves.push_back(score);
      continue;
    }
    keep->reset();
    keep->bind(1, score.clip_id);
    MW_TRY(keep->run());
    replacement.scores.push_back({score.id, score.clip_id, std::nullopt, score.source});
  }
  return moves;
}

// Moves each score to the new clip of its frames (replacing the slice the segmenter gave that clip).
Status move_scores(sqlite3* db, const std::vector<HandScore>& moves, const std::vector<ClipSpec>& clips,
                   ClipReplacement& replacement) {
  for (const HandScore& moved : moves) {
    const size_t index = *clip_with_frames(clips, moved.frames);
    const int64_t clip_id = replacement.ids[index];
    MW_ASSIGN_OR_RETURN(Score score, read_native_json(moved.document, "score " + std::to_string(moved.id)));
    score.clip_id = clip_id;
    MW_ASSIGN_OR_RETURN(const int64_t id,
                        write_score(db, ScoreOwner{ScoreOwner::Kind::Clip, clip_id}, score, moved.source));
    replacement.scores.push_back({id, moved.clip_id, clip_id, moved.source});
  }
  return {};
}

// The compositions that name a clip about to be replaced; an unpinned one would be orphaned.
Result<std::vector<CompositionUse>> check_clip_users(sqlite3* db, int64_t take_id, std::string_view method,
                                                     bool orphan_unpinned) {
  std::vector<int64_t> ids;
  auto statement = Statement::prepare(db, "SELECT id FROM clip WHERE take_id = ?1 AND method = ?2 ORDER BY id");
  if (!statement) return statement.error();
  statement->bind(1, take_id).bind(2, method);
  for (;;) {
    MW_ASSIGN_OR_RETURN(const bool row, statement->step());
    if (!row) break;
    ids.push_back(statement->int64(0));
  }
  MW_ASSIGN_OR_RETURN(std::vector<CompositionUse> uses, compositions_naming(db, ids, std::nullopt));
  std::string orphans;
  for (const CompositionUse& use : uses) {
    if (use.pinned) continue;
    orphans +=
        (orphans.empty() ? "" : ", ") + composition_label(use.composition_id, use.name) + ", which names " + use.ref;
  }
  if (!orphans.empty() && !orphan_unpinned) {
    return Error{"replacing the " + std::string(method) + " clips of take " + std::to_string(take_id) +
                     " would orphan " + orphans + " (saved without a pin, before schema 4)",
                 ErrorKind::Referenced};
  }
  return uses;
}

}  // namespace

Result<int64_t> Library::add_clip(int64_t take_id, const ClipSpec& clip) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto frames = skeleton_take_frame_count(db, take_id);
    if (!frames) return frames.error();
    auto parameters = check_clip(clip, *frames);
    if (!parameters) return parameters.error();
    auto id = insert_clip(db, take_id, clip, *parameters);
    if (!id) return id.error();
    MW_TRY(bump_generation(db));
    MW_TRY(transaction->commit());
    return *id;
  });
}

Result<ClipReplacement> Library::replace_clips_made_by(int64_t take_id, std::string_view method,
                                                       const std::vector<ClipSpec>& clips, bool orphan_unpinned) {
  return impl_->run([&]() -> Result<ClipReplacement> {
    MW_TRY(impl_->require_writable());
    if (method.empty() || method == kManualClipMethod) {
      return Error{"replacing clips: method \"" + std::string(method) + "\" is not a segmenter's name"};
    }
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto frames = skeleton_take_frame_count(db, take_id);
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
    ClipReplacement replacement;
    MW_ASSIGN_OR_RETURN(const std::vector<HandScore> hand_scores, hand_scores_of(db, take_id, method));
    MW_ASSIGN_OR_RETURN(const std::vector<HandScore> moves, keep_or_plan_moves(db, hand_scores, clips, replacement));
    // After keeping: a kept clip (now manual) is not replaced, so what names it is not touched.
    MW_ASSIGN_OR_RETURN(replacement.compositions, check_clip_users(db, take_id, method, orphan_unpinned));
    auto remove = Statement::prepare(db, "DELETE FROM clip WHERE take_id = ?1 AND method = ?2");
    if (!remove) return remove.error();
    remove->bind(1, take_id).bind(2, method);
    MW_TRY(remove->run());
    replacement.replaced = sqlite3_changes(db);
    for (size_t i = 0; i < clips.size(); ++i) {
      auto id = insert_clip(db, take_id, clips[i], parameters[i]);
      if (!id) return id.error();
      replacement.ids.push_back(*id);
      // The clip and its score are one write: a score that fails leaves no clip of this call behind.
      if (clips[i].score) {
        Score score = *clips[i].score;
        score.clip_id = *id;
        auto score_id = write_score(db, ScoreOwner{ScoreOwner::Kind::Clip, *id}, score, clips[i].score_source);
        if (!score_id) return score_id.error();
      }
    }
    MW_TRY(move_scores(db, moves, clips, replacement));
    MW_TRY(bump_generation(db));
    MW_TRY(transaction->commit());
    return replacement;
  });
}

Status Library::remove_clip(int64_t clip_id) {
  return impl_->run([&]() -> Status {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto remove = Statement::prepare(db, "DELETE FROM clip WHERE id = ?1");
    if (!remove) return remove.error();
    remove->bind(1, clip_id);
    MW_TRY(remove->run());
    if (sqlite3_changes(db) != 1) return Error{"no clip with id " + std::to_string(clip_id), ErrorKind::NotFound};
    MW_TRY(bump_generation(db));
    return transaction->commit();
  });
}

}  // namespace mw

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

}  // namespace

Result<int64_t> Library::add_clip(int64_t take_id, const ClipSpec& clip) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto frames = take_frame_count(db, take_id);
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
                                                       const std::vector<ClipSpec>& clips) {
  return impl_->run([&]() -> Result<ClipReplacement> {
    MW_TRY(impl_->require_writable());
    if (method.empty() || method == kManualClipMethod) {
      return Error{"replacing clips: method \"" + std::string(method) + "\" is not a segmenter's name"};
    }
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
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
    MW_TRY(remove->run());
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
        auto score_id = write_score(db, ScoreOwner{ScoreOwner::Kind::Clip, *id}, score, clips[i].score_source);
        if (!score_id) return score_id.error();
      }
    }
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
    if (sqlite3_changes(db) != 1) return Error{"no clip with id " + std::to_string(clip_id)};
    MW_TRY(bump_generation(db));
    return transaction->commit();
  });
}

}  // namespace mw

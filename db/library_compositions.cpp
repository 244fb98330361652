// Stored compositions' pins (composition_source: what each step read) and who names a clip or take.
#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"
#include "db/motion_blob.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

Result<std::string> motion_content_sha256(const Skeleton& skeleton, const Motion& motion) {
  MW_ASSIGN_OR_RETURN(const std::string blob, encode_motion(motion));
  return sha256_hex(encode_skeleton(skeleton) + "\n" + blob);
}

namespace {

constexpr std::string_view kCompositionColumns = "SELECT id, name, recipe, created_at FROM composition ";

CompositionRecord composition_from_row(const Statement& row) {
  return CompositionRecord{row.int64(0), row.text(1), row.text(2), row.text(3)};
}

}  // namespace

namespace impl {

std::string composition_label(int64_t id, std::string_view name) {
  return "composition " + std::to_string(id) + " (" + std::string(name) + ")";
}

std::optional<ScoreOwner> parse_library_ref(std::string_view ref) {
  const bool clip = ref.starts_with("clip:");
  if (!clip && !ref.starts_with("take:")) return std::nullopt;
  const std::string_view rest = ref.substr(5);
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), id);
  if (ec != std::errc() || id <= 0) return std::nullopt;
  return ScoreOwner{clip ? ScoreOwner::Kind::Clip : ScoreOwner::Kind::Take, id};
}

std::vector<std::string> recipe_refs(std::string_view recipe_json) {
  const nlohmann::json recipe = nlohmann::json::parse(recipe_json, nullptr, /*allow_exceptions=*/false);
  std::vector<std::string> refs;
  if (!recipe.is_object() || !recipe.contains("clips") || !recipe["clips"].is_array()) return refs;
  for (const auto& step : recipe["clips"]) {
    if (step.is_object() && step.contains("ref") && step["ref"].is_string()) {
      refs.push_back(step["ref"].get<std::string>());
    }
  }
  return refs;
}

Result<CompositionRecord> read_composition_record(sqlite3* db, int64_t composition_id) {
  return get_row<CompositionRecord>(db, std::string(kCompositionColumns) + "WHERE id = ?1", composition_id,
                                    "no composition with id " + std::to_string(composition_id), composition_from_row);
}

Status write_composition_sources(sqlite3* db, int64_t composition_id, const std::vector<CompositionSource>& sources) {
  auto insert = Statement::prepare(db,
                                   "INSERT INTO composition_source (composition_id, position, ref, take_id, clip_id, "
                                   "begin_frame, end_frame, motion_sha256, score) VALUES (?1, ?2, ?3, ?4, ?5, ?6, "
                                   "?7, ?8, ?9)");
  if (!insert) return insert.error();
  for (const CompositionSource& source : sources) {
    insert->reset();
    insert->bind(1, composition_id).bind(2, source.position).bind(3, source.ref).bind(4, source.take_id);
    if (source.clip_id) {
      insert->bind(5, *source.clip_id);
    } else {
      insert->bind_null(5);
    }
    insert->bind(6, source.begin_frame).bind(7, source.end_frame).bind(8, source.motion_sha256);
    if (source.score_json) {
      insert->bind(9, *source.score_json);
    } else {
      insert->bind_null(9);
    }
    if (auto status = insert->run(); !status) {
      return Error{"pinning step " + std::to_string(source.position) + " (" + source.ref +
                   "): " + status.error().message};
    }
  }
  return {};
}

Result<std::vector<CompositionSource>> read_composition_sources(sqlite3* db, int64_t composition_id) {
  auto statement = Statement::prepare(db,
                                      "SELECT position, ref, take_id, clip_id, begin_frame, end_frame, motion_sha256, "
                                      "score FROM composition_source WHERE composition_id = ?1 ORDER BY position");
  if (!statement) return statement.error();
  statement->bind(1, composition_id);
  return collect<CompositionSource>(*statement, [](const Statement& s) -> Result<CompositionSource> {
    CompositionSource source;
    source.position = static_cast<int>(s.int64(0));
    source.ref = s.text(1);
    source.take_id = s.int64(2);
    if (!s.is_null(3)) source.clip_id = s.int64(3);
    source.begin_frame = static_cast<int>(s.int64(4));
    source.end_frame = static_cast<int>(s.int64(5));
    source.motion_sha256 = s.text(6);
    if (!s.is_null(7)) source.score_json = s.text(7);
    return source;
  });
}

Result<std::vector<CompositionUse>> compositions_naming(sqlite3* db, const std::vector<int64_t>& clip_ids,
                                                        std::optional<int64_t> take_id) {
  const auto names_clip = [&](int64_t id) { return std::find(clip_ids.begin(), clip_ids.end(), id) != clip_ids.end(); };
  auto statement = Statement::prepare(
      db,
      "SELECT c.id, c.name, c.recipe, (SELECT count(*) FROM composition_source s WHERE s.composition_id = c.id) "
      "FROM composition c ORDER BY c.id");
  if (!statement) return statement.error();
  std::vector<CompositionUse> uses;
  for (;;) {
    MW_ASSIGN_OR_RETURN(const bool row, statement->step());
    if (!row) break;
    const int64_t id = statement->int64(0);
    const std::string name = statement->text(1);
    if (statement->int64(3) > 0) {
      MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> sources, read_composition_sources(db, id));
      for (const CompositionSource& source : sources) {
        if ((source.clip_id && names_clip(*source.clip_id)) || (take_id && source.take_id == *take_id)) {
          uses.push_back({id, name, source.ref, true});
        }
      }
      continue;
    }
    for (const std::string& ref : recipe_refs(statement->text(2))) {
      const std::optional<ScoreOwner> named = parse_library_ref(ref);
      if (!named) continue;
      const bool is_clip = named->kind == ScoreOwner::Kind::Clip;
      if ((is_clip && names_clip(named->id)) || (!is_clip && take_id && named->id == *take_id)) {
        uses.push_back({id, name, ref, false});
      }
    }
  }
  return uses;
}

}  // namespace impl

Result<std::vector<CompositionSource>> Library::composition_sources(int64_t composition_id) const {
  return impl_->run([&]() -> Result<std::vector<CompositionSource>> {
    MW_TRY(read_composition_record(impl_->db, composition_id));
    return read_composition_sources(impl_->db, composition_id);
  });
}

Result<std::vector<CompositionUse>> Library::find_compositions_using(const ScoreOwner& item) const {
  return impl_->run([&]() -> Result<std::vector<CompositionUse>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    if (item.kind == ScoreOwner::Kind::Clip) return compositions_naming(db, {item.id}, std::nullopt);
    MW_ASSIGN_OR_RETURN(const int frames, take_frame_count(db, item.id));
    (void)frames;  // the take exists
    std::vector<int64_t> clips;
    auto statement = Statement::prepare(db, "SELECT id FROM clip WHERE take_id = ?1 ORDER BY id");
    if (!statement) return statement.error();
    statement->bind(1, item.id);
    for (;;) {
      MW_ASSIGN_OR_RETURN(const bool row, statement->step());
      if (!row) break;
      clips.push_back(statement->int64(0));
    }
    return compositions_naming(db, clips, item.id);
  });
}

Result<CompositionRecord> Library::get_composition(int64_t composition_id) const {
  return impl_->run([&] { return read_composition_record(impl_->db, composition_id); });
}

Result<std::vector<CompositionRecord>> Library::list_compositions() const {
  return impl_->run([&]() -> Result<std::vector<CompositionRecord>> {
    MW_ASSIGN_OR_RETURN(Statement statement,
                        Statement::prepare(impl_->db, std::string(kCompositionColumns) + "ORDER BY id"));
    return collect<CompositionRecord>(statement, composition_from_row);
  });
}

}  // namespace mw

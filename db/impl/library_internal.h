// Internal to db/ (not installed): the helpers shared by the files that implement Library. Each group is defined
// in the file named above it; all run inside the caller's transaction.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/impl/sqlite_util.h"
#include "db/records.h"
#include "laban/score.h"
#include "motion/motion_file.h"
#include "motion/result.h"

namespace mw::impl {

// library_internal.cpp
Status check_text(std::string_view field, std::string_view value);  // valid UTF-8 without NUL characters
Status bump_generation(sqlite3* db);  // the library's generation, counted up by every motion or clip change
// The first column of `sql`'s rows, with `id` bound to ?1.
Result<std::vector<std::string>> string_column(sqlite3* db, std::string_view sql, int64_t id);
Result<std::vector<int64_t>> id_column(sqlite3* db, std::string_view sql, int64_t id);
Result<std::vector<std::string>> dance_tags(sqlite3* db, int64_t dance_id);
Result<std::vector<std::string>> take_performers(sqlite3* db, int64_t take_id);
Result<int> take_frame_count(sqlite3* db, int64_t take_id);  // and that the take exists
// The same for a take that must have a skeleton: a marker take is refused (marker_take_refusal, Invalid).
Result<int> skeleton_take_frame_count(sqlite3* db, int64_t take_id);

// "no take with id 7": the NotFound message of every lookup of a take by id.
std::string no_take_with_id(int64_t take_id);

// library.cpp: the take's and the dance's record, inside the caller's transaction.
Result<TakeRecord> get_take_record(sqlite3* db, int64_t take_id);
Result<DanceRecord> get_dance_record(sqlite3* db, int64_t dance_id);

// The one row `sql` selects with `key` bound to ?1, converted by `convert` (returning T or Result<T>); an error of
// kind NotFound saying `missing` when there is none. Every lookup by id or name goes through here.
template <class T, class Key, class Convert>
Result<T> get_row(sqlite3* db, std::string_view sql, const Key& key, std::string missing, Convert&& convert) {
  MW_ASSIGN_OR_RETURN(Statement statement, Statement::prepare(db, sql));
  statement.bind(1, key);
  MW_ASSIGN_OR_RETURN(const bool row, statement.step());
  if (!row) return Error{std::move(missing), ErrorKind::NotFound};
  return convert(statement);
}

// Steps `statement` to the end, converting every row with `convert`.
template <class T, class Convert>
Result<std::vector<T>> collect(impl::Statement& statement, Convert&& convert) {
  std::vector<T> items;
  for (;;) {
    auto row = statement.step();
    if (!row) return row.error();
    if (!*row) break;
    Result<T> item = convert(statement);
    if (!item) return item.error();
    items.push_back(std::move(*item));
  }
  return items;
}

// library_import.cpp: metadata checks, and finding or creating a dance (filling its empty fields, adding tags;
// `changed` when its text changed) or a performer by name.
Status check_date(std::string_view date);
Result<TakeMetadata> normalise(const TakeMetadata& given);
Status check_parsed(const ParsedMotion& parsed);
Result<int64_t> find_or_create_dance(sqlite3* db, const DanceInfo& dance, std::vector<std::string>& warnings,
                                     bool& changed);
Result<int64_t> find_or_create_performer(sqlite3* db, const std::string& name);

// library_fields.cpp: archive and local fields (RecordField) of a dance ("dance") or take ("take"), in order.
// normalise_fields trims names and values and checks them (`where` names the record in messages).
Result<std::vector<RecordField>> normalise_fields(std::string_view where, const std::vector<RecordField>& fields);
Result<std::vector<RecordField>> read_fields(sqlite3* db, std::string_view owner, int64_t id);
Status write_fields(sqlite3* db, std::string_view owner, int64_t id, const std::vector<RecordField>& fields);
// Applies set/unset (TakeEdit::set_fields) to `fields`; appends one line per change to `changes`.
std::vector<RecordField> edited_fields(const std::vector<RecordField>& fields, const std::vector<RecordField>& set,
                                       const std::vector<std::string>& unset, std::vector<std::string>& changes);

// library_search.cpp: the search rows of a dance or take, as they should be and as they are stored.
Result<std::vector<std::string>> dance_fts_values(sqlite3* db, int64_t dance_id);
Result<std::vector<std::string>> take_fts_values(sqlite3* db, int64_t take_id);
Status index_take(sqlite3* db, int64_t take_id);
Status index_dance(sqlite3* db, int64_t dance_id);
Result<std::optional<std::vector<std::string>>> stored_fts_row(sqlite3* db, std::string_view table, int64_t rowid);

// library_scores.cpp: writes the owner's score (replacing its previous one); the score must validate.
Result<int64_t> write_score(sqlite3* db, const ScoreOwner& owner, const Score& score, std::string_view source);

// library_compositions.cpp
Status write_composition_sources(sqlite3* db, int64_t composition_id, const std::vector<CompositionSource>& sources);
Result<std::vector<CompositionSource>> read_composition_sources(sqlite3* db, int64_t composition_id);
// The compositions naming any of `clip_ids` (pinned: through composition_source.clip_id; unpinned: through the
// recipe's clip:ID references), and, when `take_id` is set, those naming the take (take:ID, or pinned to it).
Result<std::vector<CompositionUse>> compositions_naming(sqlite3* db, const std::vector<int64_t>& clip_ids,
                                                        std::optional<int64_t> take_id);
// A reference's kind and id: "clip:7" -> {Clip, 7}, "take:3:0-10" -> {Take, 3}; nullopt for a file.
std::optional<ScoreOwner> parse_library_ref(std::string_view ref);
// The "ref" of every step of a recipe (JSON); empty when it is not one.
std::vector<std::string> recipe_refs(std::string_view recipe_json);
Result<CompositionRecord> read_composition_record(sqlite3* db, int64_t composition_id);
// "composition 4 (phrase)"
std::string composition_label(int64_t id, std::string_view name);

// library_performances.cpp: inside the caller's write transaction, adds the take at the end of the performance
// named `name`, creating it when absent; false when the take is in it already (nothing changes), Conflict when it is
// in another one. Used by import_take and join_performance.
Result<bool> join_performance_named(sqlite3* db, std::string_view name, const PerformanceMember& member);
// "performance 2 (trio)"
std::string performance_label(int64_t id, std::string_view name);

}  // namespace mw::impl

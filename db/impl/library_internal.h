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
#include "motion/result.h"

namespace mw::impl {

// library_internal.cpp
Status check_text(std::string_view field, std::string_view value);  // valid UTF-8 without NUL characters
Status bump_generation(sqlite3* db);  // the library's generation, counted up by every motion or clip change
Result<std::vector<std::string>> string_column(sqlite3* db, std::string_view sql, int64_t id);
Result<std::vector<std::string>> dance_tags(sqlite3* db, int64_t dance_id);
Result<std::vector<std::string>> take_performers(sqlite3* db, int64_t take_id);
Result<int> take_frame_count(sqlite3* db, int64_t take_id);  // and that the take exists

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

// library_search.cpp: the search rows of a dance or take, as they should be and as they are stored.
Result<std::vector<std::string>> dance_fts_values(sqlite3* db, int64_t dance_id);
Result<std::vector<std::string>> take_fts_values(sqlite3* db, int64_t take_id);
Status index_take(sqlite3* db, int64_t take_id);
Status index_dance(sqlite3* db, int64_t dance_id);
Result<std::optional<std::vector<std::string>>> stored_fts_row(sqlite3* db, std::string_view table, int64_t rowid);

// library_scores.cpp: writes the owner's score (replacing its previous one); the score must validate.
Result<int64_t> write_score(sqlite3* db, const ScoreOwner& owner, const Score& score, std::string_view source);

}  // namespace mw::impl

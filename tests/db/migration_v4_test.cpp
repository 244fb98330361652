// Schema version 4 from a version-3 file: the tables rebuilt for AUTOINCREMENT keep every row and id, the clip
// counter starts above every clip id a recipe names, the dedup key covers every file of a take, and the new
// tables (take_tag, clip_tag, composition_source) exist. The version-3 file is the committed version-1 fixture
// brought to version 3 by the released migrations 2 and 3, then given a clip score and a composition by raw SQL.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/impl/migrations.h"
#include "db/library.h"
#include "db/sha256.h"
#include "db_test_support.h"
#include "laban/native_json.h"

namespace mw {
namespace {

const std::filesystem::path kFixtureV1 = std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite";

// A hand-notated score of clip 2, as version 3 stored one (native JSON, no symbols).
std::string score_sql() {
  Score score;
  score.title = "hand";
  score.clip_id = 2;
  std::string document = write_native_json(score);
  std::string quoted;
  for (char c : document) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return "INSERT INTO score (id, clip_id, source, document, symbol_count) VALUES (1, 2, 'imported: hand.json', '" +
         quoted + "', 0);";
}

// A composition naming clip 9, a clip deleted before version 4 (the fixture's clips are 1, 2 and 3).
constexpr std::string_view kCompositionSql =
    "INSERT INTO composition (id, name, recipe) VALUES (1, 'old phrase', "
    "'{\"format\":\"motionwave-recipe\",\"version\":2,\"clips\":[{\"ref\":\"clip:2\"},{\"ref\":\"clip:9\"}]}');";

std::filesystem::path version_three_library() {
  const auto path = test::temp_library_path();
  std::filesystem::copy_file(kFixtureV1, path);
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(path.string().c_str(), &db), SQLITE_OK);
  const Status status = impl::run_migrations(db, impl::migrations().first(3));
  EXPECT_TRUE(status) << status.error().message;
  sqlite3_close(db);
  test::raw_exec(path, score_sql() + std::string(kCompositionSql));
  return path;
}

std::string query_text(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::string out;
  if (sqlite3_open_v2(path.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK) {
      while (sqlite3_step(statement) == SQLITE_ROW) {
        const unsigned char* text = sqlite3_column_text(statement, 0);
        out += (text ? reinterpret_cast<const char*>(text) : "NULL") + std::string("\n");
      }
    } else {
      ADD_FAILURE() << path << ": " << sqlite3_errmsg(db) << " in " << sql;  // an empty answer must not pass
    }
    sqlite3_finalize(statement);
  } else {
    ADD_FAILURE() << "cannot open " << path;
  }
  sqlite3_close(db);
  return out;
}

constexpr const char* kClipRows =
    "SELECT id || ' ' || take_id || ' ' || begin_frame || '-' || end_frame || ' ' || method || ' ' || label || ' ' "
    "|| created_at FROM clip ORDER BY id";
constexpr const char* kTakeRows =
    "SELECT id || ' ' || sha256 || ' ' || source_name || ' ' || frame_count || ' ' || created_at FROM take ORDER BY id";

TEST(MigrationV4, KeepsEveryRowAndIdOfAVersionThreeFile) {
  const auto path = version_three_library();
  const std::string clips_before = query_text(path, kClipRows);
  const std::string takes_before = query_text(path, kTakeRows);
  const std::string scores_before = query_text(path, "SELECT id || ' ' || clip_id || ' ' || source FROM score");
  const std::string originals_before =
      query_text(path, "SELECT take_id || ' ' || position || ' ' || sha256 FROM original ORDER BY 1");
  ASSERT_EQ(clips_before.empty(), false);
  {
    auto library = Library::open(path, OpenMode::MustExist);
    ASSERT_TRUE(library) << library.error().message;
    // Sound, but for the old composition's reference to clip 9, which was gone before the migration.
    auto problems = library->check();
    ASSERT_TRUE(problems) << problems.error().message;
    ASSERT_EQ(problems->size(), 1u);
    EXPECT_EQ(problems->front().what,
              "composition 1 (old phrase) names clip:9, which is gone (it was saved without a pin)");
  }
  EXPECT_EQ(query_text(path, "PRAGMA user_version"), std::to_string(kLibrarySchemaVersion) + "\n");  // 4, then on
  EXPECT_EQ(query_text(path, kClipRows), clips_before);
  EXPECT_EQ(query_text(path, kTakeRows), takes_before);
  EXPECT_EQ(query_text(path, "SELECT id || ' ' || clip_id || ' ' || source FROM score"), scores_before);
  EXPECT_EQ(query_text(path, "SELECT take_id || ' ' || position || ' ' || sha256 FROM original ORDER BY 1"),
            originals_before);
  // The rebuilt tables are AUTOINCREMENT and the triggers are back.
  for (const char* table : {"take", "clip", "composition"}) {
    EXPECT_NE(query_text(path, std::string("SELECT sql FROM sqlite_schema WHERE name = '") + table + "'")
                  .find("AUTOINCREMENT"),
              std::string::npos)
        << table;
  }
  EXPECT_EQ(query_text(path, "SELECT count(*) FROM sqlite_schema WHERE type = 'trigger' AND tbl_name = 'clip'"), "2\n");
  EXPECT_EQ(query_text(path, "SELECT count(*) FROM pragma_foreign_key_check"), "0\n");
  EXPECT_EQ(query_text(path, "PRAGMA integrity_check"), "ok\n");
}

TEST(MigrationV4, ClipIdsAreNeverReused) {
  const auto path = version_three_library();
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  // Clip 9, named by the old composition, stays retired; so does clip 10 once removed.
  auto added = library->add_clip(1, {.begin_frame = 0, .end_frame = 10, .label = "new"});
  ASSERT_TRUE(added) << added.error().message;
  EXPECT_EQ(*added, 10);
  ASSERT_TRUE(library->remove_clip(*added));
  auto again = library->add_clip(1, {.begin_frame = 0, .end_frame = 10, .label = "again"});
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(*again, 11);
  // Replacing a method's clips hands out new ids too.
  auto replaced = library->replace_clips_made_by(1, "energy", {{0, 30, "a", "energy"}, {30, 60, "b", "energy"}});
  ASSERT_TRUE(replaced) << replaced.error().message;
  EXPECT_EQ(replaced->ids, (std::vector<int64_t>{12, 13}));
}

TEST(MigrationV4, TheDedupKeyCoversEveryFileOfATake) {
  const auto path = version_three_library();
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  const auto takes = library->list_takes().value();
  ASSERT_EQ(takes.size(), 3u);
  const auto companions = library->companion_files(3).value();
  ASSERT_EQ(companions.size(), 1u);
  const std::string asf_hash = sha256_hex(companions[0].bytes).value();
  EXPECT_EQ(query_text(path, "SELECT files_sha256 FROM take WHERE id = 3"),
            sha256_hex(takes[2].sha256 + "\n" + asf_hash + "\n").value() + "\n");
  EXPECT_EQ(query_text(path, "SELECT files_sha256 = sha256 FROM take WHERE id IN (1, 2) ORDER BY id"), "1\n1\n");
  // The AMC alone is not the take read from the AMC and its ASF.
  EXPECT_FALSE(library->find_take_by_sha256(takes[2].sha256).value().has_value());
  EXPECT_EQ(library->find_take_by_sha256(takes[0].sha256).value(), std::optional<int64_t>(1));
}

TEST(MigrationV4, AnAmcReadWithAnotherAsfIsAnotherTake) {
  const auto path = test::temp_library_path();
  Library library = test::create_library(path);
  const ParsedMotion motion = test::synthetic_motion(5, 2, 3);
  ImportOptions with_a;
  with_a.companion_files = {{"a.asf", "skeleton A"}};
  ImportOptions with_b;
  with_b.companion_files = {{"b.asf", "skeleton B"}};
  auto first = library.import_take({}, "m.amc", "motion bytes", motion, with_a);
  ASSERT_TRUE(first) << first.error().message;
  auto second = library.import_take({}, "m.amc", "motion bytes", motion, with_b);
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_EQ(second->outcome, ImportOutcome::Imported);
  EXPECT_NE(second->take_id, first->take_id);
  auto again = library.import_take({}, "m.amc", "motion bytes", motion, with_a);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->outcome, ImportOutcome::Skipped);
  EXPECT_EQ(again->take_id, first->take_id);
  EXPECT_TRUE(library.check().value().empty());
}

TEST(MigrationV4, TakesAndClipsCarryTagsAndNotes) {
  const auto path = version_three_library();
  { ASSERT_TRUE(Library::open(path, OpenMode::MustExist)); }
  test::raw_exec(path,
                 "INSERT INTO take_tag (take_id, tag) VALUES (1, 'solo'); INSERT INTO clip_tag (clip_id, tag) VALUES "
                 "(2, 'turn'); UPDATE clip SET notes = 'the second step' WHERE id = 2");
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->get_take(1).value().tags, std::vector<std::string>{"solo"});
  const ClipRecord clip = library->get_clip(2).value();
  EXPECT_EQ(clip.tags, std::vector<std::string>{"turn"});
  EXPECT_EQ(clip.notes, "the second step");
  EXPECT_NE(test::raw_sql_error(path, "INSERT INTO take_tag (take_id, tag) VALUES (1, 'SOLO')"), "");
}

}  // namespace
}  // namespace mw

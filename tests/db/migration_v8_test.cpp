// Schema version 8 (marker takes): the version-7 fixture, written by the release of version 7, migrates through
// the rebuild of `take` with every row, id, stamp, field and trigger kept, the take counter where it stood, and
// then takes marker takes and derived takes.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/library.h"
#include "db_test_support.h"
#include "fixture_source.h"
#include "motion/bvh.h"

namespace mw {
namespace {

const std::filesystem::path kFixtureV7 = std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v7.sqlite";

std::filesystem::path copy_of_fixture() {
  const auto path = test::temp_library_path();
  std::filesystem::copy_file(kFixtureV7, path);
  return path;
}

// The rows of `sql` as text, one line a row (fields separated by '|'), read straight from the file.
std::string raw_rows(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::string out;
  EXPECT_EQ(sqlite3_open_v2(path.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  while (statement && sqlite3_step(statement) == SQLITE_ROW) {
    for (int i = 0; i < sqlite3_column_count(statement); ++i) {
      const unsigned char* text = sqlite3_column_text(statement, i);
      out += (i ? "|" : "") + std::string(text ? reinterpret_cast<const char*>(text) : "NULL");
    }
    out += "\n";
  }
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return out;
}

TEST(MigrationV8, TheVersionSevenFixtureIsSmallAndOfVersionSeven) {
  ASSERT_TRUE(std::filesystem::exists(kFixtureV7)) << kFixtureV7;
  EXPECT_LT(std::filesystem::file_size(kFixtureV7), 300u * 1024u);
  const std::string bytes = test::read_bytes(kFixtureV7);
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[63]), 7);  // PRAGMA user_version, big-endian at offset 60
  EXPECT_FALSE(std::filesystem::exists(kFixtureV7.string() + "-wal"));
}

TEST(MigrationV8, TheVersionSevenFixtureKeepsEveryRowThroughTheRebuild) {
  const auto path = copy_of_fixture();
  const std::string takes_sql =
      "SELECT id, dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count, joint_count, "
      "height_m, source_name, source_format, original_size, sha256, files_sha256, unit_scale, unit_source, "
      "created_at FROM take ORDER BY id";
  const std::string stamps_sql = "SELECT * FROM record_stamp ORDER BY kind, record_id";
  const std::string takes_before = raw_rows(path, takes_sql);
  const std::string stamps_before = raw_rows(path, stamps_sql);
  ASSERT_NE(takes_before, "");
  {
    auto library = Library::open(path, OpenMode::MustExist);
    ASSERT_TRUE(library) << library.error().message;
    EXPECT_EQ(library->schema_version(), 8);
    auto problems = library->check();
    ASSERT_TRUE(problems) << problems.error().message;
    EXPECT_TRUE(problems->empty()) << problems->front().what;
    const auto takes = library->list_takes().value();
    ASSERT_EQ(takes.size(), 3u);
    for (const TakeRecord& take : takes) EXPECT_EQ(take.kind, TakeKind::Skeleton) << take.id;
    EXPECT_EQ(takes[0].fields,
              (std::vector<RecordField>{{"accession", "MW-FIX-1"}, {"roles", "Walker; Second walker"}}));
    EXPECT_EQ(takes[0].source_path, "/archive/fixture/walk.bvh");
    EXPECT_EQ(takes[0].clip_count, 3);
    EXPECT_EQ(takes[2].companion_files, std::vector<std::string>{"86.asf"});
    EXPECT_EQ(library->load_motion(takes[2].id).value().motion.frame_count, 30);
    EXPECT_EQ(library->generation().value(), 5);
    EXPECT_EQ(test::search_order(*library, "silence walker"), std::vector<std::string>{"take 1"});
  }
  EXPECT_EQ(raw_rows(path, "PRAGMA user_version"), "8\n");
  EXPECT_EQ(raw_rows(path, takes_sql), takes_before);
  EXPECT_EQ(raw_rows(path, stamps_sql), stamps_before);  // a migration is no change of any record
  EXPECT_EQ(raw_rows(path, "SELECT DISTINCT kind FROM take"), "skeleton\n");
  // The clip triggers and the stamp triggers were made again on the new table.
  EXPECT_NE(test::raw_sql_error(
                path, "INSERT INTO clip (take_id, begin_frame, end_frame, method) VALUES (2, 0, 6, 'manual')"),
            "");
  test::raw_exec(path, "UPDATE take SET place = 'Leeds', notes = notes WHERE id = 2");
  EXPECT_NE(raw_rows(path, stamps_sql), stamps_before);
}

TEST(MigrationV8, AnIdFreedBeforeTheRebuildIsNotHandedOutAgain) {
  const auto path = copy_of_fixture();
  // Take 3, the last, deleted before version 8 (as delete_take leaves it: its rows and search row gone).
  test::raw_exec(path,
                 "PRAGMA foreign_keys = ON; DELETE FROM take WHERE id = 3; DELETE FROM take_fts WHERE rowid = 3; "
                 "DELETE FROM dance WHERE id NOT IN (SELECT dance_id FROM take WHERE dance_id IS NOT NULL); "
                 "DELETE FROM dance_fts WHERE rowid NOT IN (SELECT id FROM dance)");
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  const std::string walk = test::walk_bvh_prefix(MW_DATA_DIR, 20);
  auto imported = library->import_take({}, "walk20.bvh", walk, read_bvh(walk, "walk20.bvh").value());
  ASSERT_TRUE(imported) << imported.error().message;
  EXPECT_EQ(imported->take_id, 4);
  EXPECT_TRUE(library->check().value().empty());
}

TEST(MigrationV8, AMigratedFileTakesMarkerTakesAndDerivedTakes) {
  auto library = Library::open(copy_of_fixture(), OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  const MarkerCapture capture = test::walk_markers(40);
  const std::string original = test::walk_bvh_prefix(MW_DATA_DIR, 40);
  TakeMetadata metadata;
  metadata.dance.title = "Walk study";  // the fixture's dance
  auto marker = library->import_marker_take(metadata, "walk40.c3d", original, capture, {"C3D", "{}"});
  ASSERT_TRUE(marker) << marker.error().message;
  EXPECT_EQ(marker->take_id, 4);
  auto derived = library->add_derived_take(marker->take_id, read_bvh(original, "walk40.bvh").value(), "{}", "{}");
  ASSERT_TRUE(derived) << derived.error().message;
  EXPECT_EQ(derived->take_id, 5);
  EXPECT_EQ(library->get_take(5).value().dance_title, "Walk study");
  EXPECT_EQ(library->get_dance(library->get_take(5).value().dance_id.value()).value().take_count, 3);  // takes 1, 4, 5
  auto problems = library->check();
  ASSERT_TRUE(problems) << problems.error().message;
  EXPECT_TRUE(problems->empty()) << problems->front().what;
}

}  // namespace
}  // namespace mw

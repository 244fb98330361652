// Schema versions: new files migrate from 0 in one transaction, the version-1 fixture opens and reads back, newer
// files are refused, each migration of an existing file is its own transaction, and a full disk leaves no
// half-made library.
#include "db/impl/migrations.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/library.h"
#include "db/sha256.h"
#include "db_test_support.h"
#include "fixture_source.h"
#include "motion/bvh.h"

namespace mw {
namespace {

using test::temp_library_path;

const std::filesystem::path kFixtureV1 = std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite";

// A copy of the fixture to open, so that the tests never touch the committed file.
std::filesystem::path copy_of_fixture() {
  const auto path = temp_library_path();
  std::filesystem::copy_file(kFixtureV1, path);
  return path;
}

int64_t raw_user_version(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  int64_t version = -1;
  if (sqlite3_open_v2(path.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW) {
      version = sqlite3_column_int64(statement, 0);
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return version;
}

TEST(Migration, ANewFileIsMigratedFromVersionZero) {
  const auto path = temp_library_path();
  { Library library = test::create_library(path); }
  EXPECT_EQ(raw_user_version(path), kLibrarySchemaVersion);
  EXPECT_EQ(test::raw_sql_error(path,
                                "SELECT take_id, data FROM motion; SELECT * FROM take_fts; SELECT * FROM meta; "
                                "SELECT * FROM score; SELECT * FROM score_symbol; SELECT * FROM composition"),
            "");
}

// user_version from the database header (4 bytes, big-endian, at offset 60): reads the committed fixture without
// opening it with SQLite, which would leave -wal and -shm files beside it.
int64_t header_user_version(const std::filesystem::path& path) {
  const std::string bytes = test::read_bytes(path);
  if (bytes.size() < 100) return -1;
  int64_t version = 0;
  for (int i = 60; i < 64; ++i) version = (version << 8) | static_cast<unsigned char>(bytes[i]);
  return version;
}

TEST(Migration, TheVersionOneFixtureIsSmall) {
  ASSERT_TRUE(std::filesystem::exists(kFixtureV1)) << kFixtureV1;
  EXPECT_LT(std::filesystem::file_size(kFixtureV1), 300u * 1024u);
  EXPECT_EQ(header_user_version(kFixtureV1), 1);
  // A single file: nothing left in a WAL.
  EXPECT_FALSE(std::filesystem::exists(kFixtureV1.string() + "-wal"));
}

TEST(Migration, OpensTheVersionOneFixtureAndReadsItBack) {
  auto library = Library::open(copy_of_fixture(), OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->schema_version(), kLibrarySchemaVersion);
  auto problems = library->check();
  ASSERT_TRUE(problems) << problems.error().message;
  EXPECT_TRUE(problems->empty()) << problems->front().what;
  EXPECT_EQ(library->generation().value(), 5);  // three imports, one clip, one replacement

  const auto takes = library->list_takes().value();
  ASSERT_EQ(takes.size(), 3u);
  const TakeRecord& walk = takes[0];
  EXPECT_EQ(walk.source_name, "walk.bvh");
  EXPECT_EQ(walk.source_format, "bvh");
  EXPECT_EQ(walk.dance_title, "Walk study");
  EXPECT_EQ(walk.performers, (std::vector<std::string>{"CMU subject", "Second performer"}));
  EXPECT_EQ(walk.date, "2003-06");
  EXPECT_EQ(walk.place, "CMU Graphics Lab");
  EXPECT_EQ(walk.capture_system, "Vicon, 12 cameras");
  EXPECT_EQ(walk.licence, "Apache-2.0 (bvh-matlab); CMU Graphics Lab Motion Capture Database terms");
  EXPECT_EQ(walk.notes, "first 60 frames");
  EXPECT_EQ(walk.frame_count, 60);
  EXPECT_EQ(walk.joint_count, 31);
  EXPECT_NEAR(walk.frame_rate, 120.0, 0.01);
  EXPECT_NEAR(walk.unit_scale, 0.0254 / 0.45, 1e-9);  // CMU units, inferred
  EXPECT_GT(walk.height_m, 1.4);
  EXPECT_LT(walk.height_m, 2.1);
  EXPECT_FALSE(walk.unit_source.empty());
  EXPECT_EQ(walk.clip_count, 3);
  EXPECT_EQ(walk.sha256, "9ff32a03224c2403b4c2d5c176249ad22fa62fe12e0b4000c8a46e055afae36a");
  EXPECT_TRUE(walk.companion_files.empty());
  EXPECT_FALSE(takes[1].dance_id.has_value());
  EXPECT_EQ(takes[1].frame_count, 5);
  EXPECT_TRUE(takes[1].performers.empty());

  const auto dances = library->list_dances().value();
  ASSERT_EQ(dances.size(), 2u);
  EXPECT_EQ(dances[1].info.title, "Walk study");
  EXPECT_EQ(dances[1].info.genre, "pedestrian");
  EXPECT_EQ(dances[1].info.tradition, "CMU motion capture");
  EXPECT_EQ(dances[1].info.tags, (std::vector<std::string>{"walk", "fixture"}));

  // Take 3: an AMC motion with its ASF kept as a companion file, both byte for byte.
  const TakeRecord& amc = takes[2];
  EXPECT_EQ(amc.source_name, "86_01.amc");
  EXPECT_EQ(amc.source_format, "asf");
  EXPECT_EQ(amc.dance_title, "Action sequence");
  EXPECT_EQ(amc.frame_count, 30);
  EXPECT_EQ(amc.companion_files, std::vector<std::string>{"86.asf"});
  EXPECT_TRUE(library->original_bytes(amc.id).value() == test::cmu86_amc_prefix(MW_DATA_DIR, 30));
  const auto companions = library->companion_files(amc.id).value();
  ASSERT_EQ(companions.size(), 1u);
  EXPECT_TRUE(companions[0].bytes == test::read_bytes(std::filesystem::path(MW_DATA_DIR) / "amc/cmu86/86.asf"));
  auto amc_motion = library->load_motion(amc.id);
  ASSERT_TRUE(amc_motion) << amc_motion.error().message;
  EXPECT_EQ(amc_motion->motion.frame_count, 30);

  // The original bytes are the 60-frame prefix of the file in data/, byte for byte.
  const std::string expected = test::walk_bvh_prefix(MW_DATA_DIR, 60);
  auto original = library->original_bytes(walk.id);
  ASSERT_TRUE(original) << original.error().message;
  EXPECT_TRUE(*original == expected);
  EXPECT_EQ(sha256_hex(*original).value(), walk.sha256);

  // The stored motion decodes and agrees with reading those bytes today.
  auto loaded = library->load_motion(walk.id);
  ASSERT_TRUE(loaded) << loaded.error().message;
  auto parsed = read_bvh(expected, "walk.bvh");
  ASSERT_TRUE(parsed) << parsed.error().message;
  ASSERT_EQ(loaded->motion.frame_count, 60);
  ASSERT_EQ(loaded->skeleton.joint_count(), 31);
  EXPECT_EQ(loaded->skeleton.joints[0].name, parsed->skeleton.joints[0].name);
  ASSERT_EQ(loaded->motion.local_rotations.size(), parsed->motion.local_rotations.size());
  ASSERT_EQ(loaded->motion.root_positions.size(), parsed->motion.root_positions.size());
  for (size_t i = 0; i < parsed->motion.root_positions.size(); ++i) {
    EXPECT_NEAR(loaded->motion.root_positions[i], parsed->motion.root_positions[i], 1e-5) << i;
  }
  // q and -q are the same rotation.
  for (size_t q = 0; q < parsed->motion.local_rotations.size(); q += 4) {
    float dot = 0.0f;
    for (int k = 0; k < 4; ++k) dot += loaded->motion.local_rotations[q + k] * parsed->motion.local_rotations[q + k];
    EXPECT_NEAR(std::abs(dot), 1.0f, 1e-5f) << q / 4;
  }

  const auto clips = library->list_clips({.take_id = walk.id}).value();
  ASSERT_EQ(clips.size(), 3u);
  EXPECT_EQ(library->list_clips({.method = "manual"}).value().at(0).label, "first step");
  const auto energy = library->list_clips({.method = "energy"}).value();
  ASSERT_EQ(energy.size(), 2u);
  EXPECT_EQ(energy[1].begin_frame, 20);
  EXPECT_EQ(energy[1].end_frame, 60);
  EXPECT_EQ(energy[1].parameters_json, R"({"min_length_s":0.1,"smoothing_s":0.05})");

  auto hits = library->search("walk study CMU");
  ASSERT_TRUE(hits);
  EXPECT_EQ(hits->size(), 2u);  // the dance and its take
  EXPECT_EQ(library->search("punch").value().size(), 2u);

  // An old file takes new writes.
  auto imported = library->import_take({}, "more.bvh", "more", test::synthetic_motion(5, 2));
  ASSERT_TRUE(imported) << imported.error().message;
  EXPECT_TRUE(library->check().value().empty());
}

// Read-only never writes, so it cannot migrate: the version-1 fixture is refused as it is, then read once migrated.
TEST(Migration, ReadOnlyRefusesTheOldFixtureUntilItIsMigrated) {
  const auto path = copy_of_fixture();
  const std::string bytes = test::read_bytes(path);
  auto refused = Library::open(path, OpenMode::ReadOnly);
  ASSERT_FALSE(refused);
  EXPECT_TRUE(test::read_bytes(path) == bytes);
  { ASSERT_TRUE(Library::open(path, OpenMode::MustExist)); }
  EXPECT_EQ(raw_user_version(path), kLibrarySchemaVersion);
  auto library = Library::open(path, OpenMode::ReadOnly);
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->list_takes().value().size(), 3u);
}

TEST(Migration, AFileNewerThanTheCodeIsRefusedAndLeftAlone) {
  const auto path = temp_library_path();
  { Library library = test::create_library(path); }
  test::raw_exec(path, "PRAGMA user_version = " + std::to_string(kLibrarySchemaVersion + 1));
  const std::string bytes = test::read_bytes(path);
  for (OpenMode mode : {OpenMode::MustExist, OpenMode::CreateIfMissing, OpenMode::ReadOnly}) {
    auto library = Library::open(path, mode);
    ASSERT_FALSE(library);
    EXPECT_NE(library.error().message.find("schema version " + std::to_string(kLibrarySchemaVersion + 1) +
                                           " is newer than this MotionWave supports (" +
                                           std::to_string(kLibrarySchemaVersion) + ")"),
              std::string::npos)
        << library.error().message;
    EXPECT_NE(library.error().message.find(path.string()), std::string::npos);
  }
  EXPECT_TRUE(test::read_bytes(path) == bytes);
  EXPECT_EQ(raw_user_version(path), kLibrarySchemaVersion + 1);
}

// Fake migrations for testing the mechanism; version 1 is the real one.
Status add_era_column(sqlite3* db) {
  char* message = nullptr;
  if (sqlite3_exec(db, "ALTER TABLE dance ADD COLUMN era TEXT NOT NULL DEFAULT ''", nullptr, nullptr, &message) !=
      SQLITE_OK) {
    Error error{message ? message : "?"};
    sqlite3_free(message);
    return error;
  }
  return {};
}
Status half_then_fail(sqlite3* db) {
  sqlite3_exec(db, "CREATE TABLE half_done (x INTEGER)", nullptr, nullptr, nullptr);
  return Error{"something went wrong"};
}

class RawDatabase {
 public:
  explicit RawDatabase(const std::filesystem::path& path) {
    EXPECT_EQ(sqlite3_open(path.string().c_str(), &db_), SQLITE_OK);
  }
  ~RawDatabase() { sqlite3_close(db_); }
  sqlite3* get() { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// What the migrations of `list` {1, 2 "era", 3 "broken"} give: version 3 failed, named with its summary.
void expect_broken_third(const Status& status) {
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("migrating to schema version 3 (broken): something went wrong"),
            std::string::npos)
      << status.error().message;
}

// A file that has a version gets each further migration in its own transaction.
TEST(Migration, EachMigrationIsOneTransaction) {
  const auto path = temp_library_path();
  const impl::Migration real = impl::migrations()[0];
  const impl::Migration list[] = {real, {2, "era", &add_era_column}, {3, "broken", &half_then_fail}};
  {
    RawDatabase db(path);
    ASSERT_TRUE(impl::run_migrations(db.get(), std::span(list, 1)));
  }
  ASSERT_EQ(raw_user_version(path), 1);
  {
    RawDatabase db(path);
    expect_broken_third(impl::run_migrations(db.get(), list));
  }
  // Versions 1 and 2 stay; version 3's half-made table was rolled back.
  EXPECT_EQ(raw_user_version(path), 2);
  EXPECT_EQ(test::raw_sql_error(path, "SELECT era FROM dance"), "");
  EXPECT_NE(test::raw_sql_error(path, "SELECT x FROM half_done"), "");
  {
    // Running the first two again changes nothing.
    RawDatabase db(path);
    EXPECT_TRUE(impl::run_migrations(db.get(), std::span(list, 2)));
  }
  EXPECT_EQ(raw_user_version(path), 2);
  {
    // This build knows only version 1: the version-2 file is refused.
    RawDatabase db(path);
    const Status status = impl::run_migrations(db.get(), std::span(list, 1));
    ASSERT_FALSE(status);
    EXPECT_NE(status.error().message.find("newer"), std::string::npos);
  }
}

// A fresh file gets every migration in one transaction: a failure in any leaves it empty, never a library at an
// intermediate version (which init on a filling disk left before).
TEST(Migration, AFreshFileIsMigratedInOneTransaction) {
  const auto path = temp_library_path();
  const impl::Migration list[] = {impl::migrations()[0], {2, "era", &add_era_column}, {3, "broken", &half_then_fail}};
  {
    RawDatabase db(path);
    expect_broken_third(impl::run_migrations(db.get(), list));
  }
  EXPECT_EQ(raw_user_version(path), 0);
  EXPECT_NE(test::raw_sql_error(path, "SELECT count(*) FROM take"), "");
  {
    RawDatabase db(path);
    ASSERT_TRUE(impl::run_migrations(db.get(), std::span(list, 2)));
  }
  EXPECT_EQ(raw_user_version(path), 2);
  EXPECT_EQ(test::raw_sql_error(path, "SELECT era FROM dance"), "");
}

// A full disk as SQLite meets it, without mounting anything: while this lives, every connection the process opens
// may grow its file to `pages` pages only, so that a write past them fails with SQLITE_FULL ("database or disk is
// full"), the code ENOSPC gives. Library::open's own connection gets the limit too (an auto extension).
class DiskFullAfter {
 public:
  explicit DiskFullAfter(int pages) {
    pages_ = pages;
    EXPECT_EQ(sqlite3_auto_extension(reinterpret_cast<void (*)()>(&limit)), SQLITE_OK);
  }
  ~DiskFullAfter() { sqlite3_cancel_auto_extension(reinterpret_cast<void (*)()>(&limit)); }
  DiskFullAfter(const DiskFullAfter&) = delete;
  DiskFullAfter& operator=(const DiskFullAfter&) = delete;

 private:
  static int limit(sqlite3* db, char**, const sqlite3_api_routines*) {
    const std::string sql = "PRAGMA max_page_count = " + std::to_string(pages_);
    return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  }
  static inline int pages_ = 0;
};

bool any_file_of(const std::filesystem::path& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    if (std::filesystem::exists(path.string() + suffix)) return true;
  }
  return false;
}

// init on a filling disk: the shipped bodies (4.6 MB, schema version 3) do not fit in 400 KB. Nothing is left
// behind (the file this open created is removed), the message says the disk is full and what to do, and with
// room again the same call makes the whole library.
TEST(Migration, CreatingOnAFullDiskLeavesNoHalfMadeLibrary) {
  const auto path = temp_library_path();
  {
    const DiskFullAfter full(100);
    auto library = Library::open(path, OpenMode::CreateIfMissing);
    ASSERT_FALSE(library);
    const std::string& message = library.error().message;
    EXPECT_TRUE(message.starts_with(path.string() + ": cannot create the library: the disk is full")) << message;
    EXPECT_NE(message.find("schema version 3 (body models, with the shipped ones)"), std::string::npos) << message;
    EXPECT_NE(message.find("database or disk is full"), std::string::npos) << message;
    EXPECT_TRUE(message.ends_with("nothing was kept; free some space and try again")) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_FALSE(any_file_of(path));
  Library library = test::create_library(path);
  EXPECT_EQ(raw_user_version(path), kLibrarySchemaVersion);
  EXPECT_EQ(library.list_bodies().value().size(), 4u);
  EXPECT_TRUE(library.check().value().empty());
}

// An existing file whose migration meets a full disk stays at the last version that completed, and says so.
TEST(Migration, MigratingOnAFullDiskKeepsTheLastVersionAndSaysSo) {
  const auto path = copy_of_fixture();  // version 1, 1 KiB pages
  {
    const DiskFullAfter full(400);
    auto library = Library::open(path, OpenMode::MustExist);
    ASSERT_FALSE(library);
    const std::string& message = library.error().message;
    EXPECT_TRUE(message.starts_with(path.string() + ": the disk is full: migrating to schema version 3")) << message;
    EXPECT_TRUE(message.ends_with("the library stays at schema version 2; free some space and open it again"))
        << message;
  }
  EXPECT_EQ(raw_user_version(path), 2);
  Library library = Library::open(path, OpenMode::MustExist).value();
  EXPECT_EQ(raw_user_version(path), kLibrarySchemaVersion);
  EXPECT_EQ(library.list_takes().value().size(), 3u);
  EXPECT_TRUE(library.check().value().empty());
}

TEST(Migration, AnOlderFileIsMigratedOnOpen) {
  // A version-1 file under a build whose list has a version 2: opening runs only the missing migration.
  const auto path = copy_of_fixture();
  const impl::Migration list[] = {impl::migrations()[0], {2, "era", &add_era_column}};
  {
    RawDatabase db(path);
    ASSERT_TRUE(impl::run_migrations(db.get(), list));
  }
  EXPECT_EQ(raw_user_version(path), 2);
  EXPECT_EQ(test::raw_sql_error(path, "SELECT era FROM dance"), "");
  EXPECT_EQ(test::raw_sql_error(path, "SELECT count(*) FROM take"), "");
}

}  // namespace
}  // namespace mw

// Performances (schema version 6): takes recorded together, with each one's start. Real takes of two frame rates
// (data/bvh/wspr/walk.bvh at 120 fps, data/bvh/cmu05/005_11.bvh at 60 fps, and 005_06.bvh); every refused write
// leaves the library's dump as it was; deleting a take takes it out of its performance; check() names a member
// whose take is gone.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <limits>

#include "db/impl/migrations.h"
#include "db/library.h"
#include "db_test_support.h"
#include "motion/bvh.h"

namespace mw {
namespace {

class PerformanceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_library_path();
    library_.emplace(test::create_library(path_));
    for (const char* file : {"bvh/wspr/walk.bvh", "bvh/cmu05/005_11.bvh", "bvh/cmu05/005_06.bvh"}) {
      const std::filesystem::path path = std::filesystem::path(MW_DATA_DIR) / file;
      const std::string bytes = test::read_bytes(path);
      auto parsed = read_bvh(bytes, path.filename().string());
      ASSERT_TRUE(parsed) << parsed.error().message;
      TakeMetadata metadata;
      metadata.performers = {std::string("dancer of ") + path.filename().string()};
      auto imported = library_->import_take(metadata, path.filename().string(), bytes, *parsed);
      ASSERT_TRUE(imported) << imported.error().message;
      takes_.push_back(imported->take_id);
    }
  }
  std::string dump() { return library_->dump().value(); }
  // The write fails with `kind`, its message holding `part`, and the library is as it was.
  template <class Write>
  void expect_refused(Write&& write, ErrorKind kind, const std::string& part) {
    const std::string before = dump();
    auto result = write();
    ASSERT_FALSE(result) << "expected a refusal naming " << part;
    EXPECT_EQ(result.error().kind, kind) << result.error().message;
    EXPECT_NE(result.error().message.find(part), std::string::npos) << result.error().message;
    EXPECT_EQ(dump(), before);
  }
  std::filesystem::path path_;
  std::optional<Library> library_;
  std::vector<int64_t> takes_;
};

TEST_F(PerformanceTest, CreatesListsAndReadsBackATrioOfTwoFrameRates) {
  auto id =
      library_->create_performance({"Trio", " first run ", {{takes_[0], 0.0}, {takes_[1], 0.5}, {takes_[2], 0.25}}});
  ASSERT_TRUE(id) << id.error().message;
  const PerformanceRecord record = library_->get_performance(*id).value();
  EXPECT_EQ(record.name, "Trio");
  EXPECT_EQ(record.notes, "first run");
  EXPECT_FALSE(record.created_at.empty());
  ASSERT_EQ(record.members.size(), 3u);
  EXPECT_EQ(record.members[1].take_id, takes_[1]);
  EXPECT_DOUBLE_EQ(record.members[1].offset_s, 0.5);
  EXPECT_EQ(library_->find_performance("trio").value().id, *id);  // names compare case-insensitively
  EXPECT_EQ(library_->list_performances().value().size(), 1u);
  EXPECT_EQ(library_->performance_of_take(takes_[2]).value()->id, *id);
  EXPECT_DOUBLE_EQ(library_->get_take(takes_[0]).value().frame_rate, 120.0);
  EXPECT_NEAR(library_->get_take(takes_[1]).value().frame_rate, 60.0, 0.01);
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(PerformanceTest, RefusesBadInputChangingNothing) {
  ASSERT_TRUE(library_->create_performance({"duet", "", {{takes_[0], 0.0}, {takes_[1], 0.0}}}));
  expect_refused(
      [&] {
        return library_->create_performance({"  ", "", {{takes_[2], 0.0}}});
      },
      ErrorKind::Invalid, "name is empty");
  expect_refused(
      [&] {
        return library_->create_performance({"12", "", {{takes_[2], 0.0}}});
      },
      ErrorKind::Invalid, "whole number");
  expect_refused(
      [&] {
        return library_->create_performance({"DUET", "", {{takes_[2], 0.0}}});
      },
      ErrorKind::Conflict, "taken by performance 1 (duet)");
  expect_refused(
      [&] {
        return library_->create_performance({"solo", "", {{999, 0.0}}});
      },
      ErrorKind::NotFound, "no take with id 999");
  expect_refused(
      [&] {
        return library_->create_performance({"solo", "", {{takes_[2], 0.0}, {takes_[2], 1.0}}});
      },
      ErrorKind::Invalid, "listed twice");
  expect_refused(
      [&] {
        return library_->create_performance({"solo", "", {{takes_[2], -0.5}}});
      },
      ErrorKind::Invalid, "offset");
  expect_refused(
      [&] {
        return library_->create_performance({"solo", "", {{takes_[2], std::numeric_limits<double>::infinity()}}});
      },
      ErrorKind::Invalid, "offset");
  expect_refused(
      [&] {
        return library_->create_performance({"again", "", {{takes_[0], 0.0}}});
      },
      ErrorKind::Conflict, "already in performance 1 (duet)");
}

TEST_F(PerformanceTest, EditsRenameAddRemoveAndShiftInOneTransaction) {
  const int64_t id = library_->create_performance({"duet", "", {{takes_[0], 0.0}, {takes_[1], 0.0}}}).value();
  PerformanceEdit edit;
  edit.name = "trio";
  edit.notes = "studio B";
  edit.remove = {takes_[0]};
  edit.add = {{takes_[2], 1.5}, {takes_[0], 0.0}};
  edit.offsets = {{takes_[1], 0.25}};
  const std::vector<std::string> changes = library_->edit_performance(id, edit).value();
  EXPECT_EQ(changes, (std::vector<std::string>{"removed take 1", "added take 3 at 1.5 s", "added take 1 at 0 s",
                                               "take 2 offset: 0 s -> 0.25 s", "name: \"duet\" -> \"trio\"",
                                               "notes: \"\" -> \"studio B\""}));
  const PerformanceRecord record = library_->get_performance(id).value();
  ASSERT_EQ(record.members.size(), 3u);
  EXPECT_EQ(record.members[0].take_id, takes_[1]);
  EXPECT_DOUBLE_EQ(record.members[0].offset_s, 0.25);
  EXPECT_EQ(record.members[1].take_id, takes_[2]);
  EXPECT_EQ(record.members[2].take_id, takes_[0]);
  EXPECT_EQ(record.name, "trio");
  EXPECT_TRUE(library_->edit_performance(id, {}).value().empty());

  PerformanceEdit not_member;
  not_member.remove = {takes_[0], 999};
  expect_refused([&] { return library_->edit_performance(id, not_member); }, ErrorKind::Invalid,
                 "take 999 is not in performance 1 (trio)");
  PerformanceEdit twice;
  twice.add = {{takes_[1], 0.0}};
  expect_refused([&] { return library_->edit_performance(id, twice); }, ErrorKind::Invalid, "already");
  PerformanceEdit offset_of_stranger;
  offset_of_stranger.offsets = {{999, 1.0}};
  expect_refused([&] { return library_->edit_performance(id, offset_of_stranger); }, ErrorKind::Invalid,
                 "take 999 is not in");
  expect_refused([&] { return library_->edit_performance(7, {}); }, ErrorKind::NotFound, "no performance with id 7");
}

TEST_F(PerformanceTest, JoiningByNameCreatesOnceAndIsIdempotent) {
  EXPECT_TRUE(library_->join_performance("ensemble", {takes_[0], 0.0}).value());
  EXPECT_TRUE(library_->join_performance("Ensemble", {takes_[1], 2.0}).value());
  EXPECT_FALSE(library_->join_performance("ensemble", {takes_[1], 2.0}).value());  // a member already
  const std::vector<PerformanceRecord> all = library_->list_performances().value();
  ASSERT_EQ(all.size(), 1u);
  ASSERT_EQ(all[0].members.size(), 2u);
  EXPECT_DOUBLE_EQ(all[0].members[1].offset_s, 2.0);
  ASSERT_TRUE(library_->create_performance({"other", "", {{takes_[2], 0.0}}}));
  expect_refused(
      [&] {
        return library_->join_performance("ensemble", {takes_[2], 0.0});
      },
      ErrorKind::Conflict, "already in performance 2 (other)");
}

TEST_F(PerformanceTest, ImportJoinsThePerformanceInItsTransaction) {
  const std::filesystem::path path = std::filesystem::path(MW_DATA_DIR) / "bvh/cmu05/005_02.bvh";
  const std::string bytes = test::read_bytes(path);
  auto parsed = read_bvh(bytes, "005_02.bvh");
  ASSERT_TRUE(parsed) << parsed.error().message;
  ImportOptions options;
  options.performance = "study";
  options.performance_offset_s = 0.75;
  const int64_t take = library_->import_take({}, "005_02.bvh", bytes, *parsed, options).value().take_id;
  const PerformanceRecord study = library_->find_performance("study").value();
  ASSERT_EQ(study.members.size(), 1u);
  EXPECT_EQ(study.members[0].take_id, take);
  EXPECT_DOUBLE_EQ(study.members[0].offset_s, 0.75);
  // A performance that cannot be joined (a number for a name) fails the import, and nothing of it stays.
  ASSERT_TRUE(library_->delete_take(take, false));
  options.performance = "42";
  expect_refused([&] { return library_->import_take({}, "005_02.bvh", bytes, *parsed, options); }, ErrorKind::Invalid,
                 "whole number");
}

TEST_F(PerformanceTest, DeletingATakeLeavesItsPerformanceAndDeletingAPerformanceKeepsItsTakes) {
  const int64_t id =
      library_->create_performance({"trio", "", {{takes_[0], 0.0}, {takes_[1], 0.5}, {takes_[2], 1}}}).value();
  const Deletion take_gone = library_->delete_take(takes_[1], false).value();
  EXPECT_NE(std::find(take_gone.removed.begin(), take_gone.removed.end(), "take 2 from performance 1 (trio)"),
            take_gone.removed.end());
  PerformanceRecord record = library_->get_performance(id).value();
  ASSERT_EQ(record.members.size(), 2u);
  EXPECT_EQ(record.members[1].take_id, takes_[2]);
  EXPECT_TRUE(library_->check().value().empty());
  const Deletion gone = library_->delete_performance(id).value();
  EXPECT_EQ(gone.removed, (std::vector<std::string>{"performance 1 (trio)"}));
  EXPECT_EQ(gone.notes.size(), 2u);
  EXPECT_EQ(library_->list_takes().value().size(), 2u);
  EXPECT_EQ(library_->get_performance(id).error().kind, ErrorKind::NotFound);
  EXPECT_EQ(library_->delete_performance(id).error().kind, ErrorKind::NotFound);
}

TEST_F(PerformanceTest, CheckNamesAMemberWhoseTakeIsGone) {
  ASSERT_TRUE(library_->create_performance({"trio", "", {{takes_[0], 0.0}, {takes_[1], 0.5}}}));
  library_.reset();
  // Raw SQL with foreign keys off, as another program could leave the file.
  test::raw_exec(path_, "DELETE FROM take WHERE id = 2");
  Library reopened = Library::open(path_, OpenMode::MustExist).value();
  bool named = false;
  const std::vector<CheckProblem> problems = reopened.check().value();
  for (const CheckProblem& problem : problems) {
    named = named || problem.what == "performance 1 (trio) lists take 2, which is gone";
  }
  EXPECT_TRUE(named);
}

// A version-5 file (the committed version-1 fixture brought to 5 by the released migrations) opens at version 6
// with its takes as they were, no performances, and the new tables usable.
TEST(PerformanceMigration, AVersionFiveFileGainsEmptyPerformanceTables) {
  const auto path = test::temp_library_path();
  std::filesystem::copy_file(std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite", path);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.string().c_str(), &db), SQLITE_OK);
  const Status status = impl::run_migrations(db, impl::migrations().first(5));
  sqlite3_close(db);
  ASSERT_TRUE(status) << status.error().message;
  Library library = Library::open(path, OpenMode::MustExist).value();
  EXPECT_EQ(library.schema_version(), kLibrarySchemaVersion);  // 6, then on
  EXPECT_EQ(library.list_takes().value().size(), 3u);
  EXPECT_TRUE(library.list_performances().value().empty());
  const int64_t id = library.create_performance({"fixture trio", "", {{1, 0.0}, {2, 0.1}, {3, 0.2}}}).value();
  EXPECT_EQ(library.get_performance(id).value().members.size(), 3u);
  EXPECT_TRUE(library.check().value().empty());
}

// save_scores (a performance's staves, one per dancer's take) saves every score or, when one cannot be, none.
TEST_F(PerformanceTest, SavingSeveralScoresIsAllOrNothing) {
  Score staff;
  staff.symbols.push_back({BodyPart::ArmUpperRight, Direction::Forward, Level::High, 0.0, 0.5});
  const std::string before = dump();
  auto refused = library_->save_scores({{{ScoreOwner::Kind::Take, takes_[0]}, staff, "imported: duet.lbn, staff 1"},
                                        {{ScoreOwner::Kind::Take, 999}, staff, "imported: duet.lbn, staff 2"}});
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::NotFound) << refused.error().message;
  EXPECT_EQ(dump(), before);
  const std::vector<int64_t> ids =
      library_
          ->save_scores({{{ScoreOwner::Kind::Take, takes_[0]}, staff, "imported: duet.lbn, staff 1"},
                         {{ScoreOwner::Kind::Take, takes_[1]}, staff, "imported: duet.lbn, staff 2"}})
          .value();
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_TRUE(library_->load_score({ScoreOwner::Kind::Take, takes_[1]}).value().has_value());
  EXPECT_EQ(library_->list_scores().value().size(), 2u);
}

TEST_F(PerformanceTest, ReadOnlyRefusesEveryWrite) {
  library_.reset();
  Library reader = Library::open(path_, OpenMode::ReadOnly).value();
  EXPECT_FALSE(reader.create_performance({"trio", "", {{1, 0.0}}}));
  EXPECT_FALSE(reader.join_performance("trio", {1, 0.0}));
  EXPECT_TRUE(reader.list_performances().value().empty());
}

}  // namespace
}  // namespace mw

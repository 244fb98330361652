// The archive's records (schema version 7, issue 24): archive and local fields on dances and takes, editing a
// dance, deleting an empty one, the record stamps harvesters read, and the fixity audit against a corruption
// corpus (one byte flipped, a truncation, two takes' bytes swapped, a zeroed page), on real BVH files.
#include <gtest/gtest.h>

#include <fstream>

#include "db/library.h"
#include "db/sha256.h"
#include "db_test_support.h"
#include "motion/bvh.h"

namespace mw {
namespace {

const std::filesystem::path kData(MW_DATA_DIR);

class ArchiveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_library_path();
    library_.emplace(test::create_library(path_));
  }
  int64_t import(const char* file, const TakeMetadata& metadata) {
    const std::filesystem::path path = kData / file;
    const std::string bytes = test::read_bytes(path);
    auto parsed = read_bvh(bytes, path.filename().string());
    EXPECT_TRUE(parsed) << parsed.error().message;
    auto imported = library_->import_take(metadata, path.filename().string(), bytes, *parsed);
    EXPECT_TRUE(imported) << imported.error().message;
    return imported ? imported->take_id : 0;
  }
  std::filesystem::path path_;
  std::optional<Library> library_;
};

TakeMetadata bolero() {
  TakeMetadata metadata;
  metadata.dance.title = "Bolero";
  metadata.dance.choreographer = "Maurice Bejart";
  metadata.dance.fields = {{"music_title", "Boléro"}, {"music_composer", "Maurice Ravel"}, {"date", "1961"}};
  metadata.performers = {"A. Dancer"};
  metadata.fields = {{"roles", "the Melody"},
                     {"rights_holder", "Leeds University"},
                     {"collection", "Gala 1998"},
                     {"relation", "isVersionOf dance:9"},
                     {"relation", "https://example.org/bolero"}};
  metadata.source_path = "/archive/incoming/walk.bvh";
  return metadata;
}

TEST_F(ArchiveTest, FieldsAreKeptInOrderWithRepeatsAndTheirSourceAndAreSearchable) {
  const int64_t take = import("bvh/wspr/walk.bvh", bolero());
  const TakeRecord record = library_->get_take(take).value();
  EXPECT_EQ(record.fields, bolero().fields);
  EXPECT_EQ(record.source_path, "/archive/incoming/walk.bvh");
  const DanceRecord dance = library_->get_dance(record.dance_id.value()).value();
  EXPECT_EQ(dance.info.fields, bolero().dance.fields);
  EXPECT_EQ(test::search_order(*library_, "gala"), (std::vector<std::string>{"take " + std::to_string(take)}));
  const std::vector<std::string> ravel = test::search_order(*library_, "ravel");
  ASSERT_FALSE(ravel.empty());
  EXPECT_EQ(ravel.front(), "dance " + std::to_string(dance.id));
  EXPECT_EQ(test::search_order(*library_, "incoming").size(), 1u);  // the source path
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(ArchiveTest, BadFieldsAreRefusedNamingTheFieldAndChangeNothing) {
  import("bvh/wspr/walk.bvh", bolero());
  const std::string before = library_->dump().value();
  const std::string bytes = test::read_bytes(kData / "bvh/cmu05/005_11.bvh");
  const ParsedMotion parsed = read_bvh(bytes, "005_11.bvh").value();
  const struct {
    std::vector<RecordField> fields;
    bool dance;
    std::string message;
  } cases[] = {{{{"Music Title", "x"}}, false, "take field \"Music Title\": a field name is lowercase"},
               {{{"accession", "  "}}, false, "take field \"accession\": empty value"},
               {{{"date", "1998-13"}}, true, "there is no month 13"},
               {{{"9lives", "x"}}, true, "dance field \"9lives\""}};
  for (const auto& bad : cases) {
    TakeMetadata metadata = bolero();
    (bad.dance ? metadata.dance.fields : metadata.fields) = bad.fields;
    auto refused = library_->import_take(metadata, "005_11.bvh", bytes, parsed);
    ASSERT_FALSE(refused) << bad.message;
    EXPECT_NE(refused.error().message.find(bad.message), std::string::npos) << refused.error().message;
  }
  EXPECT_EQ(library_->dump().value(), before);
}

TEST_F(ArchiveTest, AnExistingDanceGainsMissingFieldsKeepsItsOwnAndCollectsRelations) {
  import("bvh/wspr/walk.bvh", bolero());
  TakeMetadata second;
  second.dance.title = "bolero";
  second.dance.fields = {{"music_title", "Bolero (1928)"}, {"production", "Spring gala"}, {"relation", "dance:4"}};
  const std::string bytes = test::read_bytes(kData / "bvh/cmu05/005_11.bvh");
  auto imported = library_->import_take(second, "005_11.bvh", bytes, read_bvh(bytes, "005_11.bvh").value());
  ASSERT_TRUE(imported) << imported.error().message;
  ASSERT_EQ(imported->warnings.size(), 1u);
  EXPECT_NE(imported->warnings[0].find("music_title stays \"Boléro\""), std::string::npos) << imported->warnings[0];
  const DanceRecord dance = library_->get_dance(library_->get_take(imported->take_id).value().dance_id.value()).value();
  const std::vector<RecordField> expected = {{"music_title", "Boléro"},
                                             {"music_composer", "Maurice Ravel"},
                                             {"date", "1961"},
                                             {"production", "Spring gala"},
                                             {"relation", "dance:4"}};
  EXPECT_EQ(dance.info.fields, expected);
}

TEST_F(ArchiveTest, EditDanceChangesItsTextTagsAndFieldsAndRefusesATakenTitle) {
  const int64_t take = import("bvh/wspr/walk.bvh", bolero());
  const int64_t dance = library_->get_take(take).value().dance_id.value();
  TakeMetadata other;
  other.dance.title = "Bean Setting";
  const std::string bytes = test::read_bytes(kData / "bvh/cmu05/005_11.bvh");
  ASSERT_TRUE(library_->import_take(other, "005_11.bvh", bytes, read_bvh(bytes, "005_11.bvh").value()));

  DanceEdit taken;
  taken.title = "BEAN setting";
  const std::string before = library_->dump().value();
  auto refused = library_->edit_dance(dance, taken);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::Conflict);
  EXPECT_EQ(library_->dump().value(), before);

  DanceEdit edit;
  edit.title = "Boléro";
  edit.genre = "modern";
  edit.add_tags = {"solo"};
  edit.set_fields = {{"production", "Spring gala"}, {"relation", "dance:2"}, {"relation", "dance:3"}};
  edit.unset_fields = {"date"};
  const std::vector<std::string> changes = library_->edit_dance(dance, edit).value();
  EXPECT_EQ(changes.size(), 6u) << testing::PrintToString(changes);
  const DanceRecord edited = library_->get_dance(dance).value();
  EXPECT_EQ(edited.info.title, "Boléro");
  EXPECT_EQ(edited.info.tags, std::vector<std::string>{"solo"});
  const std::vector<RecordField> expected = {{"music_title", "Boléro"},
                                             {"music_composer", "Maurice Ravel"},
                                             {"production", "Spring gala"},
                                             {"relation", "dance:2"},
                                             {"relation", "dance:3"}};
  EXPECT_EQ(edited.info.fields, expected);
  EXPECT_EQ(library_->get_take(take).value().dance_title, "Boléro");
  EXPECT_EQ(test::search_order(*library_, "spring").front(), "dance " + std::to_string(dance));
  DanceEdit missing;
  missing.unset_fields = {"accession"};
  EXPECT_EQ(library_->edit_dance(dance, missing).error().kind, ErrorKind::NotFound);
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(ArchiveTest, EditTakeSetsAndUnsetsFields) {
  const int64_t take = import("bvh/wspr/walk.bvh", bolero());
  TakeEdit edit;
  edit.set_fields = {{"accession", "LU-1998-004"}};
  edit.unset_fields = {"collection", "relation"};
  const std::vector<std::string> changes = library_->edit_take(take, edit).value();
  EXPECT_EQ(changes.size(), 3u) << testing::PrintToString(changes);
  const std::vector<RecordField> expected = {
      {"roles", "the Melody"}, {"rights_holder", "Leeds University"}, {"accession", "LU-1998-004"}};
  EXPECT_EQ(library_->get_take(take).value().fields, expected);
  EXPECT_TRUE(test::search_order(*library_, "gala").empty());
  EXPECT_EQ(test::search_order(*library_, "LU-1998-004").size(), 1u);
}

TEST_F(ArchiveTest, AnEmptyDanceCanBeDeletedAndIsStampedDeleted) {
  const int64_t take = import("bvh/wspr/walk.bvh", bolero());
  const int64_t dance = library_->get_take(take).value().dance_id.value();
  EXPECT_EQ(library_->delete_dance(dance).error().kind, ErrorKind::Referenced);
  TakeEdit move;
  move.dance = "Bolero 2";
  ASSERT_TRUE(library_->edit_take(take, move));
  ASSERT_TRUE(library_->delete_dance(dance));
  EXPECT_EQ(library_->get_dance(dance).error().kind, ErrorKind::NotFound);
  const std::vector<RecordStamp> stamps = library_->record_stamps().value();
  const auto stamp = std::find_if(stamps.begin(), stamps.end(), [&](const RecordStamp& s) {
    return s.kind == RecordStamp::Kind::Dance && s.id == dance;
  });
  ASSERT_NE(stamp, stamps.end());
  EXPECT_TRUE(stamp->deleted);
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(ArchiveTest, EveryChangeToARecordOrItsRowsMovesItsStamp) {
  const int64_t take = import("bvh/wspr/walk.bvh", bolero());
  const auto stamp_of = [&](RecordStamp::Kind kind, int64_t id) {
    const std::vector<RecordStamp> stamps = library_->record_stamps().value();
    for (const RecordStamp& stamp : stamps) {
      if (stamp.kind == kind && stamp.id == id) return stamp;
    }
    return RecordStamp{};
  };
  const int64_t dance = library_->get_take(take).value().dance_id.value();
  EXPECT_FALSE(stamp_of(RecordStamp::Kind::Take, take).changed_at.empty());
  EXPECT_FALSE(stamp_of(RecordStamp::Kind::Dance, dance).changed_at.empty());
  const auto age = [&] { test::raw_exec(path_, "UPDATE record_stamp SET changed_at = '2000-01-01T00:00:00Z'"); };
  age();
  TakeEdit tag;
  tag.add_tags = {"rehearsal"};  // a row of take_tag only
  ASSERT_TRUE(library_->edit_take(take, tag));
  EXPECT_GT(stamp_of(RecordStamp::Kind::Take, take).changed_at, "2000-01-01T00:00:00Z");
  EXPECT_EQ(stamp_of(RecordStamp::Kind::Dance, dance).changed_at, "2000-01-01T00:00:00Z");
  age();
  DanceEdit field;
  field.set_fields = {{"accession", "D-1"}};  // a row of dance_field only
  ASSERT_TRUE(library_->edit_dance(dance, field));
  EXPECT_GT(stamp_of(RecordStamp::Kind::Dance, dance).changed_at, "2000-01-01T00:00:00Z");
  ASSERT_TRUE(library_->delete_take(take, true));
  const RecordStamp gone = stamp_of(RecordStamp::Kind::Take, take);
  EXPECT_TRUE(gone.deleted);
}

// ---- fixity ----------------------------------------------------------------------------------------------------

class FixityTest : public ArchiveTest {
 protected:
  void SetUp() override {
    ArchiveTest::SetUp();
    first_ = import("bvh/cmu05/005_11.bvh", {});
    second_ = import("bvh/cmu05/005_06.bvh", {});
  }
  std::vector<FixityEvent> verify_all() {
    VerifyOptions options;
    options.agent = "cli:test";
    return library_->verify_originals(options).value().events;
  }
  const FixityEvent& event_of(const std::vector<FixityEvent>& events, int64_t take) {
    const auto found =
        std::find_if(events.begin(), events.end(), [&](const FixityEvent& e) { return e.take_id == take; });
    EXPECT_NE(found, events.end());
    return *found;
  }
  // Runs the audit twice: the damage is found both times (nothing was repaired), the other take stays intact.
  void expect_found(int64_t damaged, const std::string& detail_part, bool other_intact = true) {
    for (int run = 0; run < 2; ++run) {
      const std::vector<FixityEvent> events = verify_all();
      ASSERT_EQ(events.size(), 2u);
      const FixityEvent& bad = event_of(events, damaged);
      EXPECT_FALSE(bad.passed);
      EXPECT_EQ(bad.name, library_->get_take(damaged).value().source_name);
      EXPECT_EQ(bad.expected_sha256, library_->get_take(damaged).value().sha256);
      EXPECT_NE(bad.found_sha256, bad.expected_sha256);
      EXPECT_NE(bad.detail.find(detail_part), std::string::npos) << bad.detail;
      EXPECT_EQ(event_of(events, damaged == first_ ? second_ : first_).passed, other_intact);
    }
    EXPECT_GE(library_->fixity_status().value().failing, 1);
  }
  int64_t first_ = 0, second_ = 0;
};

TEST_F(FixityTest, IntactOriginalsPassAndTheirEventsAreRecorded) {
  const FixityStatus before = library_->fixity_status().value();
  EXPECT_EQ(before.files, 2);
  EXPECT_EQ(before.never_verified, 2);
  EXPECT_TRUE(before.oldest_verified_at.empty());
  const std::vector<FixityEvent> events = verify_all();
  ASSERT_EQ(events.size(), 2u);
  for (const FixityEvent& event : events) {
    EXPECT_TRUE(event.passed) << event.name << ": " << event.detail;
    EXPECT_EQ(event.found_sha256, event.expected_sha256);
    EXPECT_EQ(event.agent, "cli:test");
  }
  EXPECT_EQ(sha256_hex(test::read_bytes(kData / "bvh/cmu05/005_11.bvh")).value(),
            event_of(events, first_).found_sha256);
  const FixityStatus after = library_->fixity_status().value();
  EXPECT_EQ(after.never_verified, 0);
  EXPECT_EQ(after.failing, 0);
  EXPECT_FALSE(after.oldest_verified_at.empty());
  EXPECT_EQ(library_->fixity_events(first_).value().size(), 1u);
}

TEST_F(FixityTest, ABudgetVerifiesTheNeverVerifiedThenTheOldestFirst) {
  VerifyOptions options;
  options.budget_s = 1e-9;  // one file a run: the budget is spent by the first
  const VerifyReport first = library_->verify_originals(options).value();
  ASSERT_EQ(first.events.size(), 1u);
  EXPECT_EQ(first.not_reached, 1);
  const VerifyReport second = library_->verify_originals(options).value();
  ASSERT_EQ(second.events.size(), 1u);
  EXPECT_NE(second.events[0].take_id, first.events[0].take_id);  // the one never verified
  const VerifyReport third = library_->verify_originals(options).value();
  EXPECT_EQ(third.events[0].take_id, first.events[0].take_id);  // now the oldest
  options.take_ids = {99};
  EXPECT_EQ(library_->verify_originals(options).error().kind, ErrorKind::NotFound);
}

TEST_F(FixityTest, OneFlippedByteIsFound) {
  test::raw_exec(path_,
                 "UPDATE original SET bytes = CAST(substr(bytes, 1, 999) || CASE WHEN substr(bytes, 1000, 1) "
                 "= X'41' THEN X'42' ELSE X'41' END || substr(bytes, 1001) AS BLOB) WHERE take_id = " +
                     std::to_string(first_));
  ASSERT_FALSE(library_->original_bytes(first_));  // the library refuses to hand the bytes out too
  expect_found(first_, "");
}

TEST_F(FixityTest, ATruncationIsFoundWithTheSizes) {
  test::raw_exec(path_, "UPDATE original SET bytes = substr(bytes, 1, length(bytes) - 100) WHERE take_id = " +
                            std::to_string(first_));
  expect_found(first_, "bytes stored");
}

TEST_F(FixityTest, BytesSwappedBetweenTwoTakesAreFoundInBoth) {
  test::raw_exec(path_,
                 "CREATE TEMP TABLE kept AS SELECT id, bytes FROM original; UPDATE original SET bytes = (SELECT "
                 "k.bytes FROM kept k WHERE k.id <> original.id)");
  expect_found(first_, "", false);
  const std::vector<FixityEvent> events = verify_all();
  EXPECT_FALSE(event_of(events, second_).passed);
  EXPECT_EQ(event_of(events, second_).found_sha256, event_of(events, first_).expected_sha256);
}

TEST_F(FixityTest, AZeroedPageOfTheFileIsFound) {
  // The page of the file that holds bytes from the middle of the first original: found by content, zeroed on disk
  // with the library closed (and its WAL checkpointed into the file).
  const std::string original = test::read_bytes(kData / "bvh/cmu05/005_11.bvh");
  library_.reset();
  test::raw_exec(path_, "PRAGMA wal_checkpoint(TRUNCATE)");
  std::string file = test::read_bytes(path_);
  const size_t at = file.find(original.substr(original.size() / 2, 200));
  ASSERT_NE(at, std::string::npos);
  // The page size is the header's 16-bit big-endian value at offset 16 (1 means 65536).
  const size_t header_size = (static_cast<unsigned char>(file[16]) << 8) | static_cast<unsigned char>(file[17]);
  const size_t page_size = header_size == 1 ? 65536 : header_size;
  const size_t page = at / page_size;
  {
    std::fstream out(path_, std::ios::in | std::ios::out | std::ios::binary);
    out.seekp(static_cast<std::streamoff>(page * page_size));
    out.write(std::string(page_size, '\0').data(), page_size);
  }
  library_.emplace(Library::open(path_, OpenMode::MustExist).value());
  expect_found(first_, "");
}

}  // namespace
}  // namespace mw

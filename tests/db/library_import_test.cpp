// Importing takes: one transaction each, duplicates skipped, and a failed or interrupted import changing nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include "db/library.h"
#include "db_test_support.h"

namespace mw {
namespace {

using test::create_library;
using test::sample_metadata;
using test::synthetic_motion;
using test::temp_library_path;

class ImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = temp_library_path();
    library_.emplace(create_library(path_));
    // Something already in the library, so that "unchanged" is not just "empty".
    auto first = library_->import_take(sample_metadata(), "first.bvh", "first bytes", synthetic_motion(20, 4, 1));
    ASSERT_TRUE(first) << first.error().message;
    ASSERT_TRUE(library_->add_clip(first->take_id, {.begin_frame = 0, .end_frame = 10, .label = "start"}));
    before_ = library_->dump().value();
  }

  std::string dump() { return library_->dump().value(); }

  std::filesystem::path path_;
  std::optional<Library> library_;
  std::string before_;
};

TEST_F(ImportTest, ReimportOfTheSameBytesIsSkipped) {
  const int64_t generation = library_->generation().value();
  TakeMetadata other = sample_metadata();
  other.dance.title = "Giselle";  // different metadata, same bytes: still the same take
  other.performers = {"Someone Else"};
  auto again = library_->import_take(other, "renamed.bvh", "first bytes", synthetic_motion(3, 2, 5));
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->outcome, ImportOutcome::Skipped);
  EXPECT_EQ(again->take_id, 1);
  EXPECT_EQ(again->sha256, library_->get_take(1).value().sha256);
  EXPECT_EQ(dump(), before_);
  EXPECT_EQ(library_->generation().value(), generation);
  EXPECT_EQ(library_->find_take_by_sha256(again->sha256).value(), std::optional<int64_t>(1));
  EXPECT_EQ(library_->find_take_by_sha256(std::string(64, '0')).value(), std::nullopt);
}

TEST_F(ImportTest, GenerationIncrementsOnEveryImport) {
  const int64_t generation = library_->generation().value();
  ASSERT_TRUE(library_->import_take({}, "second.bvh", "second bytes", synthetic_motion(5, 2, 2)));
  EXPECT_EQ(library_->generation().value(), generation + 1);
  ASSERT_TRUE(library_->import_take({}, "third.bvh", "third bytes", synthetic_motion(5, 2, 3)));
  EXPECT_EQ(library_->generation().value(), generation + 2);
}

TEST_F(ImportTest, DancesAndPerformersAreFoundByName) {
  TakeMetadata metadata;
  metadata.dance.title = "  swan lake ";          // trimmed, and the title compares case-insensitively
  metadata.dance.genre = "modern";                // differs from the stored "ballet": kept, with a warning
  metadata.dance.tags = {"Adagio", "white act"};  // "Adagio" is already there as "adagio"
  metadata.performers = {"anna pavlova", "Tamara Karsavina", "Tamara Karsavina"};
  auto imported = library_->import_take(metadata, "second.bvh", "second bytes", synthetic_motion(5, 4, 2));
  ASSERT_TRUE(imported) << imported.error().message;
  ASSERT_EQ(imported->warnings.size(), 1u);
  EXPECT_NE(imported->warnings[0].find("genre stays \"ballet\""), std::string::npos) << imported->warnings[0];

  const auto dances = library_->list_dances().value();
  ASSERT_EQ(dances.size(), 1u);
  EXPECT_EQ(dances[0].info.title, "Swan Lake");
  EXPECT_EQ(dances[0].info.genre, "ballet");
  EXPECT_EQ(dances[0].info.tags, (std::vector<std::string>{"classical", "adagio", "white act"}));
  EXPECT_EQ(dances[0].take_count, 2);
  const TakeRecord take = library_->get_take(imported->take_id).value();
  EXPECT_EQ(take.performers, (std::vector<std::string>{"Anna Pavlova", "Tamara Karsavina"}));
  EXPECT_EQ(take.dance_id, dances[0].id);
  // The first take's search text includes the dance's new tag.
  const auto hits = library_->search("white act").value();
  EXPECT_EQ(hits.size(), 3u);  // the dance and both its takes
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(ImportTest, EmptyDanceFieldsAreFilledIn) {
  TakeMetadata bare;
  bare.dance.title = "Bolero";
  ASSERT_TRUE(library_->import_take(bare, "a.bvh", "a", synthetic_motion(5, 2, 2)));
  TakeMetadata fuller = bare;
  fuller.dance.choreographer = "Maurice Bejart";
  auto imported = library_->import_take(fuller, "b.bvh", "b", synthetic_motion(5, 2, 3));
  ASSERT_TRUE(imported);
  EXPECT_TRUE(imported->warnings.empty());
  const auto takes = library_->list_takes({.dance = "Bolero"}).value();
  ASSERT_EQ(takes.size(), 2u);
  EXPECT_EQ(library_->get_dance(*takes[0].dance_id).value().info.choreographer, "Maurice Bejart");
  EXPECT_EQ(library_->search("bejart").value().size(), 3u);
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(ImportTest, CancellingAtAnyStageChangesNothing) {
  const std::vector<std::string> stages = {"dance",    "performers", "take",  "original",
                                           "skeleton", "motion",     "index", "commit"};
  std::vector<std::string> seen;
  ImportOptions watch;
  watch.keep_going = [&](std::string_view stage) {
    seen.emplace_back(stage);
    return true;
  };
  // A new dance and performer, so that every stage writes something.
  TakeMetadata metadata;
  metadata.dance = {"Giselle", "ballet", "Coralli", "", "", {"romantic"}};
  metadata.performers = {"Carlotta Grisi"};
  for (const std::string& cancel_at : stages) {
    ImportOptions options;
    options.keep_going = [&](std::string_view stage) { return stage != cancel_at; };
    auto result = library_->import_take(metadata, "new.bvh", "new bytes", synthetic_motion(30, 5, 9), options);
    ASSERT_FALSE(result) << cancel_at;
    EXPECT_NE(result.error().message.find("cancelled at stage \"" + cancel_at + "\""), std::string::npos)
        << result.error().message;
    EXPECT_EQ(dump(), before_) << cancel_at;
  }
  auto imported = library_->import_take(metadata, "new.bvh", "new bytes", synthetic_motion(30, 5, 9), watch);
  ASSERT_TRUE(imported);
  EXPECT_EQ(seen, stages);
}

TEST_F(ImportTest, AnExceptionFromTheCallbackRollsBack) {
  ImportOptions options;
  options.keep_going = [](std::string_view stage) -> bool {
    if (stage == "motion") throw std::runtime_error("user pressed Ctrl-C");
    return true;
  };
  auto result = library_->import_take({}, "new.bvh", "new bytes", synthetic_motion(5, 2, 2), options);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("Ctrl-C"), std::string::npos);
  EXPECT_EQ(dump(), before_);
}

TEST_F(ImportTest, AConstraintViolationMidwayChangesNothing) {
  // The motion row is written after the take, original and skeleton: make SQLite refuse it.
  library_.reset();
  test::raw_exec(path_,
                 "CREATE TRIGGER refuse_motion BEFORE INSERT ON motion BEGIN SELECT RAISE(ABORT, 'disk on fire'); END");
  library_.emplace(Library::open(path_, OpenMode::MustExist).value());
  const std::string before = dump();
  TakeMetadata metadata = sample_metadata();
  metadata.dance.title = "Giselle";
  metadata.performers = {"Carlotta Grisi"};
  auto result = library_->import_take(metadata, "new.bvh", "new bytes", synthetic_motion(5, 2, 2));
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("disk on fire"), std::string::npos) << result.error().message;
  EXPECT_NE(result.error().message.find(path_.string()), std::string::npos) << result.error().message;
  EXPECT_EQ(dump(), before);
}

TEST_F(ImportTest, InvalidInputIsRefusedBeforeAnyWrite) {
  const auto refuse = [&](const TakeMetadata& metadata, const ParsedMotion& parsed, std::string_view expected,
                          std::string_view source = "new.bvh") {
    auto result = library_->import_take(metadata, source, "new bytes", parsed);
    ASSERT_FALSE(result) << expected;
    EXPECT_NE(result.error().message.find(expected), std::string::npos) << result.error().message;
    EXPECT_EQ(dump(), before_);
  };
  const ParsedMotion good = synthetic_motion(5, 3, 2);
  TakeMetadata metadata;
  // A date of the right shape names the number that is wrong, not the shape.
  metadata.date = "2024-02-30";
  refuse(metadata, good, "date: \"2024-02-30\": day 30 is not in that month (2024-02 has 29 days)");
  metadata.date = "2023-02-29";
  refuse(metadata, good, "day 29 is not in that month (2023-02 has 28 days)");
  metadata.date = "2024-04-00";
  refuse(metadata, good, "day 00 is not in that month (2024-04 has 30 days)");
  metadata.date = "2024-13";
  refuse(metadata, good, "date: \"2024-13\": there is no month 13 (01 to 12)");
  metadata.date = "15/03/2024";
  refuse(metadata, good, "date: \"15/03/2024\" is not YYYY, YYYY-MM or YYYY-MM-DD");
  metadata.date = "2024-1a-01";
  refuse(metadata, good, "is not YYYY, YYYY-MM or YYYY-MM-DD");
  metadata = {};
  metadata.place = "Kyoto \xff";
  refuse(metadata, good, "place: not valid UTF-8");
  metadata = {};
  metadata.performers = {"Anna", "  "};
  refuse(metadata, good, "performers[1]: empty");
  metadata = {};
  metadata.dance.genre = "ballet";
  refuse(metadata, good, "without a title");
  refuse({}, good, "source name is empty", "  ");
  {
    ImportOptions options;
    options.companion_files = {{" ", "bytes"}};
    auto result = library_->import_take({}, "new.amc", "new bytes", good, options);
    ASSERT_FALSE(result);
    EXPECT_NE(result.error().message.find("companion file 0: the name is empty"), std::string::npos);
    EXPECT_EQ(dump(), before_);
  }

  ParsedMotion mismatch = good;
  mismatch.motion.joint_count = 2;
  refuse({}, mismatch, "joints");
  ParsedMotion no_frames = good;
  no_frames.motion = {};
  no_frames.motion.frame_rate = 120.0;
  no_frames.motion.joint_count = 3;
  refuse({}, no_frames, "no frames");
  ParsedMotion bad_parent = good;
  bad_parent.skeleton.joints[1].parent = 2;
  refuse({}, bad_parent, "parent 2 is not before it");
  ParsedMotion short_arrays = good;
  short_arrays.motion.root_positions.pop_back();
  refuse({}, short_arrays, "array sizes");
  ParsedMotion bad_scale = good;
  bad_scale.skeleton.unit_scale = 0.0;
  refuse({}, bad_scale, "unit scale");
  // The readers' limits, applied again by the library (issue 16).
  for (const double rate : {1e300, 2.8e-7, 0.5, 20000.0}) {
    ParsedMotion odd_rate = good;
    odd_rate.motion.frame_rate = rate;
    refuse({}, odd_rate, "is outside 1-10000 fps");
  }
  ParsedMotion too_deep = good;
  for (int j = 0; j < kMaxSkeletonDepth; ++j) {
    Joint joint = too_deep.skeleton.joints.back();
    joint.name = "deep" + std::to_string(j);
    joint.parent = too_deep.skeleton.joint_count() - 1;
    too_deep.skeleton.joints.push_back(joint);
  }
  too_deep.motion.allocate(too_deep.motion.frame_count, too_deep.skeleton.joint_count());
  refuse({}, too_deep, "nested deeper than 256");
}

TEST_F(ImportTest, KilledProcessMidImportLeavesTheLibraryAsItWas) {
  // The child writes the take, original, skeleton and motion rows, then dies without committing or rolling back.
  const std::filesystem::path path = path_;
  library_.reset();
  // "fast" forks right here; "threadsafe" would re-run SetUp() in the child and recreate the file.
  GTEST_FLAG_SET(death_test_style, "fast");
  EXPECT_EXIT(
      {
        auto library = Library::open(path, OpenMode::MustExist);
        if (!library) _exit(1);
        ImportOptions options;
        options.keep_going = [](std::string_view stage) {
          if (stage == "index") _exit(42);
          return true;
        };
        (void)library->import_take(sample_metadata(), "killed.bvh", std::string(8 << 20, 'x'),
                                   synthetic_motion(200, 10, 5), options);
        _exit(2);
      },
      ::testing::ExitedWithCode(42), "");
  // The 8 MB original overflowed SQLite's page cache, so uncommitted pages did reach the WAL on disk.
  const std::filesystem::path wal = path.string() + "-wal";
  ASSERT_TRUE(std::filesystem::exists(wal));
  EXPECT_GT(std::filesystem::file_size(wal), 4u << 20);
  library_.emplace(Library::open(path_, OpenMode::MustExist).value());
  EXPECT_EQ(dump(), before_);
  EXPECT_TRUE(library_->check().value().empty());
}

}  // namespace
}  // namespace mw

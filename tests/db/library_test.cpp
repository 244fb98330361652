// Opening and creating library files, and reading back what was imported.
#include "db/library.h"
#include "motion/units.h"

#include <gtest/gtest.h>

#include <fstream>

#include "db_test_support.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

using test::create_library;
using test::temp_library_path;

std::filesystem::path walk_path() { return std::filesystem::path(MW_DATA_DIR) / "bvh/wspr/walk.bvh"; }

TEST(Library, CreatesANewFileInWalMode) {
  const auto path = temp_library_path();
  Library library = create_library(path);
  EXPECT_EQ(library.schema_version(), kLibrarySchemaVersion);
  EXPECT_EQ(library.path(), path);
  EXPECT_EQ(library.generation().value(), 0);
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_TRUE(library.list_takes().value().empty());
  EXPECT_TRUE(library.list_dances().value().empty());
  EXPECT_TRUE(library.check().value().empty());
  const std::string dump = library.dump().value();
  EXPECT_NE(dump.find("user_version " + std::to_string(kLibrarySchemaVersion) + "\n"), std::string::npos);
  EXPECT_NE(dump.find("application_id 1297566786\n"), std::string::npos);  // 'MWLB'
  // The database header records WAL (file format bytes 18 and 19 are 2).
  std::ifstream in(path, std::ios::binary);
  char header[20];
  in.read(header, 20);
  EXPECT_EQ(header[18], 2);
  EXPECT_EQ(header[19], 2);
}

TEST(Library, MustExistRefusesAMissingFile) {
  const auto path = temp_library_path();
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_FALSE(library);
  EXPECT_NE(library.error().message.find("no such library file"), std::string::npos) << library.error().message;
  EXPECT_NE(library.error().message.find(path.string()), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(Library::open(path, OpenMode::ReadOnly));
}

TEST(Library, RefusesFilesThatAreNotLibraries) {
  const auto text = temp_library_path("-text");
  std::ofstream(text) << "HIERARCHY\nROOT Hips\n{\n}\n";
  auto library = Library::open(text, OpenMode::CreateIfMissing);
  ASSERT_FALSE(library);
  EXPECT_NE(library.error().message.find("not a SQLite database"), std::string::npos) << library.error().message;
  EXPECT_EQ(test::read_bytes(text), "HIERARCHY\nROOT Hips\n{\n}\n");

  const auto other = temp_library_path("-other");
  { std::ofstream touch(other); }
  test::raw_exec(other, "CREATE TABLE songs (title TEXT)");
  auto foreign = Library::open(other, OpenMode::CreateIfMissing);
  ASSERT_FALSE(foreign);
  EXPECT_NE(foreign.error().message.find("not a MotionWave library"), std::string::npos) << foreign.error().message;

  const auto empty = temp_library_path("-empty");
  { std::ofstream touch(empty); }
  EXPECT_FALSE(Library::open(empty, OpenMode::MustExist));
  EXPECT_TRUE(Library::open(empty, OpenMode::CreateIfMissing));  // an empty file is initialised on request

  EXPECT_FALSE(Library::open(std::filesystem::path(MW_TEST_TMP), OpenMode::CreateIfMissing));  // a directory
  auto nowhere =
      Library::open(std::filesystem::path(MW_TEST_TMP) / "no/such/dir/lib.sqlite", OpenMode::CreateIfMissing);
  ASSERT_FALSE(nowhere);
  EXPECT_NE(nowhere.error().message.find("does not exist"), std::string::npos) << nowhere.error().message;
}

TEST(Library, ReopensWhatItWrote) {
  const auto path = temp_library_path();
  int64_t take_id = 0;
  {
    Library library = create_library(path);
    auto imported =
        library.import_take(test::sample_metadata(), "synthetic.bvh", "bytes", test::synthetic_motion(10, 3));
    ASSERT_TRUE(imported) << imported.error().message;
    take_id = imported->take_id;
  }
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->get_take(take_id).value().source_name, "synthetic.bvh");
  EXPECT_EQ(library->generation().value(), 1);
}

TEST(Library, ImportsARealFileAndReadsItBack) {
  const std::string bytes = test::read_bytes(walk_path());
  auto parsed = read_skeleton_motion(walk_path());
  ASSERT_TRUE(parsed) << parsed.error().message;
  Library library = create_library(temp_library_path());
  auto imported = library.import_take(test::sample_metadata(), "walk.bvh", bytes, *parsed);
  ASSERT_TRUE(imported) << imported.error().message;
  EXPECT_EQ(imported->outcome, ImportOutcome::Imported);
  EXPECT_EQ(imported->sha256, "cf56db43157acc3d200b3d4215523f54d354a8926bea67e1f6c8031bd335ba7e");
  EXPECT_TRUE(imported->warnings.empty());

  // The original comes back byte for byte, equal to the file in data/.
  auto original = library.original_bytes(imported->take_id);
  ASSERT_TRUE(original) << original.error().message;
  EXPECT_EQ(original->size(), bytes.size());
  EXPECT_TRUE(*original == bytes);

  auto take = library.get_take(imported->take_id);
  ASSERT_TRUE(take) << take.error().message;
  EXPECT_EQ(take->source_name, "walk.bvh");
  EXPECT_EQ(take->source_format, "bvh");
  EXPECT_EQ(take->frame_count, parsed->motion.frame_count);
  EXPECT_EQ(take->joint_count, parsed->skeleton.joint_count());
  EXPECT_EQ(take->frame_rate, parsed->motion.frame_rate);
  EXPECT_EQ(take->original_size, static_cast<int64_t>(bytes.size()));
  EXPECT_EQ(take->sha256, imported->sha256);
  EXPECT_EQ(take->unit_scale, parsed->skeleton.unit_scale);
  EXPECT_EQ(take->unit_source, parsed->unit_source);
  EXPECT_FLOAT_EQ(static_cast<float>(take->height_m),
                  static_cast<float>(estimate_standing_height(parsed->skeleton, parsed->motion)));
  EXPECT_GT(take->height_m, 1.4);
  EXPECT_LT(take->height_m, 2.1);
  EXPECT_EQ(take->dance_title, "Swan Lake");
  EXPECT_EQ(take->performers, (std::vector<std::string>{"Anna Pavlova", "Vaslav Nijinsky"}));
  EXPECT_EQ(take->date, "2024-03-15");
  EXPECT_EQ(take->place, "Kyoto studio B");
  EXPECT_EQ(take->capture_system, "Vicon MX, 12 cameras");
  EXPECT_EQ(take->licence, "CC BY 4.0, captured for the archive");
  EXPECT_EQ(take->notes, "second attempt");
  EXPECT_EQ(take->created_at.size(), 20u);  // 2025-01-31T12:00:00Z
  EXPECT_EQ(take->created_at.back(), 'Z');
  EXPECT_EQ(take->clip_count, 0);

  // The motion decodes to exactly what was imported.
  auto loaded = library.load_motion(imported->take_id);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->unit_source, parsed->unit_source);
  EXPECT_EQ(loaded->motion.frame_rate, parsed->motion.frame_rate);
  EXPECT_EQ(loaded->motion.frame_count, parsed->motion.frame_count);
  EXPECT_EQ(loaded->motion.root_positions, parsed->motion.root_positions);
  EXPECT_EQ(loaded->motion.local_rotations, parsed->motion.local_rotations);
  EXPECT_EQ(loaded->motion.translated_joints, parsed->motion.translated_joints);
  EXPECT_EQ(loaded->motion.joint_translations, parsed->motion.joint_translations);
  ASSERT_EQ(loaded->skeleton.joint_count(), parsed->skeleton.joint_count());
  EXPECT_EQ(loaded->skeleton.unit_scale, parsed->skeleton.unit_scale);
  EXPECT_EQ(loaded->skeleton.source_format, "bvh");
  for (int j = 0; j < parsed->skeleton.joint_count(); ++j) {
    EXPECT_EQ(loaded->skeleton.joints[j].name, parsed->skeleton.joints[j].name);
    EXPECT_EQ(loaded->skeleton.joints[j].parent, parsed->skeleton.joints[j].parent);
    EXPECT_EQ(loaded->skeleton.joints[j].offset, parsed->skeleton.joints[j].offset);
    EXPECT_EQ(loaded->skeleton.joints[j].channels, parsed->skeleton.joints[j].channels);
    EXPECT_EQ(loaded->skeleton.joints[j].rotation_order, parsed->skeleton.joints[j].rotation_order);
    EXPECT_EQ(loaded->skeleton.joints[j].end_site.has_value(), parsed->skeleton.joints[j].end_site.has_value());
  }
  EXPECT_TRUE(library.check().value().empty());
}

TEST(Library, ImportsAsfAmcAndBvhFromSeveralSources) {
  Library library = create_library(temp_library_path());
  const std::filesystem::path data(MW_DATA_DIR);
  for (const auto& relative : {"amc/hdm05/HDM_bk_walk.amc", "bvh/cmu131/131_03.bvh", "bvh/wspr/walk.bvh"}) {
    auto parsed = read_skeleton_motion(data / relative);
    ASSERT_TRUE(parsed) << parsed.error().message;
    // An AMC motion keeps its ASF skeleton file beside it.
    ImportOptions options;
    std::string asf_bytes;
    if (std::filesystem::path(relative).extension() == ".amc") {
      auto asf = find_asf_for(data / relative);
      ASSERT_TRUE(asf) << asf.error().message;
      asf_bytes = test::read_bytes(*asf);
      options.companion_files = {{asf->filename().string(), asf_bytes}};
    }
    auto imported = library.import_take({}, std::filesystem::path(relative).filename().string(),
                                        test::read_bytes(data / relative), *parsed, options);
    ASSERT_TRUE(imported) << imported.error().message;
    auto companions = library.companion_files(imported->take_id);
    ASSERT_TRUE(companions) << companions.error().message;
    if (asf_bytes.empty()) {
      EXPECT_TRUE(companions->empty());
    } else {
      ASSERT_EQ(companions->size(), 1u);
      EXPECT_EQ((*companions)[0].name, "HDM_bk.asf");
      EXPECT_TRUE((*companions)[0].bytes == asf_bytes);
    }
    auto loaded = library.load_motion(imported->take_id);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_EQ(loaded->motion.local_rotations, parsed->motion.local_rotations) << relative;
    EXPECT_EQ(loaded->skeleton.source_format, parsed->skeleton.source_format) << relative;
  }
  const auto takes = library.list_takes().value();
  ASSERT_EQ(takes.size(), 3u);
  EXPECT_EQ(takes[0].source_format, "asf");
  EXPECT_EQ(takes[0].companion_files, std::vector<std::string>{"HDM_bk.asf"});
  EXPECT_TRUE(takes[1].companion_files.empty());
  EXPECT_FALSE(takes[0].dance_id.has_value());
  EXPECT_TRUE(takes[0].performers.empty());
  EXPECT_TRUE(library.check().value().empty());
}

TEST(Library, ListsAndFiltersTakesAndDances) {
  Library library = create_library(temp_library_path());
  TakeMetadata swan = test::sample_metadata();
  TakeMetadata bolero;
  bolero.dance = {"Bolero", "modern", "Maurice Bejart", "", "", {"solo"}};
  bolero.performers = {"Jorge Donn"};
  TakeMetadata swan_again = swan;
  swan_again.performers = {"Vaslav Nijinsky"};
  ASSERT_TRUE(library.import_take(swan, "a.bvh", "a", test::synthetic_motion(5, 2, 1)));
  ASSERT_TRUE(library.import_take(bolero, "b.bvh", "b", test::synthetic_motion(5, 2, 2)));
  ASSERT_TRUE(library.import_take(swan_again, "c.bvh", "c", test::synthetic_motion(5, 2, 3)));
  ASSERT_TRUE(library.import_take({}, "d.bvh", "d", test::synthetic_motion(5, 2, 4)));

  const auto names = [](const std::vector<TakeRecord>& takes) {
    std::vector<std::string> out;
    for (const auto& take : takes) out.push_back(take.source_name);
    return out;
  };
  using Names = std::vector<std::string>;
  EXPECT_EQ(names(library.list_takes().value()), (Names{"a.bvh", "b.bvh", "c.bvh", "d.bvh"}));
  EXPECT_EQ(names(library.list_takes({.genre = "BALLET"}).value()), (Names{"a.bvh", "c.bvh"}));
  EXPECT_EQ(names(library.list_takes({.performer = "vaslav nijinsky"}).value()), (Names{"a.bvh", "c.bvh"}));
  EXPECT_EQ(names(library.list_takes({.performer = "Anna Pavlova"}).value()), (Names{"a.bvh"}));
  EXPECT_EQ(names(library.list_takes({.dance = "bolero"}).value()), (Names{"b.bvh"}));
  EXPECT_EQ(names(library.list_takes({.genre = "ballet", .dance = "Bolero"}).value()), Names{});
  EXPECT_EQ(names(library.list_takes({.performer = "Nobody"}).value()), Names{});

  const auto dances = library.list_dances().value();
  ASSERT_EQ(dances.size(), 2u);
  EXPECT_EQ(dances[0].info.title, "Bolero");
  EXPECT_EQ(dances[0].take_count, 1);
  EXPECT_EQ(dances[1].info.title, "Swan Lake");
  EXPECT_EQ(dances[1].take_count, 2);
  EXPECT_EQ(dances[1].info.tags, (std::vector<std::string>{"classical", "adagio"}));
  EXPECT_EQ(dances[1].info.choreographer, "Marius Petipa");

  auto dance = library.get_dance(dances[1].id);
  ASSERT_TRUE(dance);
  EXPECT_EQ(dance->info.notes, "Act II, white swan adagio");
  auto missing = library.get_dance(999);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no dance with id 999"), std::string::npos);
  EXPECT_FALSE(library.get_take(999));
  EXPECT_FALSE(library.load_motion(999));
  EXPECT_FALSE(library.original_bytes(999));
}

// A performer remembered in part was found by nobody: the filter needed the full name. Now a name no performer has
// exactly is a case-insensitive contains match; a performer of exactly that name still wins.
TEST(Library, FiltersTakesByPartOfAPerformersNameUnlessOneHasItExactly) {
  Library library = create_library(temp_library_path());
  TakeMetadata ann, anna, both;
  ann.performers = {"Ann"};
  anna.performers = {"Anna Pavlova"};
  both.performers = {"Joanna Smith", "Vaslav Nijinsky"};
  ASSERT_TRUE(library.import_take(ann, "a.bvh", "a", test::synthetic_motion(5, 2, 1)));
  ASSERT_TRUE(library.import_take(anna, "b.bvh", "b", test::synthetic_motion(5, 2, 2)));
  ASSERT_TRUE(library.import_take(both, "c.bvh", "c", test::synthetic_motion(5, 2, 3)));
  const auto names = [](const std::vector<TakeRecord>& takes) {
    std::vector<std::string> out;
    for (const auto& take : takes) out.push_back(take.source_name);
    return out;
  };
  using Names = std::vector<std::string>;
  EXPECT_EQ(names(library.list_takes({.performer = "ann"}).value()), (Names{"a.bvh"}));  // Ann herself
  EXPECT_EQ(names(library.list_takes({.performer = "ANNA"}).value()), (Names{"b.bvh", "c.bvh"}));
  EXPECT_EQ(names(library.list_takes({.performer = "pavlov"}).value()), (Names{"b.bvh"}));
  EXPECT_EQ(names(library.list_takes({.performer = "nijinsky"}).value()), (Names{"c.bvh"}));
  EXPECT_EQ(names(library.list_takes({.performer = "a%"}).value()), Names{});  // no LIKE wildcards
  EXPECT_EQ(names(library.list_takes({.performer = "Nobody"}).value()), Names{});
}

TEST(Library, ReadOnlyReadsButNeverWrites) {
  const auto path = temp_library_path();
  {
    Library library = create_library(path);
    ASSERT_TRUE(library.import_take(test::sample_metadata(), "a.bvh", "a", test::synthetic_motion(5, 2)));
  }
  auto library = Library::open(path, OpenMode::ReadOnly);
  ASSERT_TRUE(library) << library.error().message;
  const std::string before = library->dump().value();
  EXPECT_EQ(library->list_takes().value().size(), 1u);
  EXPECT_TRUE(library->check().value().empty());
  auto imported = library->import_take({}, "b.bvh", "b", test::synthetic_motion(5, 2, 9));
  ASSERT_FALSE(imported);
  EXPECT_NE(imported.error().message.find("read-only"), std::string::npos) << imported.error().message;
  EXPECT_FALSE(library->add_clip(1, {.begin_frame = 0, .end_frame = 2}));
  EXPECT_EQ(library->dump().value(), before);
}

// A read-only open, closed, leaves no -wal or -shm beside a file the user may write (a SQLITE_OPEN_READONLY
// connection cannot checkpoint, and left both after every reading command), and still writes nothing.
TEST(Library, ReadOnlyLeavesNoWalOrShmWhenClosed) {
  const auto path = temp_library_path();
  {
    Library library = create_library(path);
    ASSERT_TRUE(library.import_take(test::sample_metadata(), "a.bvh", "a", test::synthetic_motion(5, 2)));
  }
  const auto leftovers = [&] {
    return std::filesystem::exists(path.string() + "-wal") || std::filesystem::exists(path.string() + "-shm");
  };
  ASSERT_FALSE(leftovers());
  const std::string bytes = test::read_bytes(path);
  {
    auto library = Library::open(path, OpenMode::ReadOnly);
    ASSERT_TRUE(library) << library.error().message;
    EXPECT_EQ(library->list_takes().value().size(), 1u);
    EXPECT_TRUE(library->check().value().empty());
    EXPECT_FALSE(library->add_clip(1, {.begin_frame = 0, .end_frame = 2}));
  }
  EXPECT_FALSE(leftovers());
  EXPECT_TRUE(test::read_bytes(path) == bytes);
}

TEST(Library, TwoConnectionsSeeEachOthersCommits) {
  const auto path = temp_library_path();
  Library writer = create_library(path);
  auto reader = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(reader);
  ASSERT_TRUE(writer.import_take({}, "a.bvh", "a", test::synthetic_motion(5, 2)));
  EXPECT_EQ(reader->list_takes().value().size(), 1u);
  EXPECT_EQ(reader->generation().value(), 1);
}

TEST(Library, MovedFromLibraryKeepsWorkingInItsNewHome) {
  Library library = create_library(temp_library_path());
  Library moved = std::move(library);
  EXPECT_TRUE(moved.import_take({}, "a.bvh", "a", test::synthetic_motion(5, 2)));
  EXPECT_EQ(moved.generation().value(), 1);
}

}  // namespace
}  // namespace mw

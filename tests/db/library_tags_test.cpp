// Tags and notes of takes and clips (issue 12): a take's own tags set at import and searchable, ranked above the
// dance that inherits the word; a clip's label, notes and tags edited in one transaction; version 5 makes take
// tags of a version-4 file searchable.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "db/impl/migrations.h"
#include "db/library.h"
#include "db_test_support.h"

namespace mw {
namespace {

TEST(TakeTags, ImportSetsTheTakesOwnTagsOnceEachAndSearchFindsThem) {
  Library library = test::create_library(test::temp_library_path());
  TakeMetadata metadata;
  metadata.dance.title = "Bean Setting";
  metadata.dance.tags = {"morris"};
  metadata.tags = {" rehearsal ", "Rehearsal", "second cast"};
  const int64_t tagged = library.import_take(metadata, "a.bvh", "a", test::synthetic_motion(5, 2, 1)).value().take_id;
  TakeMetadata plain;
  plain.dance.title = "Bean Setting";
  const int64_t other = library.import_take(plain, "b.bvh", "b", test::synthetic_motion(5, 2, 2)).value().take_id;

  EXPECT_EQ(library.get_take(tagged).value().tags, (std::vector<std::string>{"rehearsal", "second cast"}));
  EXPECT_TRUE(library.get_take(other).value().tags.empty());
  EXPECT_TRUE(library.get_dance(library.get_take(tagged).value().dance_id.value()).value().info.tags ==
              std::vector<std::string>{"morris"});
  // Only the take carries "rehearsal"; the dance's tag is inherited by both takes, after the dance.
  EXPECT_EQ(test::search_order(library, "rehearsal"), (std::vector<std::string>{"take " + std::to_string(tagged)}));
  const std::vector<std::string> morris = test::search_order(library, "morris");
  ASSERT_EQ(morris.size(), 3u);
  EXPECT_EQ(morris[0].rfind("dance ", 0), 0u);
  EXPECT_TRUE(library.check().value().empty());

  TakeMetadata empty_tag;
  empty_tag.tags = {"  "};
  auto refused = library.import_take(empty_tag, "c.bvh", "c", test::synthetic_motion(5, 2, 3));
  ASSERT_FALSE(refused);
  EXPECT_TRUE(refused.error().message.ends_with("importing c.bvh: tags[0]: empty")) << refused.error().message;
}

TEST(TakeTags, ATakeTagRanksTheTakeAboveTheDanceThatCarriesTheSameWord) {
  Library library = test::create_library(test::temp_library_path());
  TakeMetadata first;
  first.dance.title = "Winter study";
  first.dance.tags = {"solo"};
  const int64_t plain = library.import_take(first, "a.bvh", "a", test::synthetic_motion(5, 2, 1)).value().take_id;
  TakeMetadata second = first;
  second.tags = {"solo"};
  const int64_t tagged = library.import_take(second, "b.bvh", "b", test::synthetic_motion(5, 2, 2)).value().take_id;
  const int64_t dance = library.get_take(plain).value().dance_id.value();
  EXPECT_EQ(test::search_order(library, "solo"),
            (std::vector<std::string>{"take " + std::to_string(tagged), "dance " + std::to_string(dance),
                                      "take " + std::to_string(plain)}));
}

class ClipEditing : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(test::create_library(test::temp_library_path()));
    take_ = library_->import_take({}, "a.bvh", "a", test::synthetic_motion(20, 2, 1)).value().take_id;
    ClipSpec spec;
    spec.begin_frame = 2;
    spec.end_frame = 12;
    spec.label = "walk";
    clip_ = library_->add_clip(take_, spec).value();
  }
  std::optional<Library> library_;
  int64_t take_ = 0, clip_ = 0;
};

TEST_F(ClipEditing, ChangesLabelNotesAndTagsButNeverTheFrames) {
  const int64_t generation = library_->generation().value();
  ClipEdit edit;
  edit.label = " turn left ";
  edit.notes = "checked against the score";
  edit.add_tags = {"turn", "TURN", "checked"};
  auto changes = library_->edit_clip(clip_, edit);
  ASSERT_TRUE(changes) << changes.error().message;
  EXPECT_EQ(*changes, (std::vector<std::string>{"label: \"walk\" -> \"turn left\"",
                                                "notes: \"\" -> \"checked against the score\"", "tag added: turn",
                                                "tag added: checked"}));
  const ClipRecord clip = library_->get_clip(clip_).value();
  EXPECT_EQ(clip.label, "turn left");
  EXPECT_EQ(clip.notes, "checked against the score");
  EXPECT_EQ(clip.tags, (std::vector<std::string>{"turn", "checked"}));
  EXPECT_EQ(clip.begin_frame, 2);
  EXPECT_EQ(clip.end_frame, 12);
  // The pose index has nothing to rebuild: the clip's frames did not change.
  EXPECT_EQ(library_->generation().value(), generation);
  EXPECT_EQ(library_->list_clips().value().front().tags, clip.tags);
  // The same edit again changes nothing.
  EXPECT_TRUE(library_->edit_clip(clip_, edit).value().empty());
  EXPECT_TRUE(library_->check().value().empty());
}

TEST_F(ClipEditing, ABadEditChangesNothing) {
  const std::string before = library_->dump().value();
  ClipEdit bad;
  bad.label = "run";
  bad.remove_tags = {"absent"};
  auto refused = library_->edit_clip(clip_, bad);
  ASSERT_FALSE(refused);
  EXPECT_TRUE(refused.error().message.ends_with(": clip " + std::to_string(clip_) + " has no tag \"absent\""))
      << refused.error().message;
  ClipEdit label;
  label.label = "run";
  auto missing = library_->edit_clip(clip_ + 100, label);
  ASSERT_FALSE(missing);
  EXPECT_TRUE(missing.error().message.ends_with(": no clip with id " + std::to_string(clip_ + 100)))
      << missing.error().message;
  ClipEdit invalid;
  invalid.notes = std::string("bad \xff utf-8");
  EXPECT_FALSE(library_->edit_clip(clip_, invalid));
  EXPECT_EQ(library_->dump().value(), before);
}

// A version-4 file whose take has a tag (version 4 kept take tags out of the search index): opened, it becomes
// version 5 and the tag is found.
TEST(MigrationV5, MakesTheTagsOfAVersionFourFileSearchable) {
  const auto path = test::temp_library_path();
  std::filesystem::copy_file(std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite", path);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.string().c_str(), &db), SQLITE_OK);
  const Status status = impl::run_migrations(db, impl::migrations().first(4));
  sqlite3_close(db);
  ASSERT_TRUE(status) << status.error().message;
  test::raw_exec(path, "INSERT INTO take_tag (take_id, tag) VALUES (1, 'fixturetag');");
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->schema_version(), kLibrarySchemaVersion);  // 5, then on
  EXPECT_EQ(test::search_order(*library, "fixturetag"), (std::vector<std::string>{"take 1"}));
  EXPECT_TRUE(library->check().value().empty());
}

}  // namespace
}  // namespace mw

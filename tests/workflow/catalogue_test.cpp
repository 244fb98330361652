// The catalogue as the listing commands show it: clips with their takes' frame rates (filtered by clip and take
// fields), dances by genre and title, and stored compositions with what their recipes join.
#include "workflow/catalogue.h"

#include <gtest/gtest.h>

#include "compose/recipe.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

// Imports data/`relative` with catalogue fields, as `motionwave import --dance ... --performer ...` does.
int64_t import_catalogued(Library& library, const std::string& relative, const CatalogueFields& fields,
                          const std::vector<std::string>& performers) {
  ImportItem item;
  item.path = mw::testing::data_path(relative);
  item.fields = fields;
  item.performers = performers;
  auto imported = import_file(library, item, {});
  EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
  return imported.ok() ? imported->take_id : 0;
}

std::vector<int64_t> clip_ids(const std::vector<ClipListing>& listings) {
  std::vector<int64_t> ids;
  for (const ClipListing& listing : listings) ids.push_back(listing.clip.id);
  return ids;
}

std::vector<std::string> dance_titles(const std::vector<DanceRecord>& dances) {
  std::vector<std::string> titles;
  for (const DanceRecord& dance : dances) titles.push_back(dance.info.title);
  return titles;
}

// Swan Lake (ballet): 005_02 (Anna) and 005_11 (Anna); Hopak (folk): 005_06 (Bohdan); 131_03 (120 fps) of no
// dance. Clips: two of 005_02 (added later frames first), one of 005_06, one of 131_03.
class CatalogueTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("catalogue_suite");
    if (!library_) return;
    swan_ =
        import_catalogued(*library_, "bvh/cmu05/005_02.bvh", {{"dance", "Swan Lake"}, {"genre", "ballet"}}, {"Anna"});
    swan_short_ = import_catalogued(*library_, "bvh/cmu05/005_11.bvh", {{"dance", "Swan Lake"}}, {"Anna"});
    hopak_ = import_catalogued(*library_, "bvh/cmu05/005_06.bvh", {{"dance", "Hopak"}, {"genre", "folk"}}, {"Bohdan"});
    hop_ = import_catalogued(*library_, "bvh/cmu131/131_03.bvh", {}, {});
    swan_turn_ = add(swan_, 100, 300, "turn");
    swan_prep_ = add(swan_, 0, 100, "prep");
    hopak_turn_ = add(hopak_, 50, 150, "turn");
    hop_clip_ = add(hop_, 0, 240, "hop");
  }
  static void TearDownTestSuite() { mw::testing::close_suite_library(library_, "catalogue_suite"); }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(swan_, 0);
    ASSERT_GT(swan_short_, 0);
    ASSERT_GT(hopak_, 0);
    ASSERT_GT(hop_, 0);
    ASSERT_GT(hop_clip_, 0);
  }
  static int64_t add(int64_t take, int begin, int end, const std::string& label) {
    ClipSpec spec;
    spec.begin_frame = begin;
    spec.end_frame = end;
    spec.label = label;
    auto id = library_->add_clip(take, spec);
    EXPECT_TRUE(id.ok()) << (id.ok() ? "" : id.error().message);
    return id.ok() ? *id : 0;
  }
  static std::vector<int64_t> listed(const ClipFilter& clips, const TakeFilter& takes) {
    auto found = list_clips_of_takes(*library_, clips, takes);
    EXPECT_TRUE(found.ok()) << (found.ok() ? "" : found.error().message);
    return found.ok() ? clip_ids(*found) : std::vector<int64_t>{};
  }

  static std::unique_ptr<Library> library_;
  static int64_t swan_, swan_short_, hopak_, hop_;
  static int64_t swan_turn_, swan_prep_, hopak_turn_, hop_clip_;
};

std::unique_ptr<Library> CatalogueTest::library_;
int64_t CatalogueTest::swan_ = 0;
int64_t CatalogueTest::swan_short_ = 0;
int64_t CatalogueTest::hopak_ = 0;
int64_t CatalogueTest::hop_ = 0;
int64_t CatalogueTest::swan_turn_ = 0;
int64_t CatalogueTest::swan_prep_ = 0;
int64_t CatalogueTest::hopak_turn_ = 0;
int64_t CatalogueTest::hop_clip_ = 0;

TEST_F(CatalogueTest, ListsEveryClipByTakeAndBeginFrameWithItsTakesFrameRate) {
  auto all = list_clips_of_takes(*library_, {}, {});
  ASSERT_TRUE(all.ok()) << all.error().message;
  // By take, then begin frame: the prep clip (0-100) before the turn (100-300) though it was added after it.
  EXPECT_EQ(clip_ids(*all), (std::vector<int64_t>{swan_prep_, swan_turn_, hopak_turn_, hop_clip_}));
  ASSERT_EQ(all->size(), 4u);
  EXPECT_EQ((*all)[0].clip.take_id, swan_);
  EXPECT_EQ((*all)[0].clip.label, "prep");
  EXPECT_EQ((*all)[1].clip.begin_frame, 100);
  EXPECT_EQ((*all)[1].clip.end_frame, 300);
  EXPECT_DOUBLE_EQ((*all)[0].frame_rate, 60.0);
  EXPECT_DOUBLE_EQ((*all)[2].frame_rate, 60.0);
  EXPECT_DOUBLE_EQ((*all)[3].frame_rate, 120.0);  // 131_03 is captured at 120 fps
}

TEST_F(CatalogueTest, TakeFieldsChooseWhoseClipsAreListed) {
  EXPECT_EQ(listed({}, {.genre = "ballet"}), (std::vector<int64_t>{swan_prep_, swan_turn_}));
  EXPECT_EQ(listed({}, {.dance = "Hopak"}), (std::vector<int64_t>{hopak_turn_}));
  EXPECT_EQ(listed({}, {.performer = "Bohdan"}), (std::vector<int64_t>{hopak_turn_}));
  EXPECT_EQ(listed({}, {.performer = "Anna"}), (std::vector<int64_t>{swan_prep_, swan_turn_}));
  // Clip and take filters together: a "turn" of a ballet take is only the Swan Lake turn.
  EXPECT_EQ(listed({.label = "turn"}, {.genre = "ballet"}), (std::vector<int64_t>{swan_turn_}));
  EXPECT_EQ(listed({.label = "turn"}, {}), (std::vector<int64_t>{swan_turn_, hopak_turn_}));
  EXPECT_EQ(listed({.take_id = hop_}, {}), (std::vector<int64_t>{hop_clip_}));
}

TEST_F(CatalogueTest, FiltersThatMatchNothingListNothingWithoutFailing) {
  EXPECT_TRUE(listed({}, {.genre = "jazz"}).empty());
  EXPECT_TRUE(listed({.take_id = hop_}, {.genre = "ballet"}).empty());  // 131_03 is of no dance
  EXPECT_TRUE(listed({.take_id = 999}, {}).empty());
  EXPECT_TRUE(listed({.take_id = swan_short_}, {}).empty());  // a take without clips
  EXPECT_TRUE(listed({.label = "no such label"}, {}).empty());
}

TEST_F(CatalogueTest, ListsDancesByTitleAndFiltersThemByGenreAndTitle) {
  auto all = list_dances_matching(*library_, "", "");
  ASSERT_TRUE(all.ok()) << all.error().message;
  EXPECT_EQ(dance_titles(*all), (std::vector<std::string>{"Hopak", "Swan Lake"}));
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].info.genre, "folk");
  EXPECT_EQ((*all)[0].take_count, 1);
  EXPECT_EQ((*all)[1].take_count, 2);

  auto ballet = list_dances_matching(*library_, "ballet", "");
  ASSERT_TRUE(ballet.ok());
  EXPECT_EQ(dance_titles(*ballet), (std::vector<std::string>{"Swan Lake"}));
  auto hopak = list_dances_matching(*library_, "", "Hopak");
  ASSERT_TRUE(hopak.ok());
  EXPECT_EQ(dance_titles(*hopak), (std::vector<std::string>{"Hopak"}));
  // Both must match.
  auto neither = list_dances_matching(*library_, "ballet", "Hopak");
  ASSERT_TRUE(neither.ok());
  EXPECT_TRUE(neither->empty());
  auto jazz = list_dances_matching(*library_, "jazz", "");
  ASSERT_TRUE(jazz.ok());
  EXPECT_TRUE(jazz->empty());
}

// list_dances_matching compares genre and title as the catalogue's own filter (TakeFilter, which `list takes` and
// `list clips` use for the same --genre and --dance options) does: ASCII case aside. It compared them exactly, so
// `list clips --genre BALLET` listed the ballet's clips and `list dances --genre BALLET` no dance (found by this
// suite).
TEST_F(CatalogueTest, DancesMatchGenreAndTitleAsTheTakeFilterDoes) {
  EXPECT_EQ(listed({}, {.genre = "BALLET"}), (std::vector<int64_t>{swan_prep_, swan_turn_}));     // holds today
  EXPECT_EQ(listed({}, {.dance = "swan lake"}), (std::vector<int64_t>{swan_prep_, swan_turn_}));  // holds today
  auto by_genre = list_dances_matching(*library_, "BALLET", "");
  ASSERT_TRUE(by_genre.ok());
  EXPECT_EQ(dance_titles(*by_genre), (std::vector<std::string>{"Swan Lake"}));
  auto by_title = list_dances_matching(*library_, "", "swan lake");
  ASSERT_TRUE(by_title.ok());
  EXPECT_EQ(dance_titles(*by_title), (std::vector<std::string>{"Swan Lake"}));
}

// The only test that writes compositions: an empty list first, then a readable recipe and one that is JSON but
// no recipe, which is reported in its summary without failing the listing.
TEST_F(CatalogueTest, SummarisesCompositionsAndReportsAnUnreadableRecipe) {
  auto none = list_composition_summaries(*library_);
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_TRUE(none->empty());

  Recipe recipe;
  recipe.title = "Adagio";
  for (const std::string& ref : {"clip:" + std::to_string(swan_prep_), "take:" + std::to_string(hopak_) + ":0-120"}) {
    RecipeStep step;
    step.ref = ref;
    recipe.steps.push_back(step);
  }
  const int64_t good = library_->save_composition("phrase", write_recipe(recipe)).value();
  const int64_t bad = library_->save_composition("broken", R"({"format": "other"})").value();

  auto summaries = list_composition_summaries(*library_);
  ASSERT_TRUE(summaries.ok()) << summaries.error().message;
  ASSERT_EQ(summaries->size(), 2u);
  const CompositionSummary& first = (*summaries)[0];
  EXPECT_EQ(first.record.id, good);
  EXPECT_EQ(first.record.name, "phrase");
  EXPECT_EQ(first.title, "Adagio");
  EXPECT_EQ(first.refs, (std::vector<std::string>{recipe.steps[0].ref, recipe.steps[1].ref}));
  EXPECT_TRUE(first.problem.empty()) << first.problem;
  const CompositionSummary& second = (*summaries)[1];
  EXPECT_EQ(second.record.id, bad);
  EXPECT_EQ(second.record.name, "broken");
  EXPECT_TRUE(second.title.empty());
  EXPECT_TRUE(second.refs.empty());
  EXPECT_EQ(second.problem.rfind("composition " + std::to_string(bad) + ": format: must be \"motionwave-recipe\"", 0),
            0u)
      << second.problem;

  auto found = find_composition_summary(*library_, good);
  ASSERT_TRUE(found.ok()) << found.error().message;
  EXPECT_EQ(found->record.recipe_json, write_recipe(recipe));
  EXPECT_EQ(found->refs, first.refs);
  auto found_bad = find_composition_summary(*library_, bad);
  ASSERT_TRUE(found_bad.ok());  // found; only its recipe is unreadable
  EXPECT_EQ(found_bad->problem, second.problem);

  auto missing = find_composition_summary(*library_, 999);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(missing.error().message, library_->path().string() + ": no composition with id 999");
}

}  // namespace
}  // namespace mw::workflow

// Recipes: the JSON reads back to what was written, errors name the field, pinned recipes reproduce a composition.
#include "compose/recipe.h"

#include <gtest/gtest.h>

#include "compose_test_support.h"

namespace mw {
namespace {

using mw::testing::cut_or_die;
using mw::testing::load_sample;

constexpr const char* kRecipe = R"({
  "format": "motionwave-recipe",
  "version": 1,
  "title": "Phrase",
  "clips": [
    {"ref": "clip:3"},
    {"ref": "take:1:0-240", "join": {"policy": "back", "frames": 12, "join": "best", "search_window_s": 0.5}},
    {"ref": "walk.bvh", "score": "walk.json", "join": {"policy": "front", "join": "fixed", "a_frame": 300,
     "b_frame": 4, "root_motion": "carry"}}
  ]
})";

TEST(Recipe, ReadsClipsAndPerJoinSettings) {
  auto recipe = read_recipe(kRecipe, "phrase.json");
  ASSERT_TRUE(recipe.ok()) << recipe.error().message;
  EXPECT_EQ(recipe->title, "Phrase");
  ASSERT_EQ(recipe->steps.size(), 3u);
  EXPECT_EQ(recipe->steps[1].ref, "take:1:0-240");
  EXPECT_EQ(recipe->steps[1].join.policy, InterpolationPolicy::BackFrameMix);
  EXPECT_EQ(recipe->steps[1].join.transition_frames, 12);
  EXPECT_EQ(recipe->steps[1].join.search_window_s, 0.5);
  EXPECT_EQ(recipe->steps[2].score, "walk.json");
  EXPECT_EQ(recipe->steps[2].join.join, JoinMode::Fixed);
  EXPECT_EQ(recipe->steps[2].join.fixed_join, (JoinFrames{300, 4}));
  EXPECT_EQ(recipe->steps[2].join.root_motion, RootMotion::Carry);
  EXPECT_EQ(recipe->steps[2].join.transition_frames, -1);  // default: a quarter of a second
}

TEST(Recipe, VersionOneReplaysAsItWasMade) {
  // Recipes saved before the blends existed keep the paper's linear blend, free feet and the held root, so a
  // stored composition re-composes as it did; version 2 takes the new defaults.
  auto old = read_recipe(kRecipe, "phrase.json");
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->steps[1].join.blend, TransitionBlend::Linear);
  EXPECT_EQ(old->steps[1].join.feet, FeetPolicy::Free);
  EXPECT_EQ(old->steps[1].join.root_motion, RootMotion::Hold);
  EXPECT_EQ(old->steps[2].join.root_motion, RootMotion::Carry);  // what the file says still wins
  std::string current = kRecipe;
  current.replace(current.find("\"version\": 1"), 12, "\"version\": 2");
  auto now = read_recipe(current, "phrase.json");
  ASSERT_TRUE(now.ok()) << now.error().message;
  EXPECT_EQ(now->steps[1].join.blend, JoinSettings{}.blend);
  EXPECT_EQ(now->steps[1].join.feet, JoinSettings{}.feet);
  EXPECT_FALSE(read_recipe(R"({"format": "motionwave-recipe", "version": 3, "clips": [{"ref": "a"}]})", "r.json").ok());
}

TEST(Recipe, WritesWhatItReads) {
  auto recipe = read_recipe(kRecipe, "phrase.json");
  ASSERT_TRUE(recipe.ok());
  const std::string text = write_recipe(*recipe);
  auto again = read_recipe(text, "again.json");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(write_recipe(*again), text);
}

TEST(Recipe, ErrorsNameTheFileAndTheField) {
  auto expect_error = [](const std::string& text, const std::string& message) {
    auto recipe = read_recipe(text, "r.json");
    ASSERT_FALSE(recipe.ok()) << text;
    EXPECT_NE(recipe.error().message.find(message), std::string::npos) << recipe.error().message;
  };
  const std::string head = R"({"format": "motionwave-recipe", "version": 1, )";
  expect_error("[1, 2]", "r.json: a recipe is a JSON object");
  expect_error("{", "r.json: not JSON");
  expect_error(R"({"format": 3, "version": 1, "clips": [{"ref": "a"}]})", "r.json: format");
  expect_error(R"({"format": "motionwave-recipe", "version": 3, "clips": [{"ref": "a"}]})", "r.json: version");
  expect_error(head + R"("clips": []})", "clips: must be a non-empty array");
  expect_error(head + R"("clips": [{"ref": "a"}, {"ref": "b", "join": {"policy": "mix"}}]})",
               "clips[1].join.policy: unknown policy 'mix'");
  expect_error(head + R"("clips": [{"ref": "a"}, {"ref": "b", "join": {"frames": -3}}]})", "clips[1].join.frames");
  expect_error(head + R"("clips": [{"ref": "a"}, {"ref": "b", "join": {"join": "fixed"}}]})",
               "a fixed join needs a_frame and b_frame");
  expect_error(head + R"("clips": [{"ref": "a", "join": {}}]})", "clips[0].join: the first clip joins nothing");
  expect_error(head + R"("clips": [{"ref": "a"}, {"reff": "b"}]})", "clips[1].reff: unknown field");
  expect_error(head + R"("clips": [{"ref": "a"}, {"score": "b"}]})", "clips[1].ref: is missing");
}

TEST(Recipe, APinnedRecipeReproducesTheCompositionExactly) {
  const ParsedMotion take = load_sample("bvh/cmu05/005_02.bvh");
  const std::vector<SourceClip> clips = {{"a", take.skeleton, cut_or_die(take.motion, 0, 200), std::nullopt},
                                         {"b", take.skeleton, cut_or_die(take.motion, 250, 400), std::nullopt},
                                         {"c", take.skeleton, cut_or_die(take.motion, 100, 300), std::nullopt}};
  Recipe recipe;
  recipe.steps = {{"a", "", {}}, {"b", "", {}}, {"c", "", {}}};
  recipe.steps[2].join.policy = InterpolationPolicy::FrontFrameMix;
  std::vector<JoinSettings> joins = {recipe.steps[1].join, recipe.steps[2].join};
  auto first = compose_sequence(clips, joins);
  ASSERT_TRUE(first.ok()) << first.error().message;
  ASSERT_EQ(first->joins.size(), 2u);

  auto pinned = read_recipe(write_recipe(pin_recipe(recipe, *first)), "pinned.json");
  ASSERT_TRUE(pinned.ok()) << pinned.error().message;
  joins = {pinned->steps[1].join, pinned->steps[2].join};
  EXPECT_EQ(joins[0].join, JoinMode::Fixed);
  auto again = compose_sequence(clips, joins);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->motion.root_positions, first->motion.root_positions);
  EXPECT_EQ(again->motion.local_rotations, first->motion.local_rotations);
  EXPECT_EQ(*again->score, *first->score);
}

}  // namespace
}  // namespace mw

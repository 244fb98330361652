// Recipes: the JSON reads back to what was written, errors name the field, pinned recipes reproduce a composition.
#include "compose/recipe.h"

#include <nlohmann/json.hpp>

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

namespace mw {
namespace {

// Each enum's names read back to their values through its one table; an unknown name lists the accepted ones.
template <class E>
void expect_names_round_trip(const std::vector<std::string>& names, Result<E> (*parse)(std::string_view),
                             std::string_view (*name_of)(E)) {
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    auto value = parse(name);
    ASSERT_TRUE(value.ok()) << name;
    EXPECT_EQ(name_of(*value), name);
  }
  auto unknown = parse("nonesuch");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().kind, ErrorKind::Invalid);
  for (const std::string& name : names) EXPECT_NE(unknown.error().message.find(name), std::string::npos) << name;
}

TEST(JoinSettingsNames, EveryEnumHasOneTable) {
  expect_names_round_trip(policy_names(), parse_policy, policy_name);
  expect_names_round_trip(join_mode_names(), parse_join_mode, join_mode_name);
  expect_names_round_trip(blend_names(), parse_blend, blend_name);
  expect_names_round_trip(feet_policy_names(), parse_feet_policy, feet_policy_name);
  expect_names_round_trip(root_motion_names(), parse_root_motion, root_motion_name);
  EXPECT_EQ(parse_policy("mix").error().message, "unknown policy 'mix' (expected add, front or back)");
}

TEST(JoinSettingsNames, OneFrameLimitForEveryReader) {
  JoinSettings settings;
  EXPECT_TRUE(check_join_settings(settings).ok());
  settings.transition_frames = kMaxTransitionFrames;
  EXPECT_TRUE(check_join_settings(settings).ok());
  settings.transition_frames = kMaxTransitionFrames + 1;
  EXPECT_FALSE(check_join_settings(settings).ok());
  settings.transition_frames = 10;
  settings.search_window_s = 0;
  EXPECT_FALSE(check_join_settings(settings).ok());
  // A recipe's join reads the same limit, and the same names, as the command and the viewer.
  const nlohmann::ordered_json over = {{"frames", kMaxTransitionFrames + 1}};
  auto read = read_join_settings(over, "");
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message, "frames: must be a whole number of frames 0-10000");
  // Numbers past int are refused, not wrapped (4294967297 read with get<int>() was 1), and so are frame numbers.
  for (const auto& [key, value] : {std::pair<std::string, nlohmann::ordered_json>{"frames", 4294967297LL},
                                   {"frames", 18446744073709551615ULL},
                                   {"a_frame", 4294967297LL},
                                   {"b_frame", -1}}) {
    auto wrapped = read_join_settings(nlohmann::ordered_json{{key, value}}, "");
    ASSERT_FALSE(wrapped.ok()) << key << " " << value.dump();
    EXPECT_EQ(wrapped.error().kind, ErrorKind::Invalid) << key;
    EXPECT_EQ(wrapped.error().message.rfind(key + ": must be ", 0), 0u) << wrapped.error().message;
  }
  const nlohmann::ordered_json request = {{"a", "clip:1"}, {"policy", "back"}, {"blend", "linear"}, {"frames", 12}};
  const std::string_view mine[] = {"a"};
  auto joined = read_join_settings(request, "", kRecipeVersion, mine);
  ASSERT_TRUE(joined.ok()) << joined.error().message;
  EXPECT_EQ(joined->policy, InterpolationPolicy::BackFrameMix);
  EXPECT_EQ(joined->blend, TransitionBlend::Linear);
  EXPECT_EQ(joined->transition_frames, 12);
  EXPECT_EQ(joined->feet, JoinSettings{}.feet);
  EXPECT_FALSE(read_join_settings(request, "").ok());  // "a" is nobody's field then
}

}  // namespace
}  // namespace mw

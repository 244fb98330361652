// Composition recipes: a sequence of clips with per-join settings, as JSON (docs/composition.md). A recipe whose
// joins are all `fixed` reproduces its composition exactly; pin_recipe makes one from a composition.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "compose/composition.h"
#include "motion/result.h"

namespace mw {

inline constexpr std::string_view kRecipeFormat = "motionwave-recipe";
// Version 2 added blend and feet; a version 1 recipe replays with linear, free, hold.
inline constexpr int kRecipeVersion = 2;

struct RecipeStep {
  std::string ref;    // "clip:3", "take:1", "take:1:0-300" or a file path (resolved by the caller)
  std::string score;  // optional score file for a file reference ("" for none)
  JoinSettings join;  // how this clip joins the one before (ignored for the first)
};

struct Recipe {
  std::string title;
  std::vector<RecipeStep> steps;
};

// Parses and checks. Errors name the file and the field: "r.json: clips[2].join.policy: unknown policy 'mix'".
Result<Recipe> read_recipe(std::string_view text, std::string_view file_name);

// Pretty-printed JSON that read_recipe reads back to the same recipe.
std::string write_recipe(const Recipe& recipe);

// The recipe with every join fixed at the frames the composition used (and its transition frames resolved).
Recipe pin_recipe(const Recipe& recipe, const Composition& composition);

}  // namespace mw

// Composition recipes: a sequence of clips with per-join settings, as JSON (docs/composition.md). A recipe whose
// joins are all `fixed` reproduces its composition exactly; pin_recipe makes one from a composition.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <span>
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

// A join's settings from the fields of a JSON object, as a recipe's "join" holds them and the viewer's POST
// /api/compose sends them: policy, frames, join, search_window_s, root_motion, blend, feet, a_frame, b_frame (the
// names the command's options also have; docs/composition.md), each absent one JoinSettings' default (version 1:
// the blends' defaults of then). Fields in `other_fields` are the caller's and skipped; any other field is an
// error. Errors are Invalid and read "PREFIX.FIELD: what" ("FIELD: what" with no prefix), and the result passed
// check_join_settings.
Result<JoinSettings> read_join_settings(const nlohmann::ordered_json& node, std::string_view prefix,
                                        int version = kRecipeVersion,
                                        std::span<const std::string_view> other_fields = {});

// Parses and checks. Errors name the file and the field: "r.json: clips[2].join.policy: unknown policy 'mix'".
Result<Recipe> read_recipe(std::string_view text, std::string_view file_name);

// Pretty-printed JSON that read_recipe reads back to the same recipe.
std::string write_recipe(const Recipe& recipe);

// The recipe with every join fixed at the frames the composition used (and its transition frames resolved).
Recipe pin_recipe(const Recipe& recipe, const Composition& composition);

}  // namespace mw

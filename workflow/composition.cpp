#include "workflow/composition.h"

#include "laban/score_file.h"
#include "workflow/motion_encoding.h"

namespace mw::workflow {

Recipe recipe_of_pair(std::string_view a, std::string_view b, const JoinSettings& settings) {
  Recipe recipe;
  recipe.steps.push_back({std::string(a), "", {}});
  recipe.steps.push_back({std::string(b), "", settings});
  return recipe;
}

std::string composition_title(const Recipe& recipe) {
  std::string sources;
  for (const RecipeStep& step : recipe.steps) sources += (sources.empty() ? "" : " + ") + step.ref;
  return "composition: " + (recipe.title.empty() ? sources : recipe.title + " (" + sources + ")");
}

Result<ComposedRecipe> compose_recipe(const Recipe& recipe, const LibraryAccess& library) {
  ComposedRecipe out;
  std::vector<JoinSettings> joins;
  for (size_t k = 0; k < recipe.steps.size(); ++k) {
    MW_ASSIGN_OR_RETURN(SourceClip clip, resolve_clip_source(recipe.steps[k].ref, library));
    if (!recipe.steps[k].score.empty()) {
      MW_ASSIGN_OR_RETURN(clip.score, read_score_file(recipe.steps[k].score));
    }
    out.clips.push_back(std::move(clip));
    if (k > 0) joins.push_back(recipe.steps[k].join);
  }
  MW_ASSIGN_OR_RETURN(out.retarget_note, retarget_mixed_rigs(out.clips));
  MW_ASSIGN_OR_RETURN(out.composition, compose_sequence(out.clips, joins));
  if (out.composition.score) out.composition.score->title = composition_title(recipe);
  return out;
}

std::vector<SeamQuality> measure_composition_seams(const ComposedRecipe& composed) {
  const Composition& composition = composed.composition;
  std::vector<SeamQuality> seams;
  for (size_t k = 0; k < composition.joins.size(); ++k) {
    // The motion so far is the prefix of the output.
    seams.push_back(measure_seam_quality(composition.skeleton, composition.motion, composition.joins[k].layout,
                                         composed.clips[k].motion, composed.clips[k + 1].motion));
  }
  return seams;
}

Result<int64_t> save_composed_recipe(Library& library, std::string_view name, const Recipe& recipe,
                                     const Composition& composition) {
  for (const RecipeStep& step : recipe.steps) {
    if (!is_library_ref(step.ref)) {
      return Error{"'" + step.ref + "' is a file; only library references (clip:ID, take:ID) can be stored"};
    }
  }
  Recipe pinned = pin_recipe(recipe, composition);
  if (pinned.title.empty()) pinned.title = std::string(name);
  return library.save_composition(name, write_recipe(pinned));
}

Result<StoredRecipe> load_composition_recipe(const Library& library, int64_t composition_id) {
  MW_ASSIGN_OR_RETURN(const CompositionRecord composition, library.get_composition(composition_id));
  StoredRecipe stored;
  stored.label = "composition " + std::to_string(composition_id) + " (" + composition.name + ")";
  MW_ASSIGN_OR_RETURN(stored.recipe, read_recipe(composition.recipe_json, stored.label));
  return stored;
}

Result<ComposedRecipe> replay_composition(const Library& library, const StoredRecipe& stored) {
  return compose_recipe(stored.recipe, [&library]() -> const Library* { return &library; });
}

}  // namespace mw::workflow

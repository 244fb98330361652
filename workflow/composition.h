// Composing clips of the library (or files) from a recipe, saving a recipe with its joins pinned, and replaying a
// stored composition: what `motionwave compose` and `motionwave export composition` do, for any caller.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "compose/composition.h"
#include "compose/recipe.h"
#include "compose/seam_quality.h"
#include "db/library.h"
#include "motion/result.h"
#include "workflow/clip_source.h"

namespace mw::workflow {

struct ComposedRecipe {
  std::vector<SourceClip> clips;  // the resolved sources, as joined (retargeted when of mixed rigs)
  Composition composition;
  std::string retarget_note;  // why and how the sources were retargeted; empty when they share a rig
};

// The recipe of two or more references in order, each joined to the one before with `settings` (what
// `compose REF REF REF ...` makes).
Recipe recipe_of_refs(const std::vector<std::string>& refs, const JoinSettings& settings);

// What a composed score is called: "composition: clip:3 + clip:7", or with the recipe's title
// "composition: phrase (clip:3 + clip:7)".
std::string composition_title(const Recipe& recipe);

// Resolves every step (a step's score file replaces the source's score), retargets sources of different rigs onto
// the standard skeleton, and composes them in order; the spliced score is titled composition_title(recipe).
Result<ComposedRecipe> compose_recipe(const Recipe& recipe, const LibraryAccess& library);

// The seam quality of every join, measured on the pair as it was joined (compose/seam_quality.h).
std::vector<SeamQuality> measure_composition_seams(const ComposedRecipe& composed);

// Stores the recipe with its joins pinned (compose/recipe.h) as composition `name`, and what each step reads pinned
// in the library (its take, frames, the hash of its skeleton and frames, the score it uses: pin_recipe_sources), so
// that replaying it makes the same motion or refuses. Every step must be a library reference (a file may change or
// vanish). Returns the composition's id.
Result<int64_t> save_composed_recipe(Library& library, std::string_view name, const Recipe& recipe,
                                     const Composition& composition);

// What each step of `recipe` reads from the library now, as a composition pins it (db/records.h).
Result<std::vector<CompositionSource>> pin_recipe_sources(const Recipe& recipe, const Library& library);

struct StoredRecipe {
  Recipe recipe;
  std::string label;                    // "composition 4 (phrase)", for messages and as the motion's name
  std::vector<CompositionSource> pins;  // one per step; empty for a composition saved before schema 4
};

// A stored composition's recipe.
Result<StoredRecipe> load_composition_recipe(const Library& library, int64_t composition_id);

// Re-composes a stored composition from its pinned recipe. A pinned composition reads exactly the frames it pinned
// (whatever became of the clips it named) and refuses, naming the step, when its take is gone or those frames no
// longer hash to the pin; an unpinned one resolves its references as the library is now.
Result<ComposedRecipe> replay_composition(const Library& library, const StoredRecipe& stored);

}  // namespace mw::workflow

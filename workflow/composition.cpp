#include "workflow/composition.h"

#include "laban/native_json.h"
#include "laban/score_file.h"
#include "motion/motion_ops.h"
#include "workflow/library_item.h"
#include "workflow/motion_encoding.h"

namespace mw::workflow {
namespace {

// Retargets sources of different rigs onto the standard skeleton and joins them with the recipe's joins.
Result<ComposedRecipe> compose_sources(std::vector<SourceClip> clips, const Recipe& recipe) {
  ComposedRecipe out;
  out.clips = std::move(clips);
  std::vector<JoinSettings> joins;
  for (size_t k = 1; k < recipe.steps.size(); ++k) joins.push_back(recipe.steps[k].join);
  MW_ASSIGN_OR_RETURN(out.retarget_note, retarget_mixed_rigs(out.clips));
  MW_ASSIGN_OR_RETURN(out.composition, compose_sequence(out.clips, joins));
  if (out.composition.score) out.composition.score->title = composition_title(recipe);
  return out;
}

// The source a pin stands for, or why it cannot be read as it was.
Result<SourceClip> read_pinned_source(const Library& library, const CompositionSource& pin, const std::string& where) {
  auto item = find_take_range(library, pin.take_id, {pin.begin_frame, pin.end_frame});
  if (!item) {
    return Error{where + "take " + std::to_string(pin.take_id) + ", which it read, is no longer in the library"};
  }
  auto parsed = load_item_motion(library, *item);
  if (!parsed) return with_context(where, parsed.error());
  MW_ASSIGN_OR_RETURN(const std::string hash, motion_content_sha256(parsed->skeleton, parsed->motion));
  if (hash != pin.motion_sha256) {
    return Error{where + "frames " + std::to_string(pin.begin_frame) + "-" + std::to_string(pin.end_frame) +
                 " of take " + std::to_string(pin.take_id) + " changed since it was saved (their hash is " + hash +
                 ", the pin's " + pin.motion_sha256 + ")"};
  }
  SourceClip clip{pin.ref, std::move(parsed->skeleton), std::move(parsed->motion), std::nullopt};
  if (pin.score_json) {
    auto score = read_native_json(*pin.score_json, where + "pinned score");
    if (!score) return score.error();
    clip.score = std::move(*score);
  }
  return clip;
}

}  // namespace

Recipe recipe_of_refs(const std::vector<std::string>& refs, const JoinSettings& settings) {
  Recipe recipe;
  for (const std::string& ref : refs) recipe.steps.push_back({ref, "", settings});
  return recipe;
}

std::string composition_title(const Recipe& recipe) {
  std::string sources;
  for (const RecipeStep& step : recipe.steps) sources += (sources.empty() ? "" : " + ") + step.ref;
  return "composition: " + (recipe.title.empty() ? sources : recipe.title + " (" + sources + ")");
}

Result<ComposedRecipe> compose_recipe(const Recipe& recipe, const LibraryAccess& library) {
  std::vector<SourceClip> clips;
  for (const RecipeStep& step : recipe.steps) {
    MW_ASSIGN_OR_RETURN(SourceClip clip, resolve_clip_source(step.ref, library));
    if (!step.score.empty()) {
      MW_ASSIGN_OR_RETURN(clip.score, read_score_file(step.score));
    }
    clips.push_back(std::move(clip));
  }
  return compose_sources(std::move(clips), recipe);
}

Result<std::vector<CompositionSource>> pin_recipe_sources(const Recipe& recipe, const Library& library) {
  std::vector<CompositionSource> pins;
  for (size_t k = 0; k < recipe.steps.size(); ++k) {
    const RecipeStep& step = recipe.steps[k];
    MW_ASSIGN_OR_RETURN(const ClipRef ref, parse_clip_ref(step.ref));
    if (ref.kind == ClipRef::Kind::File) {
      return Error{"'" + step.ref + "' is a file; only library references are pinned"};
    }
    MW_ASSIGN_OR_RETURN(const LibraryItem item, find_referenced_item(library, ref));
    auto parsed = load_item_motion(library, item);
    if (!parsed) return with_context(step.ref + ": ", parsed.error());
    CompositionSource pin;
    pin.position = static_cast<int>(k);
    pin.ref = step.ref;
    pin.take_id = item.take_id;
    if (ref.kind == ClipRef::Kind::Clip) pin.clip_id = ref.id;
    pin.begin_frame = item.frames.begin;
    pin.end_frame = item.frames.end;
    MW_ASSIGN_OR_RETURN(pin.motion_sha256, motion_content_sha256(parsed->skeleton, parsed->motion));
    std::optional<Score> score;
    if (!step.score.empty()) {
      MW_ASSIGN_OR_RETURN(score, read_score_file(step.score));
    } else {
      MW_ASSIGN_OR_RETURN(score, find_item_score(library, item));
    }
    if (score) pin.score_json = write_native_json(*score);
    pins.push_back(std::move(pin));
  }
  return pins;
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
  MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> sources, pin_recipe_sources(recipe, library));
  Recipe pinned = pin_recipe(recipe, composition);
  if (pinned.title.empty()) pinned.title = std::string(name);
  return library.save_composition(name, write_recipe(pinned), sources);
}

Result<StoredRecipe> load_composition_recipe(const Library& library, int64_t composition_id) {
  MW_ASSIGN_OR_RETURN(const CompositionRecord composition, library.get_composition(composition_id));
  StoredRecipe stored;
  stored.label = "composition " + std::to_string(composition_id) + " (" + composition.name + ")";
  MW_ASSIGN_OR_RETURN(stored.recipe, read_recipe(composition.recipe_json, stored.label));
  MW_ASSIGN_OR_RETURN(stored.pins, library.composition_sources(composition_id));
  return stored;
}

Result<ComposedRecipe> replay_composition(const Library& library, const StoredRecipe& stored) {
  if (stored.pins.empty()) return compose_recipe(stored.recipe, [&library]() -> const Library* { return &library; });
  if (stored.pins.size() != stored.recipe.steps.size()) {
    return Error{stored.label + ": " + std::to_string(stored.pins.size()) + " pinned sources for " +
                 std::to_string(stored.recipe.steps.size()) + " steps"};
  }
  std::vector<SourceClip> clips;
  for (size_t k = 0; k < stored.pins.size(); ++k) {
    const std::string where = stored.label + ", step " + std::to_string(k + 1) + " (" + stored.pins[k].ref + "): ";
    MW_ASSIGN_OR_RETURN(SourceClip clip, read_pinned_source(library, stored.pins[k], where));
    clips.push_back(std::move(clip));
  }
  return compose_sources(std::move(clips), stored.recipe);
}

}  // namespace mw::workflow

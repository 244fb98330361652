#include "workflow/catalogue.h"

#include <map>

#include "compose/recipe.h"
#include "motion/text_scan.h"

namespace mw::workflow {
namespace {

CompositionSummary summarise(CompositionRecord record) {
  CompositionSummary summary;
  auto recipe = read_recipe(record.recipe_json, "composition " + std::to_string(record.id));
  if (recipe) {
    summary.title = recipe->title;
    for (const RecipeStep& step : recipe->steps) summary.refs.push_back(step.ref);
  } else {
    summary.problem = recipe.error().message;
  }
  summary.record = std::move(record);
  return summary;
}

}  // namespace

Result<std::vector<ClipListing>> list_clips_of_takes(const Library& library, const ClipFilter& clips,
                                                     const TakeFilter& takes) {
  MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> found, library.list_clips(clips));
  MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> of_takes, library.list_takes(takes));
  std::map<int64_t, double> frame_rate;
  for (const TakeRecord& take : of_takes) frame_rate[take.id] = take.frame_rate;
  std::vector<ClipListing> out;
  for (const ClipRecord& clip : found) {
    const auto rate = frame_rate.find(clip.take_id);
    if (rate != frame_rate.end()) out.push_back({clip, rate->second});
  }
  return out;
}

Result<std::vector<DanceRecord>> list_dances_matching(const Library& library, const std::string& genre,
                                                      const std::string& title) {
  MW_ASSIGN_OR_RETURN(std::vector<DanceRecord> dances, library.list_dances());
  std::erase_if(dances, [&](const DanceRecord& dance) {
    // As the take filter (db, COLLATE NOCASE) compares the same options: ASCII case aside.
    return (!genre.empty() && !iequals(dance.info.genre, genre)) ||
           (!title.empty() && !iequals(dance.info.title, title));
  });
  return dances;
}

Result<std::vector<CompositionSummary>> list_composition_summaries(const Library& library) {
  MW_ASSIGN_OR_RETURN(std::vector<CompositionRecord> records, library.list_compositions());
  std::vector<CompositionSummary> out;
  for (CompositionRecord& record : records) out.push_back(summarise(std::move(record)));
  return out;
}

Result<CompositionSummary> find_composition_summary(const Library& library, int64_t composition_id) {
  MW_ASSIGN_OR_RETURN(CompositionRecord record, library.get_composition(composition_id));
  return summarise(std::move(record));
}

}  // namespace mw::workflow

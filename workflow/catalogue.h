// The catalogue as the listing commands show it: clips with their takes' frame rates, dances by genre or title,
// and compositions with the references their recipes join.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/library.h"
#include "motion/result.h"

namespace mw::workflow {

// A clip and its take's frame rate (frames per second), for times in seconds.
struct ClipListing {
  ClipRecord clip;
  double frame_rate = 0.0;
};

// The clips that match `clips` and whose takes match `takes`, by take, begin frame and id.
Result<std::vector<ClipListing>> list_clips_of_takes(const Library& library, const ClipFilter& clips,
                                                     const TakeFilter& takes);

// The dances of `genre` and titled `title` (either may be empty: any), by title.
Result<std::vector<DanceRecord>> list_dances_matching(const Library& library, const std::string& genre,
                                                      const std::string& title);

// A stored composition and what its recipe says: its title and the references it joins, in order. `problem` says
// why the recipe could not be read (then title and refs are empty); listing never fails for one bad recipe.
struct CompositionSummary {
  CompositionRecord record;
  std::string title;
  std::vector<std::string> refs;
  std::string problem;
};

Result<std::vector<CompositionSummary>> list_composition_summaries(const Library& library);
Result<CompositionSummary> find_composition_summary(const Library& library, int64_t composition_id);

}  // namespace mw::workflow

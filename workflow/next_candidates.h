// The library's candidates to follow a reference in a composition (`motionwave compose next`): every clip, and every
// take without clips as a whole, except what overlaps the reference's own frames.
#pragma once

#include <string>
#include <vector>

#include "db/library.h"
#include "motion/result.h"
#include "workflow/clip_source.h"

namespace mw::workflow {

// References (`clip:ID`, `take:ID`) of every clip (by take, begin frame, id), then of every take without clips (by
// id; marker takes, which have no motion until solved, left out), leaving out those of the reference's take whose
// frames overlap the reference's: following a phrase with a piece of itself is no composition. A file reference shares
// frames with nothing in the library. Fails when the reference names a clip or take the library does not hold.
Result<std::vector<std::string>> list_next_candidates(const Library& library, const ClipRef& reference);

}  // namespace mw::workflow

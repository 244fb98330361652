// The clips of the library that could follow a reference: what `motionwave compose next` lists.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "compose/composition.h"
#include "db/library.h"
#include "motion/result.h"

namespace mw::workflow {

struct RankedClip {
  std::string ref;  // "clip:ID", or "take:ID" for a take without clips
  int64_t take_id = 0;
  std::string label;        // the clip's label ("" for none); a whole take's dance, else its file
  bool retargeted = false;  // of another rig than `a`: both were compared on the standard skeleton
  JoinCandidate candidate;
};

struct NextClips {
  std::vector<RankedClip> ranked;  // by the window distance of the best join, lowest first; at most k
  int skipped = 0;                 // too short for the transition
};

// Every clip of the library, and every take without clips as a whole, ranked by the window distance of its best
// join after `a` (find_best_join with `settings`, the join mode forced to best). `a_ref` is left out. A candidate
// of another rig is ranked as compose joins it: it and `a` retargeted onto the standard skeleton.
Result<NextClips> rank_next_clips(const SourceClip& a, std::string_view a_ref, const Library& library,
                                  const JoinSettings& settings, int k);

}  // namespace mw::workflow

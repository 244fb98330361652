// Segmenting a take into clips: what `motionwave segment take` and `motionwave import --segment` do.
#pragma once

#include <cstdint>
#include <vector>

#include "db/library.h"
#include "motion/result.h"
#include "segment/segment.h"

namespace mw::workflow {

struct SegmentedTake {
  std::vector<int> boundaries;     // interior, ascending
  std::vector<SegmentUnit> units;  // the clips' frame ranges, covering the take
  std::vector<ClipSpec> clips;     // what was (or, on a dry run, would be) written, with their scores
  std::vector<int64_t> clip_ids;   // empty on a dry run
  int replaced = 0;                // clips of the same method removed (0 on a dry run: counted, not removed)
  int scored = 0;                  // clips given their slice of the take's score
  // Saved work that named a replaced clip: stored compositions (a pinned one still replays exactly; an unpinned one
  // is orphaned) and hand-made scores (moved to the new clip of the same frames, or kept with a clip made manual).
  // On a dry run, the compositions that name a clip it would replace.
  std::vector<CompositionUse> compositions;
  std::vector<ScoreMove> scores;
};

// Segments the take's motion with `options`. Unless `dry_run`, replaces the clips that the same method made for
// this take by the new ones (labelled "<take name> #<n>", the options recorded as JSON) and, when the take has a
// score, gives each clip its slice of it, from the clip's start: clips and scores in one transaction, so that any
// failure leaves the library as it was. Manual clips and other methods' clips are kept. Fails, naming them, when
// replacing would orphan a composition saved without a pin, unless `orphan_unpinned` (Library::replace_clips_made_by).
Result<SegmentedTake> segment_take_into_clips(Library& library, const TakeRecord& take, const ParsedMotion& parsed,
                                              const SegmentOptions& options, bool dry_run,
                                              bool orphan_unpinned = false);

}  // namespace mw::workflow

// Where the library's stored scores hold a Laban symbol query (laban/query.h), each moment once: a clip's score is
// a slice of its take's (or a hand-notated score of the same frames), so a match in a clip's score and one in its
// take's score at the same time are one moment of one take. What `motionwave query laban` and the viewer's Laban
// query box answer.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "db/library.h"
#include "laban/query.h"
#include "motion/result.h"

namespace mw::workflow {

// A clip of the moment's take whose frames overlap the moment, and the part of the moment inside the clip, in the
// clip's own time (seconds from the clip's first frame): a moment that crosses the clip's ends is cut to them, so
// 0 <= begin_s <= end_s <= the clip's duration.
struct LabanMomentClip {
  int64_t clip_id = 0;
  double begin_s = 0.0;
  double end_s = 0.0;
};

// One moment of one take where the query holds. Times are in the take's time base: seconds from the take's first
// frame, whichever score (the take's or a clip's) matched.
struct LabanMoment {
  int64_t take_id = 0;
  double begin_s = 0.0;
  double end_s = 0.0;
  double gap_s = 0.0;                  // the least total gap between steps over the scores that matched
  std::vector<int64_t> score_ids;      // the stored scores that hold it (the take's, a clip's), by id
  std::vector<LabanMomentClip> clips;  // the take's clips that overlap it, by begin frame then id
  // The clip the moment is of: the clip whose own score matched, else the first of `clips` that holds its start,
  // else the first of `clips`; nullopt when no clip overlaps it.
  std::optional<int64_t> clip_id;
  int matches = 0;  // how many score matches were merged into this moment
};

struct LabanSearch {
  std::vector<LabanMoment> moments;  // best first (least gap, then longest), at most the limit asked
  int score_count = 0;               // stored scores searched
  int match_count = 0;               // matches before merging
};

// Searches every stored score, reading the scores and the catalogue in one read transaction (a concurrent
// segmenting cannot make a clip's score look orphaned). Matches of one take (from different scores) whose spans overlap
// in the take's time are one moment, spanning their union. Best first: the tightest sequence (least gap), then the
// longest span, then take and time. At most `limit` moments (limit >= 1).
Result<LabanSearch> find_laban_moments(const Library& library, const Query& query, const LabanQueryOptions& options,
                                       int limit);

}  // namespace mw::workflow

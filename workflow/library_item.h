// A take or a clip of the library as one thing: its frames in its take, its motion (cut to them) and its score.
// Composition, the laban commands and the viewer all resolve takes and clips through these.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/library.h"
#include "laban/generate.h"
#include "laban/score.h"
#include "motion/frame_range.h"
#include "motion/result.h"

namespace mw::workflow {

struct LibraryItem {
  ScoreOwner owner;         // the take or clip itself
  int64_t take_id = 0;      // its take (the take itself for a take)
  FrameRange frames;        // its frames in the take: a clip's range, or the whole take
  double frame_rate = 0.0;  // the take's, frames per second
  bool take_part = false;   // part of a take (find_take_range), not the whole of it
};

// The take or clip `owner` names; fails when there is none ("no clip with id 7").
Result<LibraryItem> find_library_item(const Library& library, const ScoreOwner& owner);

// Part of a take, frames `range` of take `take_id` (half-open; checked against the take when the motion is cut).
Result<LibraryItem> find_take_range(const Library& library, int64_t take_id, const FrameRange& range);

// The item's skeleton and motion, the motion cut to the item's frames.
Result<ParsedMotion> load_item_motion(const Library& library, const LibraryItem& item);

// The owner's own stored score, or nullopt.
Result<std::optional<Score>> load_own_score(const Library& library, const LibraryItem& item);

// The score that stands for the item: a clip's own score, else its take's score cut to the item's frames (time 0 at
// the item's first frame), else nullopt.
Result<std::optional<Score>> find_item_score(const Library& library, const LibraryItem& item);

// A score generated from the item's motion (laban/generate.h), with its take and clip ids set.
Result<Score> generate_item_score(const Library& library, const LibraryItem& item, const GenerateOptions& options,
                                  std::vector<std::string>* warnings = nullptr);

}  // namespace mw::workflow

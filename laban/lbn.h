// LED/LINTEL `.lbn` scores: one graphic item per line, `Menu item x y step width height shading # comment`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "laban/score.h"
#include "motion/result.h"

namespace mw {

struct LbnOptions {
  double tempo_bpm = 120.0;  // the file holds no tempo: one count (a quarter of which is a step) is one beat
};

// Reads a whole LED score. Lines starting with `#` (and the rest of any line after `#`) are comments.
// - `Stav`: staff lines; each centre line (shading L) with the outer lines either side is one staff, and several
//   staves are several dancers (Score::dancers, "dancer 1", "dancer 2" from the left).
// - `Bars`: bar lines; their spacing gives the meter. Time runs up the page from the lowest bar line, four steps
//   to a count, one count a beat at options.tempo_bpm.
// - `Dirn`: direction symbols: the column from x against the staff lines, start from y, duration from the step
//   count, level from the shading (H high, M middle, L low). Items 1 and 10 forward, 2 right-forward, 3 right,
//   4 right-backward, 5 and 6 backward, 7 left-backward, 8 left, 9 left-forward, 11 place. An arm symbol sets
//   both arm segments.
// - `Rotn`: turn signs, 1 left, 2 right, on the foot whose support column they stand in (both when they straddle
//   the centre line); the amount from the pin inside the sign (see pin_eighths in lbn.cpp), a quarter (reported)
//   when there is none.
// - `Keys`: item 1 is a text: numbers left of the staff are bar numbers (drawn from the bars), the first other
//   words the title, later ones text marks; other key items are "key" marks.
// - `Pins` (outside turn signs), `Limb`, `Volm`, `Misc`, `Ways`: marks ("pin", "limb", "volume", "misc", "path")
//   at their column and time, with their item number.
// Any other kind is kept as an unsupported symbol and reported in `warnings` with its line.
Result<Score> read_lbn(std::string_view text, std::string_view file_name, const LbnOptions& options = {},
                       std::vector<std::string>* warnings = nullptr);

// True when the text looks like an LED score (its first item line starts with a four-letter menu name).
bool looks_like_lbn(std::string_view text);

}  // namespace mw

// The staff as SVG, drawn as a notator draws it (see "The staff" in docs/laban_generation.md).
#pragma once

#include <string>

#include "laban/score.h"

namespace mw {

struct RenderOptions {
  double from_s = 0.0;
  double to_s = -1.0;               // < 0: the end of the score
  double pixels_per_second = 60.0;  // length of a symbol is its duration
  int bars_per_column = 8;          // the staff is cut into columns of this many bars, continued side by side
  double column_width_px = 22.0;
  bool column_labels = true;
  bool title = true;
};

// What a render drew (only what falls inside the range): symbols, turn signs, holds and marks, and the number of
// time columns.
struct RenderSummary {
  int symbols = 0, turns = 0, holds = 0, marks = 0, columns = 0;
};

// The staff read from bottom to top, cut into columns of bars_per_column bars laid side by side (a symbol crossing
// a column's end is continued at the bottom of the next); each dancer's staff beside the others in every column.
// Three staff lines (the centre line between the support columns, the outer lines beyond the leg gesture
// columns), columns in staff order labelled under the staff, bar lines from tempo and meter with their numbers left
// of the staff. Direction symbols take the standard shapes (place a rectangle, left and right the triangles,
// forward and backward the notched rectangles, diagonals the rectangles with a corner cut off) and shading
// (hatched high, a dot for middle, filled low). Turn signs stand in the turning foot's support column (across both
// for a turn on both feet, dashed in the air), in the part of their span no step covers; holds are small circles;
// marks are labelled. Every symbol piece is one `<g class="symbol">`, every turn one `<g class="turn">`, with data-*
// attributes naming what they hold.
std::string render_svg(const Score& score, const RenderOptions& options = {}, RenderSummary* summary = nullptr);

// The size render_svg gives the page (its width and height attributes, in px), without drawing it.
struct StaffSize {
  double width_px = 0, height_px = 0;
};
StaffSize staff_size(const Score& score, const RenderOptions& options = {});

}  // namespace mw

// Score splicing: cutting a score at a time, trimming, shifting, joining, merging touching identical symbols.
// Composition splices scores the way it splices motion: A cut at the joining time, the transition, B shifted.
#pragma once

#include <utility>

#include "laban/score.h"

namespace mw {

// The part of `score` in [from_s, to_s), moved so that from_s becomes time 0. Symbols crossing a bound are
// clipped; a turn crossing a bound keeps the share of its angle that falls inside.
Score trim_score(const Score& score, double from_s, double to_s);

// {[0, at_s), [at_s, end) moved to start at 0}.
std::pair<Score, Score> cut_score(const Score& score, double at_s);

// Every time moved by offset_s; whatever would start before 0 is clipped at 0 (and dropped if nothing is left).
Score shift_score(const Score& score, double offset_s);

// Symbols of one column with the same sign that touch (within tolerance_s) become one. Turns stay as they are:
// two turns are two signs.
void merge_adjacent_symbols(Score& score, double tolerance_s = 1e-6);

// `first` up to at_s, then `second` moved to start at at_s; touching identical symbols merge across the join.
// Title, tempo and meter come from `first`.
Score join_scores(const Score& first, const Score& second, double at_s);

}  // namespace mw

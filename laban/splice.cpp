#include "laban/splice.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "laban/supports.h"

namespace mw {

Score trim_score(const Score& score, double from_s, double to_s) {
  Score out = score;
  out.symbols.clear();
  out.turns.clear();
  out.holds.clear();
  out.unsupported.clear();
  for (const Symbol& symbol : score.symbols) {
    const double begin = std::max(symbol.start_s, from_s), end = std::min(symbol.end_s(), to_s);
    if (end - begin <= 1e-9) continue;
    Symbol clipped = symbol;
    clipped.start_s = begin - from_s;
    clipped.duration_s = end - begin;
    out.symbols.push_back(clipped);
  }
  for (const Turn& turn : score.turns) {
    const double begin = std::max(turn.start_s, from_s), end = std::min(turn.end_s(), to_s);
    if (end - begin <= 1e-9) continue;
    Turn clipped = turn;
    // The part of the turn inside the range, as a notated amount (the nearest eighth of a turn): a sliver of a
    // turn is no turn.
    clipped.angle_rad = nearest_eighth_rad(turn.angle_rad * (end - begin) / turn.duration_s);
    if (clipped.angle_rad <= 0) continue;
    clipped.start_s = begin - from_s;
    clipped.duration_s = end - begin;
    out.turns.push_back(clipped);
  }
  for (const Hold& hold : score.holds) {
    const double begin = std::max(hold.start_s, from_s), end = std::min(hold.end_s(), to_s);
    if (end - begin <= 1e-9) continue;
    Hold clipped = hold;
    clipped.start_s = begin - from_s;
    clipped.duration_s = end - begin;
    out.holds.push_back(clipped);
  }
  for (const UnsupportedSymbol& u : score.unsupported) {
    const double begin = std::max(u.start_s, from_s), end = std::min(u.start_s + u.duration_s, to_s);
    // Unsupported marks may be instants (duration 0): keep those that lie inside.
    if (end < begin || (u.duration_s > 0 && end - begin <= 1e-9) || u.start_s >= to_s) continue;
    UnsupportedSymbol clipped = u;
    clipped.start_s = begin - from_s;
    clipped.duration_s = std::max(0.0, end - begin);
    out.unsupported.push_back(clipped);
  }
  out.normalize();
  return out;
}

std::pair<Score, Score> cut_score(const Score& score, double at_s) {
  return {trim_score(score, 0.0, at_s), trim_score(score, at_s, std::numeric_limits<double>::infinity())};
}

Score shift_score(const Score& score, double offset_s) {
  if (offset_s >= 0) {
    Score out = score;
    for (Symbol& symbol : out.symbols) symbol.start_s += offset_s;
    for (Turn& turn : out.turns) turn.start_s += offset_s;
    for (Hold& hold : out.holds) hold.start_s += offset_s;
    for (UnsupportedSymbol& u : out.unsupported) u.start_s += offset_s;
    return out;
  }
  return trim_score(score, -offset_s, std::numeric_limits<double>::infinity());
}

void merge_adjacent_symbols(Score& score, double tolerance_s) {
  score.normalize();
  std::vector<Symbol> merged;
  for (const Symbol& symbol : score.symbols) {
    if (!merged.empty() && merged.back().same_sign(symbol) &&
        std::abs(symbol.start_s - merged.back().end_s()) <= tolerance_s) {
      merged.back().duration_s = symbol.end_s() - merged.back().start_s;
      continue;
    }
    merged.push_back(symbol);
  }
  score.symbols = std::move(merged);
}

Score join_scores(const Score& first, const Score& second, double at_s) {
  Score out = trim_score(first, 0.0, at_s);
  const Score moved = shift_score(second, at_s);
  out.symbols.insert(out.symbols.end(), moved.symbols.begin(), moved.symbols.end());
  out.turns.insert(out.turns.end(), moved.turns.begin(), moved.turns.end());
  out.holds.insert(out.holds.end(), moved.holds.begin(), moved.holds.end());
  out.unsupported.insert(out.unsupported.end(), moved.unsupported.begin(), moved.unsupported.end());
  merge_adjacent_symbols(out);
  return out;
}

}  // namespace mw

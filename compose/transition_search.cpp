#include "compose/transition_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

namespace mw {
namespace {

struct Evaluator {
  const WindowFeatures& a;
  const WindowFeatures& b;
  const TransitionSearchRange& range;
  int64_t evaluated = 0;

  bool inside(int i, int j) const {
    return i >= range.a_begin && i < range.a_end && j >= range.b_begin && j < range.b_end;
  }
  // The distance only; the transform is computed for the transitions returned.
  Transition evaluate(int i, int j) {
    ++evaluated;
    return {i, j, window_distance_m2(a, i, b, j), {}};
  }
  // Walks downhill from (i, j) through its (2r+1)² neighbourhoods until no neighbour is lower.
  Transition descend(Transition start, int radius) {
    Transition best = start;
    for (bool moved = true; moved;) {
      moved = false;
      const int ci = best.a_frame, cj = best.b_frame;
      for (int i = ci - radius; i <= ci + radius; ++i) {
        for (int j = cj - radius; j <= cj + radius; ++j) {
          if ((i == ci && j == cj) || !inside(i, j)) continue;
          const Transition t = evaluate(i, j);
          if (t.distance_m2 < best.distance_m2) {
            best = t;
            moved = true;
          }
        }
      }
      radius = 1;  // after the first full neighbourhood, single-frame steps
    }
    return best;
  }
};

bool by_distance(const Transition& x, const Transition& y) {
  if (x.distance_m2 != y.distance_m2) return x.distance_m2 < y.distance_m2;
  return x.a_frame != y.a_frame ? x.a_frame < y.a_frame : x.b_frame < y.b_frame;
}

std::vector<Transition> distinct_best(std::vector<Transition> found, int count, int separation) {
  std::sort(found.begin(), found.end(), by_distance);
  std::vector<Transition> kept;
  for (const Transition& t : found) {
    if (int(kept.size()) >= count) break;
    const bool near_kept = std::any_of(kept.begin(), kept.end(), [&](const Transition& k) {
      return std::abs(k.a_frame - t.a_frame) <= separation && std::abs(k.b_frame - t.b_frame) <= separation;
    });
    if (!near_kept) kept.push_back(t);
  }
  return kept;
}

// Visits rows x columns in tiles, so that both tiles' windows stay in cache while they are compared.
template <class Visit>
void for_each_pair_tiled(const std::vector<int>& rows, const std::vector<int>& columns, Visit visit) {
  constexpr size_t kTile = 48;
  for (size_t r0 = 0; r0 < rows.size(); r0 += kTile) {
    const size_t r1 = std::min(rows.size(), r0 + kTile);
    for (size_t c0 = 0; c0 < columns.size(); c0 += kTile) {
      const size_t c1 = std::min(columns.size(), c0 + kTile);
      for (size_t r = r0; r < r1; ++r) {
        for (size_t c = c0; c < c1; ++c) visit(r, rows[r], columns[c]);
      }
    }
  }
}

}  // namespace

Result<TransitionSearchResult> find_transitions(const WindowFeatures& a, const WindowFeatures& b,
                                                const TransitionSearchRange& range,
                                                const TransitionSearchOptions& options,
                                                std::span<const TransitionCandidates> candidates) {
  if (a.point_count != b.point_count) return Error{"the two motions' windows compare different joints"};
  if (range.a_begin < 0 || range.a_end > a.frame_count || range.a_begin >= range.a_end || range.b_begin < 0 ||
      range.b_end > b.frame_count || range.b_begin >= range.b_end) {
    return Error{"transition search range A [" + std::to_string(range.a_begin) + ", " + std::to_string(range.a_end) +
                 "), B [" + std::to_string(range.b_begin) + ", " + std::to_string(range.b_end) +
                 ") is empty or outside the motions"};
  }
  Evaluator evaluator{a, b, range};
  std::vector<Transition> found;
  const int separation = options.min_separation_frames > 0 ? options.min_separation_frames
                                                           : std::max(1, int(std::lround(options.frame_rate / 6.0)));
  const int64_t pairs = int64_t(range.a_end - range.a_begin) * (range.b_end - range.b_begin);
  const int stride = options.coarse_stride_frames > 0 ? options.coarse_stride_frames
                                                      : std::max(1, int(std::lround(options.frame_rate / 15.0)));
  if (!candidates.empty()) {
    // Candidate pairs from outside (the pose index), each refined by descent to its local minimum.
    for (const TransitionCandidates& c : candidates) {
      for (int j : c.b_frames) {
        if (evaluator.inside(c.a_frame, j)) found.push_back(evaluator.descend(evaluator.evaluate(c.a_frame, j), 1));
      }
    }
    if (found.empty()) return Error{"none of the candidate pairs lies inside the search range"};
  } else if (pairs < options.exhaustive_below || stride == 1) {
    // Every pair; each row's lowest is kept (memory in frames of A, not pairs), which holds the global best.
    std::vector<int> rows, columns;
    for (int i = range.a_begin; i < range.a_end; ++i) rows.push_back(i);
    for (int j = range.b_begin; j < range.b_end; ++j) columns.push_back(j);
    std::vector<Transition> row_best(rows.size(), Transition{0, 0, std::numeric_limits<double>::infinity(), {}});
    for_each_pair_tiled(rows, columns, [&](size_t r, int i, int j) {
      const Transition t = evaluator.evaluate(i, j);
      if (t.distance_m2 < row_best[r].distance_m2) row_best[r] = t;
    });
    found = std::move(row_best);
  } else {
    // Coarse grid, then the best cells refined at full resolution by descent from their (s+1)² neighbourhood.
    std::vector<int> rows, columns;
    for (int i = range.a_begin + stride / 2; i < range.a_end; i += stride) rows.push_back(i);
    for (int j = range.b_begin + stride / 2; j < range.b_end; j += stride) columns.push_back(j);
    // The grid's first row and column are half a step in: a side shorter than that has no cell at all (a take of
    // a few frames at 10,000 fps, whose step is 667 frames).
    if (rows.empty() || columns.empty()) {
      const bool a_short = rows.empty();
      const int frames = a_short ? range.a_end - range.a_begin : range.b_end - range.b_begin;
      return Error{std::string(a_short ? "A" : "B") + "'s transition search range has " + std::to_string(frames) +
                   " frame(s), too few for the coarse search's grid step of " + std::to_string(stride) +
                   " frames: it needs at least " + std::to_string(stride / 2 + 1) +
                   " (or a step of 1, which scans every pair)"};
    }
    // The coarse_keep best cells so far, worst on top.
    const size_t keep = size_t(std::max(1, options.coarse_keep));
    std::priority_queue<Transition, std::vector<Transition>, decltype(&by_distance)> best_cells(&by_distance);
    for_each_pair_tiled(rows, columns, [&](size_t, int i, int j) {
      const Transition t = evaluator.evaluate(i, j);
      if (best_cells.size() < keep) {
        best_cells.push(t);
      } else if (by_distance(t, best_cells.top())) {
        best_cells.pop();
        best_cells.push(t);
      }
    });
    for (; !best_cells.empty(); best_cells.pop()) found.push_back(evaluator.descend(best_cells.top(), stride / 2));
  }
  TransitionSearchResult result;
  result.transitions = distinct_best(std::move(found), std::max(1, options.result_count), separation);
  for (Transition& t : result.transitions) t.alignment = match_windows(a, t.a_frame, b, t.b_frame).alignment;
  result.pairs_evaluated = evaluator.evaluated;
  return result;
}

std::vector<float> window_distance_matrix(const WindowFeatures& a, const WindowFeatures& b,
                                          const TransitionSearchRange& range) {
  const int rows = range.a_end - range.a_begin, columns = range.b_end - range.b_begin;
  std::vector<float> distances(size_t(rows) * columns);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      distances[size_t(i) * columns + j] = float(window_distance_m2(a, range.a_begin + i, b, range.b_begin + j));
    }
  }
  return distances;
}

}  // namespace mw

// The symbol query language: `arm.right:forward:high & support.left:place then head:place` (docs/laban_query.md).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "laban/score.h"
#include "motion/result.h"

namespace mw {

// PART:DIRECTION[:LEVEL]. A part names one column ("arm.upper.right") or a group of columns ("arm.right" is the
// upper arm and forearm, "body" both body columns): the term holds while any of them holds the sign.
// DIRECTION and LEVEL may be `*` (any).
struct QueryTerm {
  std::string text;  // as written
  int column = 0;    // 1-based column of the term in the query text
  std::vector<BodyPart> parts;
  std::optional<Direction> direction;  // nullopt: any
  std::optional<Level> level;          // nullopt: any
};

// Steps joined by `then`; each step is terms joined by `&` that must hold at the same time.
struct Query {
  std::string text;
  std::vector<std::vector<QueryTerm>> steps;
};

// Errors point at the offending token: "query:1:17: unknown direction 'fwd' (expected place, forward, ...)".
Result<Query> parse_query(std::string_view text);

struct LabanQueryOptions {
  double within_s = 1.0;  // the longest gap from the end of one step to the start of the next
};

// A time span of one score where the query holds.
struct QueryMatch {
  size_t score = 0;  // index into the scores given
  double begin_s = 0;
  double end_s = 0;
  double gap_s = 0;  // total time between consecutive steps (0 when each step starts as the previous ends or sooner)
};

// Spans of one score where the query holds, in time order.
std::vector<QueryMatch> match_query(const Query& query, const Score& score, const LabanQueryOptions& options = {});

// Matches over several scores, best first: smallest gap, then longest span, then score index and time.
std::vector<QueryMatch> match_query(const Query& query, std::span<const Score> scores,
                                    const LabanQueryOptions& options = {});
std::vector<QueryMatch> match_query(const Query& query, std::span<const Score* const> scores,
                                    const LabanQueryOptions& options = {});

}  // namespace mw

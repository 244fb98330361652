// Solving a marker take (docs/markers.md, "Solving"): its tracks from the library, the marker set named or
// detected, the standard skeleton solved from them, and the result stored as a skeleton take derived from the
// marker take, linked both ways with the parameters and the report.
#pragma once

#include <cstdint>
#include <string>

#include "db/library.h"
#include "markers/marker_solve.h"
#include "motion/result.h"

namespace mw::workflow {

struct SolveTakeOptions {
  std::string marker_set;  // a shipped set's name or a JSON file; empty: detected from the labels
  MarkerSolveOptions solve;
};

struct SolveTakeResult {
  int64_t marker_take_id = 0;
  int64_t solved_take_id = 0;
  bool already_there = false;  // the same motion was solved before: that take's id
  std::string marker_set;
  int marker_count = 0;  // the capture's markers
  int matched = 0;       // the set's markers found among them
  double frame_rate = 0.0;
  int frame_count = 0;
  MarkerSolveReport report;
  std::string parameters_json;  // as stored with the link
  std::string report_json;      // the summary stored with the link (no per-frame arrays)
};

Result<SolveTakeResult> solve_marker_take(Library& library, int64_t take_id, const SolveTakeOptions& options,
                                          const SolveProgress& progress = {});

// The report as JSON: the summary stored with the link, and with `per_frame` the worst marker and its residual in
// every frame too.
std::string solve_report_json(const MarkerSolveReport& report, bool per_frame);

}  // namespace mw::workflow

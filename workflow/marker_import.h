// Gap filling as `motionwave import` does it for a marker take (C3D, Qualisys TSV): gaps up to a length filled by a
// spline, longer ones from the marker's rigid cluster when a marker set names the clusters (the set given, else the
// one shipped set the labels match, else none: spline only), every filled sample marked Filled; or no filling at
// all. What it did is stored with the take (marker_track.gap_fill) and reported by the import.
#pragma once

#include <string>
#include <vector>

#include "markers/gap_fill.h"
#include "motion/marker_capture.h"
#include "motion/result.h"

namespace mw::workflow {

struct MarkerImportOptions {
  bool fill = true;                                      // false (--no-fill): every gap stays missing
  double max_gap_s = GapFillOptions{}.max_spline_gap_s;  // seconds: longer gaps go to the cluster, or stay open
  std::string marker_set{};  // a shipped set's name or a set file; "" to detect one from the labels
};

// What filling did to one capture.
struct MarkerFill {
  bool filled = false;  // filling ran (not --no-fill)
  double max_gap_s = 0.0;
  std::string marker_set;         // the set whose clusters filled longer gaps; "" for none
  std::string marker_set_source;  // "given", "detected" or "none"
  int gaps = 0;                   // gaps before filling (find_marker_gaps)
  int gaps_filled = 0;            // gaps no longer open after filling
  int gaps_left = 0;              // gaps still open (the take's ends, too long, no cluster)
  int spline_samples = 0;
  int cluster_samples = 0;
  int missing_samples = 0;  // samples still missing after filling

  // The record stored as marker_track.gap_fill: these fields as a JSON object.
  std::string json() const;
};

// Fills `capture` as `options` say. Fails, changing nothing, when the given set cannot be loaded or matches none
// of the capture's labels, or max_gap_s is not a finite number >= 0.
Result<MarkerFill> fill_gaps_for_import(MarkerCapture& capture, const MarkerImportOptions& options);

// One marker of a stored marker take as `show` lists it: its gaps are the runs of samples the cameras did not measure
// (filled at import or still missing), with how many frames of them are missing and how many filled.
struct MarkerGapSummary {
  std::string name;
  std::string description;
  int gaps = 0;
  int missing_frames = 0;
  int filled_frames = 0;
};
std::vector<MarkerGapSummary> summarise_marker_gaps(const MarkerCapture& capture);

}  // namespace mw::workflow

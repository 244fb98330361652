// Gap filling: a marker's missing frames between measured ones filled by a spline through the neighbouring frames
// (gaps up to a length), or, longer, from the other markers of its rigid cluster (the markers a set puts on one
// segment). Every filled sample is marked MarkerSample::Filled.
#pragma once

#include <vector>

#include "markers/marker_set.h"
#include "motion/marker_capture.h"

namespace mw {

// A run of missing frames of one marker: [begin, end).
struct MarkerGap {
  int marker = 0;
  int begin = 0;
  int end = 0;
};

// Every gap of every marker, in marker then frame order (a marker missing from the first or up to the last frame
// has a gap there too).
std::vector<MarkerGap> find_marker_gaps(const MarkerCapture& capture);

struct GapFillOptions {
  double max_spline_gap_s = 0.25;  // longer gaps are left to the cluster, or left open
  bool use_clusters = true;        // fill longer gaps from the marker's cluster when a set is given
};

struct GapFillReport {
  int spline_samples = 0;           // samples filled by the spline
  int cluster_samples = 0;          // samples filled from a rigid cluster
  std::vector<MarkerGap> unfilled;  // gaps left open (at the ends of the take, too long, no cluster)
};

// Fills the gaps of `capture` in place. `match`, when given, names the clusters (markers of one segment).
GapFillReport fill_marker_gaps(MarkerCapture& capture, const GapFillOptions& options,
                               const MarkerSetMatch* match = nullptr);

}  // namespace mw

#include "workflow/marker_import.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "markers/marker_set.h"

namespace mw::workflow {

std::string MarkerFill::json() const {
  nlohmann::json record = {{"filled", filled},
                           {"gaps", gaps},
                           {"gaps_filled", gaps_filled},
                           {"gaps_left", gaps_left},
                           {"missing_samples", missing_samples}};
  if (filled) {
    record["max_spline_gap_s"] = max_gap_s;
    record["marker_set"] = marker_set;
    record["marker_set_source"] = marker_set_source;
    record["spline_samples"] = spline_samples;
    record["cluster_samples"] = cluster_samples;
  }
  return record.dump();
}

namespace {

int missing_samples(const MarkerCapture& capture) {
  int missing = 0;
  for (const MarkerSample sample : capture.samples) missing += sample == MarkerSample::Missing;
  return missing;
}

// The set that names the capture's clusters: the given one (which must match some of its labels), else the one
// shipped set detected from the labels, else none.
Result<std::optional<MarkerSet>> clusters_for(const MarkerCapture& capture, const MarkerImportOptions& options,
                                              MarkerFill& fill) {
  if (options.marker_set.empty()) {
    auto detected = detect_marker_set(capture.marker_names);
    fill.marker_set_source = detected ? "detected" : "none";
    if (!detected) return std::optional<MarkerSet>();
    return std::optional<MarkerSet>(std::move(*detected));
  }
  MW_ASSIGN_OR_RETURN(MarkerSet set, load_marker_set(options.marker_set));
  if (match_marker_set(set, capture.marker_names).matched == 0) {
    return Error{"marker set " + set.name + " matches none of the file's " + std::to_string(capture.marker_count()) +
                     " marker labels",
                 ErrorKind::Invalid};
  }
  fill.marker_set_source = "given";
  return std::optional<MarkerSet>(std::move(set));
}

}  // namespace

Result<MarkerFill> fill_gaps_for_import(MarkerCapture& capture, const MarkerImportOptions& options) {
  if (!std::isfinite(options.max_gap_s) || options.max_gap_s < 0) {
    return Error{"--max-gap must be a number of seconds >= 0", ErrorKind::Invalid};
  }
  MarkerFill fill;
  fill.gaps = static_cast<int>(find_marker_gaps(capture).size());
  if (!options.fill) {
    fill.gaps_left = fill.gaps;
    fill.missing_samples = missing_samples(capture);
    return fill;
  }
  MW_ASSIGN_OR_RETURN(const std::optional<MarkerSet> set, clusters_for(capture, options, fill));
  fill.filled = true;
  fill.max_gap_s = options.max_gap_s;
  GapFillOptions fill_options;
  fill_options.max_spline_gap_s = options.max_gap_s;
  fill_options.use_clusters = set.has_value();
  std::optional<MarkerSetMatch> match;
  if (set) {
    fill.marker_set = set->name;
    match = match_marker_set(*set, capture.marker_names);
  }
  const GapFillReport report = fill_marker_gaps(capture, fill_options, match ? &*match : nullptr);
  fill.spline_samples = report.spline_samples;
  fill.cluster_samples = report.cluster_samples;
  fill.gaps_left = static_cast<int>(find_marker_gaps(capture).size());
  fill.gaps_filled = std::max(0, fill.gaps - fill.gaps_left);
  fill.missing_samples = missing_samples(capture);
  return fill;
}

std::vector<MarkerGapSummary> summarise_marker_gaps(const MarkerCapture& capture) {
  std::vector<MarkerGapSummary> markers;
  for (int m = 0; m < capture.marker_count(); ++m) {
    MarkerGapSummary marker;
    marker.name = capture.marker_names[m];
    if (static_cast<size_t>(m) < capture.descriptions.size()) marker.description = capture.descriptions[m];
    bool in_gap = false;
    for (int frame = 0; frame < capture.frame_count; ++frame) {
      const MarkerSample sample = capture.sample(frame, m);
      marker.missing_frames += sample == MarkerSample::Missing;
      marker.filled_frames += sample == MarkerSample::Filled;
      const bool gap = sample != MarkerSample::Measured;
      if (gap && !in_gap) ++marker.gaps;
      in_gap = gap;
    }
    markers.push_back(std::move(marker));
  }
  return markers;
}

}  // namespace mw::workflow

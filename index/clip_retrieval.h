// Retrieval across styles: how well query by example clip finds the same action in other takes. A labelled set of
// takes (one action each, labelled by content), every take with at least one other take of its content queried
// as a whole phrase against an index of all of them, each other take ranked by its best match; precision@5 and
// average precision over "same content, other take". See docs/pose-index.md ("Retrieval across styles").
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "index/clip_search.h"
#include "index/pose_features.h"
#include "index/pose_index.h"
#include "motion/motion_file.h"
#include "motion/result.h"

namespace mw {

struct LabelledTake {
  std::string name;   // the file name
  std::string label;  // what counts as "the same action": the content
  ParsedMotion parsed;
};

// The takes of a folder of BVH files each with a JSON file of the same stem beside it holding an integer
// "content" (the Bandai Namco Research Motiondataset layout), sorted by name. Fails, naming the file, for a file
// that cannot be read or a label that is missing.
Result<std::vector<LabelledTake>> read_labelled_takes(const std::filesystem::path& folder);

// Precision over the first k of a ranking: the relevant share of its first k items, out of min(k, relevant) so
// that a query with fewer than k relevant items can score 1. `relevant_total` counts every relevant item, ranked
// or not.
double retrieval_precision_at(const std::vector<bool>& ranked_relevant, int relevant_total, int k);
// Average precision: the mean over every relevant item of the precision at its rank (0 for one never ranked).
double retrieval_average_precision(const std::vector<bool>& ranked_relevant, int relevant_total);

struct ClipRetrievalConfig {
  PoseFeatureOptions features;
  PoseIndexParams index;
  ClipQueryOptions clip;  // k and exclude_take_id are set per query
};

struct ClipRetrievalQuery {
  std::string name;
  std::string label;
  int relevant = 0;
  double precision_at_5 = 0.0;
  double average_precision = 0.0;
  std::vector<std::string> top;           // the names of the first five takes ranked
  std::vector<int> relevant_ranks;        // the 1-based ranks of the relevant takes found, in order
  std::vector<std::string> never_ranked;  // the relevant takes no match was found in
};

struct ClipRetrievalScores {
  std::vector<ClipRetrievalQuery> queries;
  double precision_at_5 = 0.0;  // means over the queries
  double mean_average_precision = 0.0;
  double seconds_per_query = 0.0;      // wall-clock time of the queries (not the index build), per query
  double cpu_seconds_per_query = 0.0;  // the process's processor time over them (std::clock), per query
};

// Indexes every take, queries every take whose label another take shares (the whole take as the phrase, itself
// excluded) and scores the ranking of the other takes. `query_labels`, when not empty, restricts the queries
// (not the index) to those labels, for held-out figures.
Result<ClipRetrievalScores> evaluate_clip_retrieval(std::span<const LabelledTake> takes,
                                                    const ClipRetrievalConfig& config,
                                                    std::span<const std::string> query_labels = {});

}  // namespace mw

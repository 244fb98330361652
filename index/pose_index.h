// The pose index: the normalised feature matrix of every indexed frame, a FLANN nearest-neighbour index over it,
// and what it was built from. Queries re-rank FLANN's candidates by the exact distance and return distinct
// moments. FLANN stays inside index/ (index/impl/pose_index_impl.h); nothing here throws. See docs/pose-index.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "index/pose_feature_matrix.h"
#include "index/pose_features.h"
#include "motion/result.h"

namespace mw {

enum class PoseIndexAlgorithm : unsigned char {
  Kdtree,     // FLANN randomised kd-trees
  Kmeans,     // FLANN hierarchical k-means tree
  Autotuned,  // FLANN chooses the algorithm and its parameters on a sample at build time (slow to build)
  Linear,     // no index: every query is a brute-force scan
};
std::string_view pose_index_algorithm_name(PoseIndexAlgorithm algorithm);  // "kdtree"
// The algorithm of a name; fails for any other, listing the names accepted.
Result<PoseIndexAlgorithm> parse_pose_index_algorithm(std::string_view name);

// The defaults were measured by bench/pose_index_bench.cpp (docs/pose-index.md has the figures).
struct PoseIndexParams {
  PoseIndexAlgorithm algorithm = PoseIndexAlgorithm::Kmeans;
  int kdtree_trees = 4;                      // kdtree: randomised kd-trees searched together
  int kmeans_branching = 8;                  // kmeans: children per node
  int kmeans_iterations = 5;                 // kmeans: Lloyd iterations per node
  int checks = 256;                          // points FLANN examines per query (more: slower and nearer exact)
  float autotuned_target_precision = 0.95f;  // autotuned: the precision it tunes for
  float autotuned_sample_fraction = 0.05f;   // autotuned: the share of rows it tunes on
  unsigned random_seed = 5;                  // FLANN's random choices, so that a build is reproducible
};
// Fails, naming the field and its allowed range, for parameters FLANN cannot build with.
Status check_pose_index_params(const PoseIndexParams& params);

struct PoseClipSpan {
  int64_t clip_id = 0;
  int64_t take_id = 0;
  int begin_frame = 0;  // [begin_frame, end_frame)
  int end_frame = 0;
};

struct PoseSkippedTake {
  int64_t take_id = 0;
  std::string name;
  int frame_count = 0;
  std::string reason;  // "no joint for left_knee, right_knee (rig convention: guessed)"
};

// What an index was built from, kept in its file so that an index that does not match its library is known.
struct PoseIndexSource {
  std::string library_path;  // absolute
  int64_t library_generation = 0;
  std::vector<PoseClipSpan> clips;
  std::vector<PoseSkippedTake> skipped_takes;
};

// Everything about an index but its data: what pose_index_read_info returns without loading the matrix.
struct PoseIndexInfo {
  int format_version = 0;
  PoseIndexSource source;
  PoseFeatureOptions features;
  PoseIndexParams params;  // for autotuned: as asked; `tuned` says what FLANN chose
  std::string tuned;       // autotuned only: FLANN's choice, e.g. "kdtree trees=4, checks=96"
  int row_count = 0;
  int feature_count = 0;
  std::vector<PoseTakeRows> takes;
  double build_s = 0.0;            // normalisation and FLANN build, seconds
  std::string built_at;            // UTC, "2025-01-31T12:00:00Z"
  int64_t flann_memory_bytes = 0;  // FLANN's own structures in memory (the matrix not included)
};

struct PoseNeighbour {
  int row = 0;
  float distance = 0.0f;  // Euclidean, in normalised feature units
};

// How results are grouped: none (distinct moments only), at most one per take, or at most one per clip.
enum class PoseGrouping : unsigned char { None, Take, Clip };

struct PoseQueryOptions {
  int k = 10;
  // Results of the same take closer in time than this to a better one are the same moment and left out.
  double suppression_window_s = 0.5;
  std::optional<int64_t> exclude_take_id;
  PoseGrouping grouping = PoseGrouping::None;
  int checks = 0;      // 0: the index's own
  bool exact = false;  // brute force instead of FLANN
};

struct PoseMatch {
  int64_t take_id = 0;
  std::optional<int64_t> clip_id;  // the innermost clip holding the frame
  int frame = 0;
  double time_s = 0.0;
  float distance = 0.0f;  // Euclidean, in normalised feature units
  int row = 0;
};

class PoseIndex {
 public:
  // Normalises `raw_features` (per group, pose_normalisation_fit) and builds the FLANN index over them.
  static Result<PoseIndex> build(PoseFeatureMatrix raw_features, PoseIndexSource source,
                                 const PoseFeatureOptions& features, const PoseIndexParams& params);
  // Reads a file written by save(). Fails with a message for anything else (or a damaged file).
  static Result<PoseIndex> load(const std::filesystem::path& path);
  // Writes the index to `path` (through a temporary file renamed into place: a reader never sees half a file).
  Status save(const std::filesystem::path& path) const;

  PoseIndex(PoseIndex&&) noexcept;
  PoseIndex& operator=(PoseIndex&&) noexcept;
  ~PoseIndex();

  const PoseIndexInfo& info() const;
  const PoseFeatureMatrix& features() const;  // normalised rows
  const PoseNormalisation& normalisation() const;

  // Raw features [rows x feature_count] (as pose_features_compute gives them) normalised like the index's rows.
  Result<std::vector<float>> normalise(std::span<const float> raw_features) const;
  // The innermost (shortest) clip of the source holding the take's frame; ties go to the lower id.
  std::optional<int64_t> clip_at(int64_t take_id, int frame) const;

  // The k rows nearest to a normalised query, best first: FLANN's candidates re-ranked by the exact distance.
  // checks = 0 uses the index's; exact = true scans every row instead.
  Result<std::vector<PoseNeighbour>> nearest_rows(std::span<const float> query, int k, int checks = 0,
                                                  bool exact = false) const;
  // Distinct moments nearest to a normalised query, best first (PoseQueryOptions).
  Result<std::vector<PoseMatch>> query(std::span<const float> query, const PoseQueryOptions& options) const;

 private:
  struct Impl;
  explicit PoseIndex(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The header of an index file: the format, its source, sizes and parameters, without reading the data.
Result<PoseIndexInfo> pose_index_read_info(const std::filesystem::path& path);

}  // namespace mw

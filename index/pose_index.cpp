#include "index/pose_index.h"

// FLANN stays in index/: its headers come through index/impl/pose_index_impl.h (docs/pose-index.md).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>

#include "index/impl/pose_index_impl.h"
#include "motion/file_io.h"
namespace mw {

using namespace impl;  // the state and FLANN glue shared by the files of PoseIndex

namespace {

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

void sort_neighbours(std::vector<PoseNeighbour>& neighbours) {
  std::sort(neighbours.begin(), neighbours.end(), [](const PoseNeighbour& a, const PoseNeighbour& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.row < b.row;
  });
}

}  // namespace

std::string_view pose_index_algorithm_name(PoseIndexAlgorithm algorithm) {
  switch (algorithm) {
    case PoseIndexAlgorithm::Kdtree:
      return "kdtree";
    case PoseIndexAlgorithm::Kmeans:
      return "kmeans";
    case PoseIndexAlgorithm::Autotuned:
      return "autotuned";
    case PoseIndexAlgorithm::Linear:
      return "linear";
  }
  return "?";
}

Result<PoseIndexAlgorithm> parse_pose_index_algorithm(std::string_view name) {
  static constexpr std::array<PoseIndexAlgorithm, 4> kAlgorithms = {
      PoseIndexAlgorithm::Kdtree, PoseIndexAlgorithm::Kmeans, PoseIndexAlgorithm::Autotuned,
      PoseIndexAlgorithm::Linear};
  std::string accepted;
  for (size_t i = 0; i < kAlgorithms.size(); ++i) {
    if (pose_index_algorithm_name(kAlgorithms[i]) == name) return kAlgorithms[i];
    accepted += (i == 0 ? "" : i + 1 == kAlgorithms.size() ? " or " : ", ");
    accepted += pose_index_algorithm_name(kAlgorithms[i]);
  }
  return Error{"unknown index algorithm '" + std::string(name) + "' (" + accepted + ")"};
}

Status check_pose_index_params(const PoseIndexParams& params) {
  if (params.kdtree_trees < 1 || params.kdtree_trees > 64) return Error{"kdtree_trees must be in 1..64"};
  if (params.kmeans_branching < 2 || params.kmeans_branching > 1024) return Error{"kmeans_branching must be 2..1024"};
  if (params.kmeans_iterations < 1) return Error{"kmeans_iterations must be at least 1"};
  if (params.checks < 1) return Error{"checks must be at least 1"};
  if (!(params.autotuned_target_precision > 0.0f && params.autotuned_target_precision <= 1.0f)) {
    return Error{"autotuned_target_precision must be in (0, 1]"};
  }
  if (!(params.autotuned_sample_fraction > 0.0f && params.autotuned_sample_fraction <= 1.0f)) {
    return Error{"autotuned_sample_fraction must be in (0, 1]"};
  }
  return {};
}

PoseIndex::PoseIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseIndex::PoseIndex(PoseIndex&&) noexcept = default;
PoseIndex& PoseIndex::operator=(PoseIndex&&) noexcept = default;
PoseIndex::~PoseIndex() = default;

const PoseIndexInfo& PoseIndex::info() const { return impl_->info; }
const PoseFeatureMatrix& PoseIndex::features() const { return impl_->features; }
const PoseNormalisation& PoseIndex::normalisation() const { return impl_->normalisation; }

Result<PoseIndex> PoseIndex::build(PoseFeatureMatrix raw_features, PoseIndexSource source,
                                   const PoseFeatureOptions& features, const PoseIndexParams& params) {
  if (auto status = check_pose_index_params(params); !status) return status.error();
  if (!(features.position_weight > 0.0f && features.root_height_weight > 0.0f && features.velocity_weight > 0.0f)) {
    return Error{"feature group weights must be positive"};
  }
  if (raw_features.feature_count != pose_feature_count(features)) {
    return Error{"the feature matrix has " + std::to_string(raw_features.feature_count) + " columns, the options " +
                 std::to_string(pose_feature_count(features))};
  }
  const auto start = std::chrono::steady_clock::now();
  auto impl = std::make_unique<Impl>();
  impl->normalisation = pose_normalisation_fit(raw_features, features);
  pose_normalisation_apply(impl->normalisation, raw_features.values);
  impl->features = std::move(raw_features);
  PoseIndexInfo& info = impl->info;
  info.format_version = static_cast<int>(kFormatVersion);
  info.source = std::move(source);
  info.features = features;
  info.params = params;
  info.row_count = impl->features.row_count();
  info.feature_count = impl->features.feature_count;
  info.takes = impl->features.takes;
  info.built_at = utc_now();
  if (info.row_count > 0 && params.algorithm != PoseIndexAlgorithm::Linear) {
    auto created = flann_create(impl->features, flann_build_params(params), flann_algorithm(params.algorithm));
    if (!created) return created.error();
    impl->flann = std::move(*created);
    try {
      flann::log_verbosity(flann::FLANN_LOG_NONE);  // FLANN would print on standard output
      flann::seed_random(params.random_seed);
      impl->flann->buildIndex();
      info.flann_memory_bytes = impl->flann->usedMemory();
      if (params.algorithm == PoseIndexAlgorithm::Autotuned) {
        const flann::IndexParams tuned = impl->flann->getParameters();
        info.tuned = describe_flann_params(tuned);
        if (const auto search = tuned.find("search_params"); search != tuned.end()) {
          info.tuned += ", checks=" + std::to_string(search->second.cast<flann::SearchParams>().checks);
        }
      }
    } catch (const std::exception& e) {
      return Error{std::string("FLANN could not build the index: ") + e.what()};
    }
  }
  info.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  impl->index_clips();
  return PoseIndex(std::move(impl));
}

Result<std::vector<float>> PoseIndex::normalise(std::span<const float> raw_features) const {
  const size_t columns = static_cast<size_t>(impl_->info.feature_count);
  if (columns == 0 || raw_features.size() % columns != 0) {
    return Error{"features are not [frames x " + std::to_string(columns) + "]"};
  }
  std::vector<float> rows(raw_features.begin(), raw_features.end());
  pose_normalisation_apply(impl_->normalisation, rows);
  return rows;
}

std::optional<int64_t> PoseIndex::clip_at(int64_t take_id, int frame) const {
  const auto found = impl_->clips_by_take.find(take_id);
  if (found == impl_->clips_by_take.end()) return std::nullopt;
  const PoseClipSpan* best = nullptr;
  for (const PoseClipSpan& clip : found->second) {
    if (frame < clip.begin_frame || frame >= clip.end_frame) continue;
    const int length = clip.end_frame - clip.begin_frame;
    const int best_length = best ? best->end_frame - best->begin_frame : 0;
    if (!best || length < best_length || (length == best_length && clip.clip_id < best->clip_id)) best = &clip;
  }
  return best ? std::optional<int64_t>(best->clip_id) : std::nullopt;
}

Result<std::vector<PoseNeighbour>> PoseIndex::nearest_rows(std::span<const float> query, int k, int checks,
                                                           bool exact) const {
  const Impl& d = *impl_;
  const int rows = d.features.row_count();
  const int columns = d.features.feature_count;
  if (static_cast<int>(query.size()) != columns) {
    return Error{"the query has " + std::to_string(query.size()) + " features, the index " + std::to_string(columns)};
  }
  if (k <= 0 || rows == 0) return std::vector<PoseNeighbour>{};
  k = std::min(k, rows);
  std::vector<PoseNeighbour> neighbours;
  const Eigen::Map<const Eigen::RowVectorXf> q(query.data(), columns);
  if (exact || !d.flann) {
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> matrix(
        d.features.values.data(), rows, columns);
    const Eigen::VectorXf squared = (matrix.rowwise() - q).rowwise().squaredNorm();
    std::vector<int> order(rows);
    for (int r = 0; r < rows; ++r) order[r] = r;
    auto closer = [&](int a, int b) { return squared[a] != squared[b] ? squared[a] < squared[b] : a < b; };
    std::nth_element(order.begin(), order.begin() + (k - 1), order.end(), closer);
    order.resize(k);
    neighbours.reserve(k);
    for (const int r : order) neighbours.push_back({r, std::sqrt(squared[r])});
    sort_neighbours(neighbours);
    return neighbours;
  }
  std::vector<size_t> indices(k);
  std::vector<float> distances(k);
  try {
    flann::Matrix<float> queries(const_cast<float*>(query.data()), 1, columns);
    flann::Matrix<size_t> index_matrix(indices.data(), 1, k);
    flann::Matrix<float> distance_matrix(distances.data(), 1, k);
    flann::SearchParams search(checks > 0 ? checks : d.info.params.checks);
    if (d.info.params.algorithm == PoseIndexAlgorithm::Autotuned && checks <= 0) {
      search.checks = flann::FLANN_CHECKS_AUTOTUNED;
    }
    search.cores = 1;
    d.flann->knnSearch(queries, index_matrix, distance_matrix, k, search);
  } catch (const std::exception& e) {
    return Error{std::string("FLANN search failed: ") + e.what()};
  }
  // Re-rank by the exact distance, from the stored rows: FLANN's own may be approximate (autotuned) and its order
  // among equals is arbitrary.
  neighbours.reserve(k);
  for (const size_t index : indices) {
    if (index >= static_cast<size_t>(rows)) continue;  // FLANN leaves unfound slots out of range
    const int r = static_cast<int>(index);
    const Eigen::Map<const Eigen::RowVectorXf> row(d.features.row(r), columns);
    neighbours.push_back({r, (row - q).norm()});
  }
  sort_neighbours(neighbours);
  neighbours.erase(std::unique(neighbours.begin(), neighbours.end(),
                               [](const PoseNeighbour& a, const PoseNeighbour& b) { return a.row == b.row; }),
                   neighbours.end());
  return neighbours;
}

namespace {

// Results of the same take within this many frames of a better one are the same moment.
int suppression_frames(const PoseQueryOptions& options, const PoseTakeRows& take) {
  return static_cast<int>(std::ceil(options.suppression_window_s * take.frame_rate));
}

const PoseTakeRows& take_of_row(const PoseFeatureMatrix& features, int row) {
  const auto found = std::upper_bound(features.takes.begin(), features.takes.end(), row,
                                      [](int r, const PoseTakeRows& take) { return r < take.first_row; });
  return *(found - 1);
}

// FLANN finds each moment but not always its best frame, nor every moment just outside a better one's window: every
// frame within a window of a candidate is measured exactly too. The rows so measured, nearest first.
std::vector<PoseNeighbour> measure_around(const PoseFeatureMatrix& features,
                                          const Eigen::Map<const Eigen::RowVectorXf>& q,
                                          const std::vector<PoseNeighbour>& candidates,
                                          const PoseQueryOptions& options) {
  const int columns = features.feature_count;
  std::vector<std::pair<int, int>> spans;  // rows [first, last] to measure
  for (const PoseNeighbour& candidate : candidates) {
    const PoseTakeRows& take = take_of_row(features, candidate.row);
    if (options.exclude_take_id && take.take_id == *options.exclude_take_id) continue;
    const int reach = std::max(1, suppression_frames(options, take));
    spans.push_back({std::max(take.first_row, candidate.row - reach),
                     std::min(take.first_row + take.frame_count - 1, candidate.row + reach)});
  }
  std::sort(spans.begin(), spans.end());
  std::vector<PoseNeighbour> measured;
  int measured_to = -1;
  for (const auto& [first, last] : spans) {
    for (int r = std::max(first, measured_to + 1); r <= last; ++r) {
      measured.push_back({r, (Eigen::Map<const Eigen::RowVectorXf>(features.row(r), columns) - q).norm()});
    }
    measured_to = std::max(measured_to, last);
  }
  sort_neighbours(measured);
  return measured;
}

// Up to k matches from the candidates (nearest first), one per moment: a candidate of the same take as a match
// already kept is its moment when within the window of it (or, grouped, of the same take or clip). Unless the whole
// index was scanned, a candidate farther than `covered` ends the list: a nearer moment may lie beyond the pool.
std::vector<PoseMatch> distinct_moments(const PoseIndex& index, const std::vector<PoseNeighbour>& candidates,
                                        const PoseQueryOptions& options, bool scan_all, float covered) {
  std::vector<PoseMatch> matches;
  for (const PoseNeighbour& candidate : candidates) {
    const PoseTakeRows& take = take_of_row(index.features(), candidate.row);
    if (options.exclude_take_id && take.take_id == *options.exclude_take_id) continue;
    const int frame = candidate.row - take.first_row;
    const int window = suppression_frames(options, take);
    const std::optional<int64_t> clip =
        options.grouping == PoseGrouping::Clip ? index.clip_at(take.take_id, frame) : std::nullopt;
    bool same_moment = false;
    for (const PoseMatch& kept : matches) {
      if (kept.take_id != take.take_id) continue;
      same_moment = options.grouping == PoseGrouping::Take ||
                    (options.grouping == PoseGrouping::Clip && clip && kept.clip_id == clip) ||
                    std::abs(kept.frame - frame) < window;
      if (same_moment) break;
    }
    if (same_moment) continue;
    if (!scan_all && candidate.distance > covered) break;
    matches.push_back({take.take_id, options.grouping == PoseGrouping::Clip ? clip : index.clip_at(take.take_id, frame),
                       frame, frame / take.frame_rate, candidate.distance, candidate.row});
    if (static_cast<int>(matches.size()) == options.k) break;
  }
  return matches;
}

}  // namespace

Result<std::vector<PoseMatch>> PoseIndex::query(std::span<const float> query, const PoseQueryOptions& options) const {
  const Impl& d = *impl_;
  if (options.k <= 0) return Error{"k must be at least 1"};
  if (!(options.suppression_window_s >= 0.0)) return Error{"the suppression window must be >= 0 seconds"};
  const int rows = d.features.row_count();
  const int columns = d.features.feature_count;
  if (static_cast<int>(query.size()) != columns) {
    return Error{"the query has " + std::to_string(query.size()) + " features, the index " + std::to_string(columns)};
  }
  std::vector<PoseMatch> matches;
  if (rows == 0) return matches;
  const Eigen::Map<const Eigen::RowVectorXf> q(query.data(), columns);

  // Candidates come in pools of growing size until k distinct moments are found or every row has been seen: the
  // nearest rows are mostly the query's own moment (neighbouring frames), so a pool must be much larger than k.
  int pool = std::min(rows, std::max(64, 16 * options.k));
  while (true) {
    const bool scan_all = options.exact || pool * 4 >= rows;
    auto found = nearest_rows(query, pool,
                              std::max(options.checks > 0 ? options.checks : d.info.params.checks, 4 * pool), scan_all);
    if (!found) return found.error();
    std::vector<PoseNeighbour> candidates = std::move(*found);
    // Rows nearer than the pool's farthest are (nearly) all in it; beyond that FLANN has not looked, so a moment
    // found there by the widening below may hide a nearer one: it waits for a larger pool.
    const float covered = candidates.empty() ? 0.0f : candidates.back().distance;
    // (An exact pool is a prefix of the rows sorted by distance, which suppression over it needs; it is used as it
    // is.)
    if (!scan_all) candidates = measure_around(d.features, q, candidates, options);
    matches = distinct_moments(*this, candidates, options, scan_all, covered);
    if (static_cast<int>(matches.size()) == options.k || pool >= rows) break;
    pool = std::min(rows, pool * 4);
  }
  return matches;
}

}  // namespace mw

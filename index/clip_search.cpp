#include "index/clip_search.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace mw {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

using ConstRow = Eigen::Map<const Eigen::VectorXf>;

// The phrase at another frame rate: rows interpolated linearly in time (features are positions and velocities,
// so a blend of two frames is the pose between them).
std::vector<float> resample_rows(std::span<const float> rows, int columns, double from_rate, double to_rate) {
  const int frames = static_cast<int>(rows.size() / columns);
  const double last_time_s = (frames - 1) / from_rate;
  const int out_frames = std::max(2, static_cast<int>(std::floor(last_time_s * to_rate + 1e-9)) + 1);
  std::vector<float> out(static_cast<size_t>(out_frames) * columns);
  for (int u = 0; u < out_frames; ++u) {
    const double source = std::min(u / to_rate * from_rate, static_cast<double>(frames - 1));
    const int f0 = std::min(static_cast<int>(std::floor(source)), frames - 1);
    const int f1 = std::min(f0 + 1, frames - 1);
    const float t = static_cast<float>(source - f0);
    for (int c = 0; c < columns; ++c) {
      out[static_cast<size_t>(u) * columns + c] =
          (1.0f - t) * rows[static_cast<size_t>(f0) * columns + c] + t * rows[static_cast<size_t>(f1) * columns + c];
    }
  }
  return out;
}

struct Region {
  int start_lo = 0;  // allowed first frames of a match, inclusive, in take frames
  int start_hi = 0;
};

struct SpanCost {
  int begin = 0;  // in DTW steps
  int end = 0;    // exclusive
  float distance = kInfinity;
};

// A phrase as it is compared: the frames kept (its still ends left out), normalised like the index, and the
// square roots of the columns' weights, by which the weighted rows are multiplied.
struct PreparedPhrase {
  std::vector<float> rows;           // [frames x columns], unweighted: what the pose index is asked
  std::vector<float> weighted_rows;  // rows x column_scale: what the DTW compares
  Eigen::VectorXf column_scale;
  int frames = 0;       // kept
  int head_frames = 0;  // left out before and after them
  int tail_frames = 0;
  bool mirrored = false;
};

// Frames [begin, end) of the phrase outside its still ends: where the body points' cumulative path (positions
// only) lies between `fraction` and 1 - `fraction` of its whole length.
std::pair<int, int> moving_frames(std::span<const float> phrase, int columns, const std::vector<bool>& is_position,
                                  double fraction) {
  const int frames = static_cast<int>(phrase.size() / columns);
  if (!(fraction > 0.0) || frames <= 2) return {0, frames};
  std::vector<double> path(frames, 0.0);
  for (int f = 1; f < frames; ++f) {
    double step = 0.0;
    for (int c = 0; c < columns; ++c) {
      if (!is_position[c]) continue;
      const double d = phrase[static_cast<size_t>(f) * columns + c] - phrase[static_cast<size_t>(f - 1) * columns + c];
      step += d * d;
    }
    path[f] = path[f - 1] + std::sqrt(step);
  }
  const double total = path.back();
  if (!(total > 0.0)) return {0, frames};
  int begin = 0, end = frames;
  while (begin + 1 < frames && path[begin + 1] <= fraction * total) ++begin;
  while (end - 1 > begin + 1 && path[end - 2] >= (1.0 - fraction) * total) --end;
  return {begin, end};
}

// The square roots of the columns' weights: each body point's spread over the phrase (its position columns'
// standard deviations, root mean square) over the mean spread, to the exponent, normalised to a mean of 1.
Eigen::VectorXf active_limb_scale(std::span<const float> rows, int columns, const std::vector<int>& points,
                                  const std::vector<bool>& is_position, double exponent) {
  Eigen::VectorXf scale = Eigen::VectorXf::Ones(columns);
  const int frames = static_cast<int>(rows.size() / columns);
  if (!(exponent > 0.0) || frames < 2) return scale;
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(rows.data(), frames,
                                                                                                  columns);
  const Eigen::RowVectorXf mean = m.colwise().mean();
  const Eigen::RowVectorXf variance = (m.rowwise() - mean).colwise().squaredNorm() / static_cast<float>(frames);
  std::vector<double> spread(kPoseFeaturePointCount, 0.0);
  for (int c = 0; c < columns; ++c) {
    if (is_position[c]) spread[points[c]] += variance[c];
  }
  double mean_spread = 0.0;
  for (double& value : spread) mean_spread += (value = std::sqrt(value)) / kPoseFeaturePointCount;
  if (!(mean_spread > 1e-9)) return scale;
  std::vector<double> weight(kPoseFeaturePointCount);
  double mean_weight = 0.0;
  for (int p = 0; p < kPoseFeaturePointCount; ++p) {
    weight[p] = std::pow(spread[p] / mean_spread, exponent);
    mean_weight += weight[p] / kPoseFeaturePointCount;
  }
  for (int c = 0; c < columns; ++c) {
    if (points[c] >= 0) scale[c] = static_cast<float>(std::sqrt(weight[points[c]] / mean_weight));
  }
  return scale;
}

// The phrase's rows mirrored (left and right exchanged): back to raw features, mirrored, normalised again.
std::vector<float> mirrored_rows(const PoseIndex& index, std::span<const float> phrase) {
  const PoseNormalisation& normalisation = index.normalisation();
  const size_t columns = normalisation.offsets.size();
  std::vector<float> raw(phrase.begin(), phrase.end());
  for (size_t i = 0; i < raw.size(); ++i) {
    raw[i] = raw[i] * normalisation.scales[i % columns] + normalisation.offsets[i % columns];
  }
  pose_features_mirror(raw, index.info().features);
  pose_normalisation_apply(normalisation, raw);
  return raw;
}

PreparedPhrase prepare_phrase(const PoseIndex& index, std::span<const float> phrase, const ClipQueryOptions& options,
                              bool mirrored) {
  const PoseFeatureOptions& feature_options = index.info().features;
  const int columns = index.features().feature_count;
  const std::vector<int> points = pose_feature_points(feature_options);
  const std::vector<PoseFeatureGroup> groups = pose_feature_groups(feature_options);
  std::vector<bool> is_position(columns, false);
  for (int c = 0; c < columns && c < static_cast<int>(groups.size()); ++c) {
    is_position[c] = groups[c] == PoseFeatureGroup::Positions;
  }
  PreparedPhrase prepared;
  prepared.mirrored = mirrored;
  const auto [begin, end] = moving_frames(phrase, columns, is_position, options.still_end_fraction);
  const std::span<const float> kept =
      phrase.subspan(static_cast<size_t>(begin) * columns, static_cast<size_t>(end - begin) * columns);
  prepared.rows = mirrored ? mirrored_rows(index, kept) : std::vector<float>(kept.begin(), kept.end());
  prepared.frames = end - begin;
  prepared.head_frames = begin;
  prepared.tail_frames = static_cast<int>(phrase.size() / columns) - end;
  prepared.column_scale = active_limb_scale(prepared.rows, columns, points, is_position, options.active_limb_exponent);
  prepared.weighted_rows = prepared.rows;
  for (size_t i = 0; i < prepared.weighted_rows.size(); ++i)
    prepared.weighted_rows[i] *= prepared.column_scale[i % columns];
  return prepared;
}

// A take's rows seen every `stride` frames, multiplied by the columns' scale: what a phrase is compared with.
std::vector<float> take_steps(const PoseFeatureMatrix& features, const PoseTakeRows& take, int stride,
                              const Eigen::VectorXf& column_scale) {
  const int columns = features.feature_count;
  const int steps = (take.frame_count - 1) / stride + 1;
  std::vector<float> rows(static_cast<size_t>(steps) * columns);
  for (int j = 0; j < steps; ++j) {
    Eigen::Map<Eigen::VectorXf>(rows.data() + static_cast<size_t>(j) * columns, columns) =
        ConstRow(features.row(take.first_row + j * stride), columns).cwiseProduct(column_scale);
  }
  return rows;
}

// Subsequence DTW of the phrase (n rows) against a longer sequence of rows (`steps`): the match may start anywhere
// in [start_lo, start_hi] (in steps), and at each phrase row i the matched length so far must lie within
// [i / ratio - band, i * ratio + band]. Returns the span whose cost per unit of path weight is least.
SpanCost subsequence_dtw(std::span<const float> phrase, std::span<const float> steps, int columns, int start_lo,
                         int start_hi, double ratio, int band) {
  const int n = static_cast<int>(phrase.size() / columns);
  const int long_steps = static_cast<int>(steps.size() / columns);
  const int min_span = std::max(2, static_cast<int>(std::floor(n / ratio)));
  const int max_span = static_cast<int>(std::ceil(n * ratio));
  // A start later than this leaves no room before the sequence ends for the shortest span allowed. Such a start
  // must not be admitted: a cell keeps only its cheapest path, and a cheap path from a start that cannot finish
  // would displace one from an earlier start that can (in a take hardly longer than the phrase every path died).
  start_hi = std::min(start_hi, long_steps - min_span);
  if (start_hi < start_lo) return {};
  const int j_begin = start_lo;
  const int j_end = std::min(long_steps, start_hi + max_span + band);
  const int width = j_end - j_begin;
  SpanCost best;
  if (width <= 0) return best;
  std::vector<float> previous(width, kInfinity), current(width, kInfinity);
  std::vector<int> previous_start(width, 0), current_start(width, 0);
  auto cost = [&](int i, int j) {
    const ConstRow a(phrase.data() + static_cast<size_t>(i) * columns, columns);
    const ConstRow b(steps.data() + static_cast<size_t>(j) * columns, columns);
    return (a - b).norm();
  };
  auto in_band = [&](int i, int j, int start) {
    const int length = j - start;
    return length >= i / ratio - band && length <= i * ratio + band;
  };
  for (int i = 0; i < n; ++i) {
    std::fill(current.begin(), current.end(), kInfinity);
    const int lo = std::max(j_begin, start_lo + static_cast<int>(std::floor(i / ratio)) - band);
    const int hi = std::min(j_end - 1, start_hi + static_cast<int>(std::ceil(i * ratio)) + band);
    for (int j = lo; j <= hi; ++j) {
      const int x = j - j_begin;
      float value = kInfinity;
      int start = 0;
      auto consider = [&](float candidate, int candidate_start) {
        if (candidate < value && in_band(i, j, candidate_start)) {
          value = candidate;
          start = candidate_start;
        }
      };
      const float c = cost(i, j);
      if (i == 0) {
        if (j >= start_lo && j <= start_hi) consider(2.0f * c, j);
      } else {
        if (x > 0) consider(previous[x - 1] + 2.0f * c, previous_start[x - 1]);
        consider(previous[x] + c, previous_start[x]);
      }
      if (x > 0) consider(current[x - 1] + c, current_start[x - 1]);
      current[x] = value;
      current_start[x] = start;
    }
    std::swap(previous, current);
    std::swap(previous_start, current_start);
  }
  for (int x = 0; x < width; ++x) {
    if (!std::isfinite(previous[x])) continue;
    const int j = j_begin + x;
    const int span = j - previous_start[x] + 1;
    if (span < min_span || span > max_span) continue;
    const float distance = previous[x] / static_cast<float>(n + span);
    if (distance < best.distance) best = {previous_start[x], j + 1, distance};
  }
  return best;
}

using RegionsByTake = std::map<int64_t, std::vector<Region>>;

// Seeds: where do the anchors' poses occur? Each occurrence puts the match's start in an interval (the anchor may
// be reached faster or slower than in the phrase); the intervals of one take are merged into regions.
Result<RegionsByTake> seed_regions(const PoseIndex& index, const PreparedPhrase& phrase, double frame_rate,
                                   const ClipQueryOptions& options) {
  const PoseFeatureMatrix& features = index.features();
  const int columns = features.feature_count;
  const double ratio = options.max_speed_ratio;
  const double phrase_s = (phrase.frames - 1) / frame_rate;
  const int anchors = std::clamp(options.anchor_count, 1, phrase.frames);
  RegionsByTake regions_by_take;
  PoseQueryOptions seed_options;
  seed_options.suppression_window_s = options.seed_window_s;
  seed_options.exclude_take_id = options.exclude_take_id;
  for (int a = 0; a < anchors; ++a) {
    const int anchor = anchors == 1 ? 0 : static_cast<int>(std::lround(a * (phrase.frames - 1.0) / (anchors - 1)));
    const double anchor_s = anchor / frame_rate;
    const std::span<const float> pose(phrase.rows.data() + static_cast<size_t>(anchor) * columns, columns);
    std::vector<PoseMatch> seeds;
    for (const auto& [grouping, k] : {std::pair{PoseGrouping::None, options.seeds_per_anchor},
                                      std::pair{PoseGrouping::Take, options.seed_takes_per_anchor}}) {
      if (k <= 0) continue;
      seed_options.k = k;
      seed_options.grouping = grouping;
      MW_ASSIGN_OR_RETURN(std::vector<PoseMatch> found, index.query(pose, seed_options));
      seeds.insert(seeds.end(), found.begin(), found.end());
    }
    for (const PoseMatch& seed : seeds) {
      const PoseTakeRows* take = features.find_take(seed.take_id);
      const double rate = take->frame_rate;
      const double slack_s = options.band_fraction * phrase_s * ratio;
      const double lo_s = seed.time_s - anchor_s * ratio - slack_s;
      const double hi_s = seed.time_s - anchor_s / ratio + slack_s;
      const int lo = std::clamp(static_cast<int>(std::floor(lo_s * rate)), 0, take->frame_count - 1);
      const int hi = std::clamp(static_cast<int>(std::ceil(hi_s * rate)), 0, take->frame_count - 1);
      regions_by_take[seed.take_id].push_back({lo, hi});
    }
  }
  for (auto& [take_id, regions] : regions_by_take) {
    std::sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) { return a.start_lo < b.start_lo; });
    std::vector<Region> merged;
    for (const Region& region : regions) {
      if (!merged.empty() && region.start_lo <= merged.back().start_hi + 1) {
        merged.back().start_hi = std::max(merged.back().start_hi, region.start_hi);
      } else {
        merged.push_back(region);
      }
    }
    regions = std::move(merged);
  }
  return regions_by_take;
}

// Verification: banded subsequence DTW over each region at each take's own rate (the phrase resampled to it).
void verify_regions(const PoseIndex& index, const PreparedPhrase& phrase, double frame_rate,
                    const RegionsByTake& regions_by_take, const ClipQueryOptions& options,
                    std::vector<ClipMatch>& matches) {
  const PoseFeatureMatrix& features = index.features();
  const int columns = features.feature_count;
  const double phrase_s = (phrase.frames - 1) / frame_rate;
  std::map<double, std::vector<float>> phrase_at_rate;
  for (const auto& [take_id, regions] : regions_by_take) {
    const PoseTakeRows* take = features.find_take(take_id);
    const double phrase_frames_at_rate = phrase_s * take->frame_rate + 1.0;
    const int stride = std::max(1, static_cast<int>(std::ceil(phrase_frames_at_rate / options.max_dtw_frames)));
    const double step_rate = take->frame_rate / stride;
    auto cached = phrase_at_rate.find(step_rate);
    if (cached == phrase_at_rate.end()) {
      cached =
          phrase_at_rate.emplace(step_rate, resample_rows(phrase.weighted_rows, columns, frame_rate, step_rate)).first;
    }
    const std::vector<float>& steps = cached->second;
    const int n = static_cast<int>(steps.size() / columns);
    const std::vector<float> take_rows = take_steps(features, *take, stride, phrase.column_scale);
    const int take_n = static_cast<int>(take_rows.size() / columns);
    if (take_n < std::max(2.0, std::floor(n / options.max_speed_ratio))) {
      // The whole take is shorter than any match may be: the take is compared with its best span of the phrase.
      const int band = std::max(2, static_cast<int>(std::lround(options.band_fraction * take_n)));
      const SpanCost span = subsequence_dtw(take_rows, steps, columns, 0, n - 1, options.max_speed_ratio, band);
      if (std::isfinite(span.distance))
        matches.push_back({take_id, 0, take->frame_count, span.distance, phrase.mirrored});
      continue;
    }
    const int band = std::max(2, static_cast<int>(std::lround(options.band_fraction * n)));
    for (const Region& region : regions) {
      const SpanCost span = subsequence_dtw(steps, take_rows, columns, region.start_lo / stride,
                                            region.start_hi / stride, options.max_speed_ratio, band);
      if (!std::isfinite(span.distance)) continue;
      // The span the whole phrase covers: the still ends left out, at the speed the kept frames were matched at.
      const int begin = span.begin * stride;
      const int end = std::min(take->frame_count, (span.end - 1) * stride + 1);
      const double speed =
          phrase.frames > 1 ? (end - begin - 1.0) / take->frame_rate * frame_rate / (phrase.frames - 1.0) : 1.0;
      const double to_take = speed * take->frame_rate / frame_rate;
      matches.push_back({take_id, std::max(0, begin - static_cast<int>(std::lround(phrase.head_frames * to_take))),
                         std::min(take->frame_count, end + static_cast<int>(std::lround(phrase.tail_frames * to_take))),
                         span.distance, phrase.mirrored});
    }
  }
}

// The k best of the matches, best first, leaving out those that overlap a better one of the same take.
std::vector<ClipMatch> distinct_matches(std::vector<ClipMatch> matches, const ClipQueryOptions& options) {
  std::sort(matches.begin(), matches.end(), [](const ClipMatch& a, const ClipMatch& b) {
    if (a.distance != b.distance) return a.distance < b.distance;
    if (a.take_id != b.take_id) return a.take_id < b.take_id;
    return a.begin_frame != b.begin_frame ? a.begin_frame < b.begin_frame : a.mirrored < b.mirrored;
  });
  std::vector<ClipMatch> distinct;
  for (const ClipMatch& match : matches) {
    bool same = false;
    for (const ClipMatch& kept : distinct) {
      if (kept.take_id != match.take_id) continue;
      const int overlap = std::min(kept.end_frame, match.end_frame) - std::max(kept.begin_frame, match.begin_frame);
      const int shorter = std::min(kept.end_frame - kept.begin_frame, match.end_frame - match.begin_frame);
      if (options.one_per_take || overlap > options.max_overlap * shorter) {
        same = true;
        break;
      }
    }
    if (same) continue;
    distinct.push_back(match);
    if (static_cast<int>(distinct.size()) == options.k) break;
  }
  return distinct;
}

}  // namespace

float window_distance_dtw(std::span<const float> a, std::span<const float> b, int columns, int band_frames) {
  if (columns <= 0) return kInfinity;
  const int n = static_cast<int>(a.size() / columns);
  const int m = static_cast<int>(b.size() / columns);
  if (n == 0 || m == 0) return kInfinity;
  std::vector<float> previous(m, kInfinity), current(m, kInfinity);
  auto diagonal = [&](int i) { return n == 1 ? 0.0 : static_cast<double>(i) * (m - 1) / (n - 1); };
  for (int i = 0; i < n; ++i) {
    std::fill(current.begin(), current.end(), kInfinity);
    const int lo = std::max(0, static_cast<int>(std::floor(diagonal(i))) - band_frames);
    const int hi = std::min(m - 1, static_cast<int>(std::ceil(diagonal(i))) + band_frames);
    for (int j = lo; j <= hi; ++j) {
      const float c = (ConstRow(a.data() + static_cast<size_t>(i) * columns, columns) -
                       ConstRow(b.data() + static_cast<size_t>(j) * columns, columns))
                          .norm();
      float value = kInfinity;
      if (i == 0 && j == 0) value = 2.0f * c;
      if (i > 0 && j > 0) value = std::min(value, previous[j - 1] + 2.0f * c);
      if (i > 0) value = std::min(value, previous[j] + c);
      if (j > 0) value = std::min(value, current[j - 1] + c);
      current[j] = value;
    }
    std::swap(previous, current);
  }
  return previous[m - 1] / static_cast<float>(n + m);
}

Result<std::vector<ClipMatch>> pose_index_query_clip(const PoseIndex& index, std::span<const float> phrase,
                                                     double frame_rate, const ClipQueryOptions& options) {
  const PoseFeatureMatrix& features = index.features();
  const int columns = features.feature_count;
  if (options.k <= 0) return Error{"k must be at least 1"};
  if (!(options.max_speed_ratio >= 1.0)) return Error{"the speed ratio must be at least 1"};
  if (!(frame_rate > 0.0)) return Error{"the phrase's frame rate must be positive"};
  if (!(options.still_end_fraction >= 0.0 && options.still_end_fraction < 0.5)) {
    return Error{"the share of the still ends must lie in [0, 0.5)"};
  }
  if (!(options.active_limb_exponent >= 0.0)) return Error{"the active-limb exponent must not be negative"};
  if (columns == 0 || phrase.size() % columns != 0) {
    return Error{"the phrase's features are not [frames x " + std::to_string(columns) + "]"};
  }
  if (phrase.size() / columns < 2) return Error{"a phrase needs at least 2 frames"};
  std::vector<ClipMatch> matches;
  if (features.row_count() == 0) return matches;
  for (const bool mirrored : {false, true}) {
    if (mirrored && !options.mirrored) continue;
    const PreparedPhrase prepared = prepare_phrase(index, phrase, options, mirrored);
    MW_ASSIGN_OR_RETURN(const RegionsByTake regions, seed_regions(index, prepared, frame_rate, options));
    verify_regions(index, prepared, frame_rate, regions, options, matches);
  }
  return distinct_matches(std::move(matches), options);
}

}  // namespace mw

// Pose-index benchmark: FLANN's approximate nearest neighbours against the exact brute-force scan, over a feature
// matrix of at least a million frames made from the real takes in data/ and ../shared/data (augmented by
// mirroring, heading rotation and resampling). One run reports, for 1,000 queries per query set: recall@10
// against the exact answer, milliseconds per query, build time, index size and the speed-up over brute force.
// It reports; it never asserts. docs/pose-index.md records the figures and the parameters chosen from them.
//
//   pose_index_bench [--frames N] [--queries N] [--quick] [--autotuned] [--only NAME]
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "index/pose_features.h"
#include "index/pose_index.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace mw {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct BenchOptions {
  int target_frames = 1'000'000;
  int queries = 1000;
  bool quick = false;      // fewer configurations
  bool autotuned = false;  // also FLANN's autotuning (slow)
  std::string only;        // only configurations whose name contains this
};

struct SourceTake {
  std::string name;
  ParsedMotion parsed;
  JointRoleMap roles;
  double body_length_m = 0.0;
};

// FNV-1a of the bytes: the same file in data/ and ../shared/data is read once.
uint64_t content_hash(const std::string& bytes) {
  uint64_t hash = 1469598103934665603ull;
  for (const unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  return hash ^ bytes.size();
}

std::vector<SourceTake> load_takes(const std::vector<std::filesystem::path>& roots) {
  std::vector<std::filesystem::path> files;
  for (const auto& root : roots) {
    std::error_code error;
    if (!std::filesystem::is_directory(root, error)) {
      std::printf("  (no folder %s: skipped)\n", root.c_str());
      continue;
    }
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root, error)) {
      const std::string extension = entry.path().extension().string();
      if (entry.is_regular_file() && (extension == ".bvh" || extension == ".amc")) files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    return a.filename() != b.filename() ? a.filename() < b.filename() : a < b;
  });
  std::set<uint64_t> seen;
  std::vector<SourceTake> takes;
  for (const auto& path : files) {
    auto bytes = read_file_bytes(path);
    if (!bytes || !seen.insert(content_hash(*bytes)).second) continue;
    auto parsed = read_skeleton_motion(path);
    if (!parsed) {
      std::printf("  left out %s: %s\n", path.filename().c_str(), parsed.error().message.c_str());
      continue;
    }
    SourceTake take{path.filename().string(), std::move(*parsed), {}, 0.0};
    take.roles = map_joint_roles(take.parsed.skeleton);
    if (const std::string missing = pose_feature_missing_roles(take.roles); !missing.empty()) {
      std::printf("  left out %s: %s\n", take.name.c_str(), missing.c_str());
      continue;
    }
    take.body_length_m = pose_feature_body_length_m(take.parsed.skeleton, take.roles);
    takes.push_back(std::move(take));
  }
  return takes;
}

// A copy of a take: resampled to rate_factor x its frame rate, turned about +Y, moved, and maybe mirrored.
struct Variant {
  bool mirrored = false;
  double rate_factor = 1.0;
  float heading_rad = 0.0f;
};

Result<std::vector<float>> variant_features(const SourceTake& take, const Variant& variant,
                                            const PoseFeatureOptions& options, double* frame_rate) {
  const Motion* motion = &take.parsed.motion;
  Motion resampled;
  if (variant.rate_factor != 1.0) {
    auto made = resample(take.parsed.motion, take.parsed.motion.frame_rate * variant.rate_factor);
    if (!made) return made.error();
    resampled = std::move(*made);
    motion = &resampled;
  }
  *frame_rate = motion->frame_rate;
  std::vector<float> positions = global_positions(take.parsed.skeleton, *motion);
  const float c = std::cos(variant.heading_rad), s = std::sin(variant.heading_rad);
  for (size_t i = 0; i < positions.size(); i += 3) {
    const float x = positions[i], z = positions[i + 2];
    positions[i] = c * x + s * z + 1.5f;
    positions[i + 2] = -s * x + c * z - 0.5f;
    if (variant.mirrored) positions[i] = -positions[i];
  }
  const JointRoleMap roles = variant.mirrored ? joint_roles_mirrored(take.roles) : take.roles;
  return pose_features_from_positions(positions, take.parsed.skeleton.joint_count(), motion->frame_rate, roles,
                                      take.body_length_m, options);
}

// Brute force as a tuned scan would do it: |x|^2 - 2 x.q from precomputed row norms, one matrix-vector product.
struct GemvScan {
  Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> matrix;
  Eigen::VectorXf norms;
  explicit GemvScan(const PoseFeatureMatrix& features)
      : matrix(features.values.data(), features.row_count(), features.feature_count),
        norms(matrix.rowwise().squaredNorm()) {}
  std::vector<int> nearest(std::span<const float> query, int k) const {
    const Eigen::Map<const Eigen::VectorXf> q(query.data(), static_cast<Eigen::Index>(query.size()));
    const Eigen::VectorXf d = norms - 2.0f * (matrix * q);
    std::vector<int> order(d.size());
    for (int i = 0; i < static_cast<int>(order.size()); ++i) order[i] = i;
    std::nth_element(order.begin(), order.begin() + (k - 1), order.end(), [&](int a, int b) { return d[a] < d[b]; });
    order.resize(k);
    return order;
  }
};

struct QuerySet {
  std::string name;
  std::vector<std::vector<float>> queries;        // normalised
  std::vector<std::vector<PoseNeighbour>> truth;  // exact 10 nearest
  double exact_ms = 0.0;                          // the library's exact scan, per query
  double gemv_ms = 0.0;                           // the tuned scan, per query
};

constexpr int kK = 10;

// Recall@10 with ties: a returned row counts when it is among the exact ten or no farther than the tenth.
double recall_at_10(const std::vector<PoseNeighbour>& found, const std::vector<PoseNeighbour>& truth) {
  std::set<int> rows;
  for (const PoseNeighbour& n : truth) rows.insert(n.row);
  const float tenth = truth.back().distance;
  int hits = 0;
  for (const PoseNeighbour& n : found) hits += rows.count(n.row) || n.distance <= tenth * (1.0f + 1e-6f) + 1e-7f;
  return static_cast<double>(std::min(hits, kK)) / kK;
}

struct Row {
  std::string config;
  int checks = 0;
  double build_s = 0.0;
  double flann_mb = 0.0;
  double file_mb = 0.0;
  bool defaults = false;                                    // the library's default parameters
  std::map<std::string, std::pair<double, double>> by_set;  // set -> (recall, ms per query)
};

int run(const BenchOptions& options) {
  std::printf("Pose index benchmark (FLANN %s)\n", "1.9.2");
  const auto start = Clock::now();
  std::vector<SourceTake> takes =
      load_takes({std::filesystem::path(MW_SOURCE_DIR) / "data", std::filesystem::path(MW_BENCH_SHARED_DATA_DIR)});
  size_t base_frames = 0;
  for (const SourceTake& take : takes) base_frames += take.parsed.motion.frame_count;
  std::printf("real takes: %zu distinct (%zu frames) in %.1f s\n", takes.size(), base_frames, seconds_since(start));
  if (takes.size() < 2) {
    std::printf("not enough takes to benchmark\n");
    return 1;
  }
  // Every eighth take is held out of the index: its frames are the "new performance" queries.
  std::vector<const SourceTake*> indexed, held_out;
  for (size_t t = 0; t < takes.size(); ++t) (t % 8 == 7 ? held_out : indexed).push_back(&takes[t]);
  std::printf("indexed takes: %zu, held out for queries: %zu (", indexed.size(), held_out.size());
  for (const SourceTake* take : held_out) std::printf(" %s", take->name.c_str());
  std::printf(" )\n");

  // Augmentation: each round adds every indexed take once more, at another frame rate and heading, every other
  // round mirrored, until the matrix holds the target number of frames.
  const PoseFeatureOptions feature_options;
  const double rate_factors[] = {1.0,  0.8,  1.25, 0.9, 1.1, 1.5, 0.7, 1.2, 0.85, 1.35, 1.05, 1.6, 0.75,
                                 1.15, 1.45, 0.95, 1.8, 2.0, 1.3, 1.7, 0.6, 2.2,  1.4,  0.65, 1.9, 2.4};
  PoseFeatureMatrix matrix;
  matrix.feature_count = pose_feature_count(feature_options);
  const auto augment_start = Clock::now();
  int64_t take_id = 1;
  int rounds = 0;
  for (int round = 0; matrix.row_count() < options.target_frames; ++round, ++rounds) {
    const Variant variant{round % 2 == 1, rate_factors[(round / 2) % std::size(rate_factors)],
                          static_cast<float>(round * 0.7)};
    for (const SourceTake* take : indexed) {
      double rate = 0.0;
      auto features = variant_features(*take, variant, feature_options, &rate);
      if (!features) continue;
      std::string name =
          take->name + (variant.mirrored ? " mirrored" : "") + " x" + std::to_string(variant.rate_factor);
      (void)pose_feature_matrix_append(matrix, take_id++, std::move(name), rate, *features);
    }
  }
  std::printf("feature matrix: %d frames x %d features (%.0f MB) from %d augmentation rounds in %.1f s\n",
              matrix.row_count(), matrix.feature_count, matrix.values.size() * 4 / 1e6, rounds,
              seconds_since(augment_start));

  // The exact reference: a linear index (no FLANN) normalises like every other and scans every row.
  auto reference = PoseIndex::build(matrix, {}, feature_options, PoseIndexParams{PoseIndexAlgorithm::Linear});
  if (!reference) {
    std::printf("reference: %s\n", reference.error().message.c_str());
    return 1;
  }
  const GemvScan gemv(reference->features());

  std::mt19937 random(2024);
  std::vector<QuerySet> sets(2);
  sets[0].name = "library frames";  // `query pose --take ID --frame N`: the frame itself is in the index
  sets[1].name = "held-out takes";  // `query pose --file`: a performance the index has never seen
  for (int q = 0; q < options.queries; ++q) {
    const int row = std::uniform_int_distribution<int>(0, reference->info().row_count - 1)(random);
    const float* values = reference->features().row(row);
    sets[0].queries.emplace_back(values, values + matrix.feature_count);
  }
  if (!held_out.empty()) {
    std::vector<std::vector<float>> held_features;
    for (int v = 0; v < 6; ++v) {
      for (const SourceTake* take : held_out) {
        const Variant variant{v % 2 == 1, 0.8 + 0.09 * v, 0.3f + v};
        double rate = 0.0;
        auto raw = variant_features(*take, variant, feature_options, &rate);
        if (!raw) continue;
        auto normalised = reference->normalise(*raw);
        if (normalised) held_features.push_back(std::move(*normalised));
      }
    }
    for (int q = 0; q < options.queries && !held_features.empty(); ++q) {
      const auto& source = held_features[std::uniform_int_distribution<size_t>(0, held_features.size() - 1)(random)];
      const int frames = static_cast<int>(source.size() / matrix.feature_count);
      const int frame = std::uniform_int_distribution<int>(0, frames - 1)(random);
      sets[1].queries.emplace_back(source.begin() + frame * matrix.feature_count,
                                   source.begin() + (frame + 1) * matrix.feature_count);
    }
  } else {
    sets.pop_back();
  }

  // Ground truth: squared distances for 32 queries at a time as one matrix product (the matrix is read once per
  // block, not once per query), the 32 nearest by that, re-ranked by the exact distance.
  const auto truth_start = Clock::now();
  for (QuerySet& set : sets) {
    const int count = static_cast<int>(set.queries.size());
    set.truth.resize(count);
    constexpr int kBlock = 32;
    for (int first = 0; first < count; first += kBlock) {
      const int block = std::min(kBlock, count - first);
      Eigen::MatrixXf queries(matrix.feature_count, block);
      for (int b = 0; b < block; ++b) {
        queries.col(b) = Eigen::Map<const Eigen::VectorXf>(set.queries[first + b].data(), matrix.feature_count);
      }
      const Eigen::MatrixXf products = gemv.matrix * queries;  // [rows x block]
      for (int b = 0; b < block; ++b) {
        const Eigen::VectorXf d = gemv.norms - 2.0f * products.col(b);
        std::vector<int> order(d.size());
        for (int i = 0; i < static_cast<int>(order.size()); ++i) order[i] = i;
        std::nth_element(order.begin(), order.begin() + 31, order.end(), [&](int x, int y) { return d[x] < d[y]; });
        order.resize(32);
        const Eigen::Map<const Eigen::RowVectorXf> q(set.queries[first + b].data(), matrix.feature_count);
        std::vector<PoseNeighbour> nearest;
        for (const int r : order) {
          nearest.push_back(
              {r,
               (Eigen::Map<const Eigen::RowVectorXf>(reference->features().row(r), matrix.feature_count) - q).norm()});
        }
        std::sort(nearest.begin(), nearest.end(),
                  [](const PoseNeighbour& x, const PoseNeighbour& y) { return x.distance < y.distance; });
        nearest.resize(kK);
        set.truth[first + b] = std::move(nearest);
      }
    }
  }
  std::printf("exact ground truth for %zu queries in %.1f s\n", sets.size() * options.queries,
              seconds_since(truth_start));

  // Brute-force time per query: the library's exact scan and the tuned GEMV scan, the better of two passes over
  // 50 queries each (the machine is shared; the least disturbed pass is the fairer figure).
  for (QuerySet& set : sets) {
    const size_t timed = std::min<size_t>(set.queries.size(), 50);
    set.exact_ms = set.gemv_ms = 1e300;
    size_t agree = 0;
    for (int pass = 0; pass < 2; ++pass) {
      auto t0 = Clock::now();
      for (size_t q = 0; q < timed; ++q) {
        auto exact = reference->nearest_rows(set.queries[q], kK, 0, true);
        if (pass == 0) agree += static_cast<size_t>(recall_at_10(*exact, set.truth[q]) * kK + 0.5);
      }
      set.exact_ms = std::min(set.exact_ms, seconds_since(t0) * 1e3 / timed);
      t0 = Clock::now();
      for (size_t q = 0; q < timed; ++q) (void)gemv.nearest(set.queries[q], kK);
      set.gemv_ms = std::min(set.gemv_ms, seconds_since(t0) * 1e3 / timed);
    }
    std::printf(
        "brute force, %s: exact scan %.2f ms/query (agrees with the ground truth on %.1f%%), GEMV scan %.2f "
        "ms/query\n",
        set.name.c_str(), set.exact_ms, 100.0 * agree / (timed * kK), set.gemv_ms);
  }

  struct Config {
    std::string name;
    PoseIndexParams params;
    std::vector<int> checks;
  };
  std::vector<Config> configs;
  auto kdtree = [](int trees) {
    PoseIndexParams p;
    p.algorithm = PoseIndexAlgorithm::Kdtree;
    p.kdtree_trees = trees;
    return p;
  };
  auto kmeans = [](int branching, int iterations) {
    PoseIndexParams p;
    p.algorithm = PoseIndexAlgorithm::Kmeans;
    p.kmeans_branching = branching;
    p.kmeans_iterations = iterations;
    return p;
  };
  const std::vector<int> checks = {16, 32, 64, 128, 192, 256, 384, 512, 1024};
  const PoseIndexParams defaults;
  configs.push_back({"kmeans branching=8 iterations=5", kmeans(8, 5), checks});
  configs.push_back({"kdtree trees=4", kdtree(4), checks});
  if (!options.quick) {
    configs.push_back({"kdtree trees=8", kdtree(8), checks});
    configs.push_back({"kmeans branching=16 iterations=5", kmeans(16, 5), checks});
    configs.push_back({"kmeans branching=32 iterations=5", kmeans(32, 5), checks});
  }
  if (options.autotuned) {
    PoseIndexParams p;
    p.algorithm = PoseIndexAlgorithm::Autotuned;
    p.autotuned_target_precision = 0.95f;
    p.autotuned_sample_fraction = 0.01f;
    configs.push_back({"autotuned precision=0.95 sample=1%", p, {0}});
  }

  const std::filesystem::path scratch = std::filesystem::temp_directory_path() / "mw-pose-index-bench.poseindex";
  std::vector<Row> rows;
  std::optional<PoseIndex> standard;  // built with the library's default parameters
  for (const Config& config : configs) {
    if (!options.only.empty() && config.name.find(options.only) == std::string::npos) continue;
    auto built = PoseIndex::build(matrix, {}, feature_options, config.params);
    if (!built) {
      std::printf("%s: %s\n", config.name.c_str(), built.error().message.c_str());
      continue;
    }
    const auto save_start = Clock::now();
    double file_mb = 0.0, save_s = 0.0, load_s = 0.0;
    if (built->save(scratch)) {
      save_s = seconds_since(save_start);
      file_mb = std::filesystem::file_size(scratch) / 1e6;
      const auto load_start = Clock::now();
      const bool loaded = PoseIndex::load(scratch).ok();
      load_s = loaded ? seconds_since(load_start) : -1.0;
      std::filesystem::remove(scratch);
    }
    std::printf("\n%s%s: built in %.1f s, FLANN %.0f MB in memory, file %.0f MB (saved in %.1f s, loaded in %.1f s)\n",
                config.name.c_str(), built->info().tuned.empty() ? "" : (" -> " + built->info().tuned).c_str(),
                built->info().build_s, built->info().flann_memory_bytes / 1e6, file_mb, save_s, load_s);
    std::printf("  %7s", "checks");
    for (const QuerySet& set : sets) std::printf("  | %-16s recall@10  ms/query  speed-up", set.name.c_str());
    std::printf("\n");
    for (const int check : config.checks) {
      Row row{config.name, check, built->info().build_s, built->info().flann_memory_bytes / 1e6, file_mb, false, {}};
      std::printf("  %7d", check);
      for (const QuerySet& set : sets) {
        std::vector<std::vector<PoseNeighbour>> found(set.queries.size());
        double ms = 1e300;
        for (int pass = 0; pass < 2; ++pass) {
          const auto t0 = Clock::now();
          for (size_t q = 0; q < set.queries.size(); ++q) found[q] = *built->nearest_rows(set.queries[q], kK, check);
          ms = std::min(ms, seconds_since(t0) * 1e3 / set.queries.size());
        }
        double recall = 0.0;
        for (size_t q = 0; q < set.queries.size(); ++q) recall += recall_at_10(found[q], set.truth[q]);
        recall /= set.queries.size();
        row.by_set[set.name] = {recall, ms};
        std::printf("  | %-16s %9.3f %9.3f %8.1fx", "", recall, ms, std::min(set.exact_ms, set.gemv_ms) / ms);
      }
      std::printf("\n");
      rows.push_back(row);
    }
    const PoseIndexParams& p = config.params;
    const bool is_default = p.algorithm == defaults.algorithm && p.kdtree_trees == defaults.kdtree_trees &&
                            p.kmeans_branching == defaults.kmeans_branching &&
                            p.kmeans_iterations == defaults.kmeans_iterations;
    if (is_default) {
      for (Row& row : rows) row.defaults = row.config == config.name && row.checks == defaults.checks;
      standard.emplace(std::move(*built));
    }
  }

  // The cheapest configuration meeting the target on each query set.
  std::printf(
      "\nTarget: recall@10 >= 0.95 at <= 1 ms per query and >= 15x brute force (the faster of the two scans)\n");
  for (const QuerySet& set : sets) {
    const Row* best = nullptr;
    for (const Row& row : rows) {
      const auto [recall, ms] = row.by_set.at(set.name);
      if (recall >= 0.95 && (!best || ms < best->by_set.at(set.name).second)) best = &row;
    }
    if (!best) {
      std::printf("  %s: no configuration reached recall@10 0.95\n", set.name.c_str());
      continue;
    }
    const auto [recall, ms] = best->by_set.at(set.name);
    const double speedup = std::min(set.exact_ms, set.gemv_ms) / ms;
    std::printf(
        "  %s: %s, checks=%d: recall@10 %.3f, %.3f ms/query, %.0fx brute force (%.2f ms), build %.1f s, "
        "FLANN %.0f MB + features %.0f MB, file %.0f MB -> %s\n",
        set.name.c_str(), best->config.c_str(), best->checks, recall, ms, speedup, std::min(set.exact_ms, set.gemv_ms),
        best->build_s, best->flann_mb, matrix.values.size() * 4 / 1e6, best->file_mb,
        ms <= 1.0 && speedup >= 15.0 ? "meets the target" : "misses the target");
  }
  for (const Row& row : rows) {
    if (!row.defaults) continue;
    std::printf("  the library's defaults (%s, checks=%d):", row.config.c_str(), row.checks);
    for (const QuerySet& set : sets) {
      const auto [recall, ms] = row.by_set.at(set.name);
      std::printf("  %s recall@10 %.3f, %.3f ms/query, %.0fx;", set.name.c_str(), recall, ms,
                  std::min(set.exact_ms, set.gemv_ms) / ms);
    }
    std::printf("\n");
  }

  // Distinct moments, as `query pose` answers (k = 10, 0.5 s suppression): the default index against an exact scan.
  if (standard) {
    std::printf("\nquery pose as the command runs it (the default index; k=10, 0.5 s window), 200 queries per set\n");
    for (const QuerySet& set : sets) {
      const size_t count = std::min<size_t>(set.queries.size(), 200);
      double fast_s = 0.0, exact_s = 0.0, agree = 0.0;
      for (size_t q = 0; q < count; ++q) {
        PoseQueryOptions query;
        auto t0 = Clock::now();
        auto fast = standard->query(set.queries[q], query);
        fast_s += seconds_since(t0);
        query.exact = true;
        t0 = Clock::now();
        auto exact = reference->query(set.queries[q], query);
        exact_s += seconds_since(t0);
        std::set<std::pair<int64_t, int>> truth;
        for (const PoseMatch& m : *exact) truth.insert({m.take_id, m.frame});
        int same = 0;
        for (const PoseMatch& m : *fast) same += truth.count({m.take_id, m.frame}) ? 1 : 0;
        agree += static_cast<double>(same) / std::max<size_t>(1, exact->size());
      }
      std::printf("  %s: %.3f ms/query (exact scan: %.2f ms), %.1f%% of the exact distinct moments\n", set.name.c_str(),
                  fast_s * 1e3 / count, exact_s * 1e3 / count, 100.0 * agree / count);
    }
  }
  std::printf("\ntotal %.0f s\n", seconds_since(start));
  return 0;
}

}  // namespace
}  // namespace mw

int main(int argc, char** argv) {
  mw::BenchOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc) {
      options.target_frames = std::atoi(argv[++i]);
    } else if (arg == "--queries" && i + 1 < argc) {
      options.queries = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--quick") {
      options.quick = true;
    } else if (arg == "--autotuned") {
      options.autotuned = true;
    } else if (arg == "--only" && i + 1 < argc) {
      options.only = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: pose_index_bench [--frames N] [--queries N] [--quick] [--autotuned] [--only NAME]\n");
      return 2;
    }
  }
  return mw::run(options);
}

// Retrieval across styles: precision@5 and mean average precision of query by example clip on a labelled set of
// single-action takes (by default the Bandai Namco Research Motiondataset 1 takes in ../shared/data), for the
// default configuration and the variants it was chosen from. It reports; it never asserts. docs/pose-index.md
// records the figures.
//
//   clip_retrieval_bench [--folder DIR] [--only PART | --exact NAME] [--queries]
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "index/clip_retrieval.h"

namespace mw {
namespace {

struct NamedConfig {
  std::string name;
  std::function<void(ClipRetrievalConfig&)> change;
};

// The variants measured: the defaults, the previous defaults (before retrieval across styles was measured), each
// new option added alone to the previous defaults, and each removed alone from the defaults.
std::vector<NamedConfig> configurations() {
  const auto previous = [](ClipRetrievalConfig& c) {
    c.clip.max_speed_ratio = 1.5;
    c.clip.seed_takes_per_anchor = 0;
    c.clip.still_end_fraction = 0.0;
    c.clip.active_limb_exponent = 0.0;
  };
  const auto from_previous = [previous](std::function<void(ClipRetrievalConfig&)> change) {
    return [previous, change](ClipRetrievalConfig& c) {
      previous(c);
      change(c);
    };
  };
  return {
      {"defaults", [](ClipRetrievalConfig&) {}},
      {"previous defaults", previous},
      {"previous + speed ratio 3", from_previous([](ClipRetrievalConfig& c) { c.clip.max_speed_ratio = 3.0; })},
      {"previous + seed takes 24", from_previous([](ClipRetrievalConfig& c) { c.clip.seed_takes_per_anchor = 24; })},
      {"previous + still ends 0.05", from_previous([](ClipRetrievalConfig& c) { c.clip.still_end_fraction = 0.05; })},
      {"previous + active limbs 3", from_previous([](ClipRetrievalConfig& c) { c.clip.active_limb_exponent = 3.0; })},
      {"previous + mirrored", from_previous([](ClipRetrievalConfig& c) { c.clip.mirrored = true; })},
      {"last defaults (seed takes 16, active limbs 1)",
       [](ClipRetrievalConfig& c) {
         c.clip.seed_takes_per_anchor = 16;
         c.clip.active_limb_exponent = 1.0;
       }},
      {"defaults, speed ratio 1.5", [](ClipRetrievalConfig& c) { c.clip.max_speed_ratio = 1.5; }},
      {"defaults, speed ratio 2", [](ClipRetrievalConfig& c) { c.clip.max_speed_ratio = 2.0; }},
      {"defaults, no seed takes", [](ClipRetrievalConfig& c) { c.clip.seed_takes_per_anchor = 0; }},
      {"defaults, seed takes 8", [](ClipRetrievalConfig& c) { c.clip.seed_takes_per_anchor = 8; }},
      {"defaults, seed takes 16", [](ClipRetrievalConfig& c) { c.clip.seed_takes_per_anchor = 16; }},
      {"defaults, seed takes 32", [](ClipRetrievalConfig& c) { c.clip.seed_takes_per_anchor = 32; }},
      {"defaults, anchors 9", [](ClipRetrievalConfig& c) { c.clip.anchor_count = 9; }},
      {"defaults, still ends 0", [](ClipRetrievalConfig& c) { c.clip.still_end_fraction = 0.0; }},
      {"defaults, still ends 0.1", [](ClipRetrievalConfig& c) { c.clip.still_end_fraction = 0.1; }},
      {"defaults, active limbs 0", [](ClipRetrievalConfig& c) { c.clip.active_limb_exponent = 0.0; }},
      {"defaults, active limbs 1", [](ClipRetrievalConfig& c) { c.clip.active_limb_exponent = 1.0; }},
      {"defaults, active limbs 2", [](ClipRetrievalConfig& c) { c.clip.active_limb_exponent = 2.0; }},
      {"defaults, active limbs 4", [](ClipRetrievalConfig& c) { c.clip.active_limb_exponent = 4.0; }},
      {"defaults + mirrored", [](ClipRetrievalConfig& c) { c.clip.mirrored = true; }},
      {"defaults, band 0.05", [](ClipRetrievalConfig& c) { c.clip.band_fraction = 0.05; }},
      {"defaults, band 0.2", [](ClipRetrievalConfig& c) { c.clip.band_fraction = 0.2; }},
      {"defaults, no velocities", [](ClipRetrievalConfig& c) { c.features.velocities = false; }},
      {"defaults, velocity weight 0.25", [](ClipRetrievalConfig& c) { c.features.velocity_weight = 0.25f; }},
      {"defaults, velocity weight 1", [](ClipRetrievalConfig& c) { c.features.velocity_weight = 1.0f; }},
  };
}

void print_per_label(const ClipRetrievalScores& scores) {
  std::map<std::string, std::pair<double, double>> sums;
  std::map<std::string, int> counts;
  for (const ClipRetrievalQuery& query : scores.queries) {
    sums[query.label].first += query.precision_at_5;
    sums[query.label].second += query.average_precision;
    ++counts[query.label];
  }
  std::printf("   ");
  for (const auto& [label, sum] : sums) {
    std::printf(" content %s (%d): %.2f/%.2f", label.c_str(), counts[label], sum.first / counts[label],
                sum.second / counts[label]);
  }
  std::printf("\n");
}

int run(int argc, char** argv) {
  std::string folder = std::string(MW_BENCH_SHARED_DATA_DIR) + "/bvh/bandai-dataset1";
  std::string only;
  bool exact = false;
  bool per_query = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--folder") && i + 1 < argc) {
      folder = argv[++i];
    } else if ((!std::strcmp(argv[i], "--only") || !std::strcmp(argv[i], "--exact")) && i + 1 < argc) {
      exact = !std::strcmp(argv[i], "--exact");
      only = argv[++i];
    } else if (!std::strcmp(argv[i], "--queries")) {
      per_query = true;
    } else {
      std::fprintf(stderr, "usage: clip_retrieval_bench [--folder DIR] [--only PART | --exact NAME] [--queries]\n");
      return 1;
    }
  }
  auto takes = read_labelled_takes(folder);
  if (!takes) {
    std::fprintf(stderr, "clip_retrieval_bench: %s\n", takes.error().message.c_str());
    return 1;
  }
  std::printf("%zu labelled takes from %s\n", takes->size(), folder.c_str());
  std::printf("%-40s %8s %8s\n", "configuration", "P@5", "mAP");
  for (const NamedConfig& named : configurations()) {
    if (!only.empty() && (exact ? named.name != only : named.name.find(only) == std::string::npos)) continue;
    ClipRetrievalConfig config;
    named.change(config);
    auto scores = evaluate_clip_retrieval(*takes, config);
    if (!scores) {
      std::printf("%-40s failed: %s\n", named.name.c_str(), scores.error().message.c_str());
      continue;
    }
    std::printf("%-40s %8.3f %8.3f   (%zu queries; per query %.1f ms, %.1f ms of processor time)\n", named.name.c_str(),
                scores->precision_at_5, scores->mean_average_precision, scores->queries.size(),
                1e3 * scores->seconds_per_query, 1e3 * scores->cpu_seconds_per_query);
    print_per_label(*scores);
    if (!per_query) continue;
    for (const ClipRetrievalQuery& query : scores->queries) {
      if (query.average_precision == 1.0) continue;
      std::printf("    %-40s P@5 %.2f AP %.2f:", query.name.c_str(), query.precision_at_5, query.average_precision);
      for (const std::string& name : query.top) std::printf(" %s", name.c_str());
      std::printf("\n      ranks of the relevant takes:");
      for (const int rank : query.relevant_ranks) std::printf(" %d", rank);
      if (!query.never_ranked.empty()) std::printf("; never ranked:");
      for (const std::string& name : query.never_ranked) std::printf(" %s", name.c_str());
      std::printf("\n");
    }
  }
  return 0;
}

}  // namespace
}  // namespace mw

int main(int argc, char** argv) { return mw::run(argc, argv); }

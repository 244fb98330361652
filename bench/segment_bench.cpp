// Segmentation benchmark: frames per second of each method on a real take repeated to one hour, and the ratio
// to real time. Also runs a quarter of the length, so that the time ratio shows the methods are linear.
//
//   segment_bench [--take FILE.bvh|FILE.amc] [--hours H] [--rounds R] [--json FILE]
//
// Each round times, on the same long motion: the features (forward kinematics, heading frame, energy curve), the
// energy, ppca and partition methods on them. The median round is reported. docs/segmentation.md has
// the figures.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "motion/motion_file.h"
#include "segment/segment.h"

namespace {

using mw::bench::Clock;
using mw::bench::median;
using mw::bench::repeat_to;
using mw::bench::seconds_since;

constexpr mw::SegmentMethod kMethods[] = {mw::SegmentMethod::Energy, mw::SegmentMethod::Ppca,
                                          mw::SegmentMethod::Partition};
constexpr size_t kMethodCount = std::size(kMethods);

struct Timing {
  double features_s = 0;
  double method_s[kMethodCount] = {};
  size_t units[kMethodCount] = {};
};

Timing time_once(const mw::Skeleton& skeleton, const mw::Motion& motion) {
  Timing timing;
  auto start = Clock::now();
  auto signals = mw::body_signals(skeleton, motion);
  timing.features_s = seconds_since(start);
  if (!signals) {
    std::fprintf(stderr, "segment_bench: %s\n", signals.error().message.c_str());
    std::exit(1);
  }
  for (size_t m = 0; m < kMethodCount; ++m) {
    start = Clock::now();
    auto cut = mw::segment_signals(*signals, mw::default_segment_options(kMethods[m]));
    timing.method_s[m] = seconds_since(start);
    if (!cut) {
      std::fprintf(stderr, "segment_bench: %s\n", cut.error().message.c_str());
      std::exit(1);
    }
    timing.units[m] = cut->boundaries.size() + 1;
  }
  return timing;
}

std::string name_of(size_t m) { return std::string(mw::segment_method_name(kMethods[m])); }

}  // namespace

int main(int argc, char** argv) {
  std::string take_path = std::string(MW_SOURCE_DIR) + "/data/amc/cmu86/86_01.amc";
  double hours = 1.0;
  int rounds = 3;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "segment_bench: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--take") {
      take_path = value();
    } else if (arg == "--hours") {
      hours = std::atof(value().c_str());
    } else if (arg == "--rounds") {
      rounds = std::max(1, std::atoi(value().c_str()));
    } else if (arg == "--json") {
      json_path = value();
    } else {
      std::printf("usage: segment_bench [--take FILE] [--hours H] [--rounds R] [--json FILE]\n");
      return arg == "--help" ? 0 : 2;
    }
  }
  auto parsed = mw::read_skeleton_motion(take_path);
  if (!parsed) {
    std::fprintf(stderr, "segment_bench: %s\n", parsed.error().message.c_str());
    return 1;
  }
  const mw::Motion& take = parsed->motion;
  std::printf("take %s: %d frames at %.0f fps (%.1f s), %d joints; repeated to %.2f h\n", take_path.c_str(),
              take.frame_count, take.frame_rate, take.duration_s(), take.joint_count, hours);

  struct Row {
    double duration_s;
    int frames;
    Timing median;
  };
  std::vector<Row> rows;
  for (double fraction : {0.25, 1.0}) {
    const mw::Motion motion = repeat_to(take, hours * 3600.0 * fraction);
    std::vector<Timing> timings;
    for (int round = 0; round < rounds; ++round) timings.push_back(time_once(parsed->skeleton, motion));
    auto pick = [&](auto field) {
      std::vector<double> v;
      for (const Timing& t : timings) v.push_back(field(t));
      return median(v);
    };
    Timing m = timings.front();
    m.features_s = pick([](const Timing& t) { return t.features_s; });
    for (size_t k = 0; k < kMethodCount; ++k) m.method_s[k] = pick([k](const Timing& t) { return t.method_s[k]; });
    rows.push_back({motion.duration_s(), motion.frame_count, m});
  }

  std::printf("\n%10s %9s | %9s", "motion", "frames", "features");
  for (size_t k = 0; k < kMethodCount; ++k) std::printf(" | %-28s", (name_of(k) + " (features + method)").c_str());
  std::printf("\n");
  for (const Row& row : rows) {
    std::printf("%8.1f s %9d | %7.3f s", row.duration_s, row.frames, row.median.features_s);
    for (size_t k = 0; k < kMethodCount; ++k) {
      const double total = row.median.features_s + row.median.method_s[k];
      std::printf(" | %6.3f s %9.0f f/s x%-6.0f", total, row.frames / total, row.duration_s / total);
    }
    std::printf("\n");
  }
  const Row& quarter = rows[0];
  const Row& full = rows[1];
  std::printf("\nmethod alone on the full length:");
  for (size_t k = 0; k < kMethodCount; ++k) {
    std::printf(" %s %.3f s (%.0f frames/s)%s", name_of(k).c_str(), full.median.method_s[k],
                full.frames / full.median.method_s[k], k + 1 < kMethodCount ? "," : "\n");
  }
  std::printf("units on the full length:");
  for (size_t k = 0; k < kMethodCount; ++k) {
    std::printf(" %s %zu%s", name_of(k).c_str(), full.median.units[k], k + 1 < kMethodCount ? "," : "\n");
  }
  std::printf("time for 4x the frames: features x%.2f", full.median.features_s / quarter.median.features_s);
  for (size_t k = 0; k < kMethodCount; ++k) {
    std::printf(", %s x%.2f", name_of(k).c_str(), full.median.method_s[k] / quarter.median.method_s[k]);
  }
  std::printf(" (linear: x4)\n(x N: times faster than real time; median of %d rounds)\n", rounds);

  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\"take\":\"" << take_path << "\",\"frame_rate\":" << take.frame_rate << ",\"rounds\":" << rounds
        << ",\"runs\":[";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& row = rows[i];
      out << (i ? "," : "") << "{\"duration_s\":" << row.duration_s << ",\"frames\":" << row.frames
          << ",\"features_s\":" << row.median.features_s;
      for (size_t k = 0; k < kMethodCount; ++k) {
        out << ",\"" << name_of(k) << "_s\":" << row.median.method_s[k] << ",\"" << name_of(k)
            << "_units\":" << row.median.units[k];
      }
      out << "}";
    }
    out << "]}\n";
    if (!out) {
      std::fprintf(stderr, "segment_bench: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}

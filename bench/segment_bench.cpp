// Segmentation benchmark: frames per second of both methods on a real take repeated to one hour, and the ratio
// to real time. Also runs a quarter of the length, so that the time ratio shows the methods are linear.
//
//   segment_bench [--take FILE.bvh|FILE.amc] [--hours H] [--rounds R] [--json FILE]
//
// Each round times, on the same long motion: the features (forward kinematics, heading frame, energy curve), the
// energy method on them, and the ppca method on them. The median round is reported. docs/segmentation.md has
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

struct Timing {
  double features_s = 0;
  double energy_s = 0;
  double ppca_s = 0;
  size_t energy_units = 0;
  size_t ppca_units = 0;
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
  start = Clock::now();
  auto energy = mw::segment_signals(*signals, mw::default_segment_options(mw::SegmentMethod::Energy));
  timing.energy_s = seconds_since(start);
  start = Clock::now();
  auto ppca = mw::segment_signals(*signals, mw::default_segment_options(mw::SegmentMethod::Ppca));
  timing.ppca_s = seconds_since(start);
  if (!energy || !ppca) {
    std::fprintf(stderr, "segment_bench: segmentation failed\n");
    std::exit(1);
  }
  timing.energy_units = energy->boundaries.size() + 1;
  timing.ppca_units = ppca->boundaries.size() + 1;
  return timing;
}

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
  auto parsed = mw::read_motion_file(take_path);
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
    auto pick = [&](double Timing::*field) {
      std::vector<double> v;
      for (const Timing& t : timings) v.push_back(t.*field);
      return median(v);
    };
    Timing m = timings.front();
    m.features_s = pick(&Timing::features_s);
    m.energy_s = pick(&Timing::energy_s);
    m.ppca_s = pick(&Timing::ppca_s);
    rows.push_back({motion.duration_s(), motion.frame_count, m});
  }

  std::printf("\n%10s %9s | %9s | %-28s | %-28s\n", "motion", "frames", "features", "energy (features + method)",
              "ppca (features + method)");
  for (const Row& row : rows) {
    const double energy_total = row.median.features_s + row.median.energy_s;
    const double ppca_total = row.median.features_s + row.median.ppca_s;
    std::printf("%8.1f s %9d | %7.3f s | %6.3f s %9.0f f/s x%-6.0f | %6.3f s %9.0f f/s x%-6.0f\n", row.duration_s,
                row.frames, row.median.features_s, energy_total, row.frames / energy_total,
                row.duration_s / energy_total, ppca_total, row.frames / ppca_total, row.duration_s / ppca_total);
  }
  const Row& quarter = rows[0];
  const Row& full = rows[1];
  std::printf("\nmethod alone on the full length: energy %.3f s (%.0f frames/s), ppca %.3f s (%.0f frames/s)\n",
              full.median.energy_s, full.frames / full.median.energy_s, full.median.ppca_s,
              full.frames / full.median.ppca_s);
  std::printf("units on the full length: energy %zu, ppca %zu\n", full.median.energy_units, full.median.ppca_units);
  std::printf("time for 4x the frames: features x%.2f, energy x%.2f, ppca x%.2f (linear: x4)\n",
              full.median.features_s / quarter.median.features_s, full.median.energy_s / quarter.median.energy_s,
              full.median.ppca_s / quarter.median.ppca_s);
  std::printf("(x N: times faster than real time; median of %d rounds)\n", rounds);

  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\"take\":\"" << take_path << "\",\"frame_rate\":" << take.frame_rate << ",\"rounds\":" << rounds
        << ",\"runs\":[";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& row = rows[i];
      out << (i ? "," : "") << "{\"duration_s\":" << row.duration_s << ",\"frames\":" << row.frames
          << ",\"features_s\":" << row.median.features_s << ",\"energy_s\":" << row.median.energy_s
          << ",\"ppca_s\":" << row.median.ppca_s << ",\"energy_units\":" << row.median.energy_units
          << ",\"ppca_units\":" << row.median.ppca_units << "}";
    }
    out << "]}\n";
    if (!out) {
      std::fprintf(stderr, "segment_bench: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}

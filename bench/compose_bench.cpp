// Composition benchmark (issues 6 and 15), figures reported and never asserted:
//  1. Seam quality of each blend and policy (--join best) on the pairs of tests/compose/seam_pairs.h: five from
//     data/ and, when ../shared/data is there, the Bandai Namco pairs: velocity jump at the seam against the
//     sources' 95th percentile, foot sliding during the transition, root spin, joint-angle acceleration peak,
//     whether the frame count is the paper's; then the medians per blend, policy and set.
//  1b. The time of a whole composition of two clips of 10,000 frames with the defaults (target <= 0.5 s), wall and
//     CPU time, over --rounds N runs (median reported).
//  2. The best transition between two clips of 10,000 frames each: the coarse-to-fine scan against the naive scan
//     of the full window-distance matrix; the same answer, the time of each and their ratio (target <= 0.5 s and
//     >= 20x).
// Usage: compose_bench [--skip-naive] [--json] [--rounds N] [--only seams|long|search]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compose/composition.h"
#include "compose/seam_quality.h"
#include "compose/seam_report.h"
#include "compose/transition_search.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"
#include "tests/compose/seam_pairs.h"

namespace {

using Clock = std::chrono::steady_clock;
using mw::ParsedMotion;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

ParsedMotion load(const std::string& relative) {
  auto parsed = mw::read_skeleton_motion(std::string(MW_SOURCE_DIR) + "/data/" + relative);
  if (!parsed) {
    std::fprintf(stderr, "compose_bench: %s\n", parsed.error().message.c_str());
    std::exit(1);
  }
  return std::move(*parsed);
}

mw::Motion part(const mw::Motion& motion, int begin, int end) {
  return std::move(*mw::extract_frames(motion, begin, end));
}

// A take slowed down to exactly `frames` frames, kept at its frame rate: long real motion for the search.
mw::Motion stretched(const mw::Motion& motion, int frames) {
  // The resampled motion spans the same duration, (frame_count - 1) / frame_rate, with a frame or two to spare.
  const double rate = motion.frame_rate * (frames + 1.0) / (motion.frame_count - 1.0);
  auto resampled = mw::resample(motion, rate);
  if (!resampled || resampled->frame_count < frames) {
    std::fprintf(stderr, "compose_bench: cannot stretch the take to %d frames\n", frames);
    std::exit(1);
  }
  mw::Motion out = part(*resampled, 0, frames);
  out.frame_rate = motion.frame_rate;
  return out;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// The paper's frame count (section 6.4), from the join frames alone: add n + h + m, front and back n + m.
int paper_frame_count(const mw::JoinReport& join, int b_frames) {
  const int n = join.join.a_frame + 1, m = b_frames - join.join.b_frame;
  return join.layout.policy == mw::InterpolationPolicy::AddFrameMix ? n + join.layout.transition_frames + m : n + m;
}

struct Group {
  mw::TransitionBlend blend;
  mw::InterpolationPolicy policy;
  mw::seam_pairs::PairSet set;
  std::vector<mw::SeamQuality> seams;
  int paper_frames = 0;  // compositions whose frame count is the paper's
};

const char* set_name(mw::seam_pairs::PairSet set) { return set == mw::seam_pairs::PairSet::Data ? "data" : "bandai"; }

// One row per pair, blend and policy (--join best, the other settings the defaults), into its group.
nlohmann::ordered_json seam_row(const mw::seam_pairs::Pair& pair, Group& group) {
  mw::JoinSettings settings;  // join best, h = 1/4 s, S = 1 s, feet kept, root motion auto
  settings.policy = group.policy;
  settings.blend = group.blend;
  auto composition = mw::compose_clips(pair.a, pair.b, settings);
  if (!composition) {
    std::fprintf(stderr, "compose_bench: %s -> %s: %s\n", pair.a.name.c_str(), pair.b.name.c_str(),
                 composition.error().message.c_str());
    return nullptr;
  }
  const mw::JoinReport& report = composition->joins.front();
  const mw::SeamQuality seam =
      mw::measure_seam_quality(composition->skeleton, composition->motion, report.layout, pair.a.motion, pair.b.motion);
  group.seams.push_back(seam);
  const int paper_frames = paper_frame_count(report, pair.b.motion.frame_count);
  if (composition->motion.frame_count == paper_frames) ++group.paper_frames;
  std::printf("%-30s %-30s %-8s %-6s %9.3f %9.3f %7.2f %8.4f %8.4f %9.1e %10.1f %6d\n", pair.a.name.c_str(),
              pair.b.name.c_str(), std::string(mw::blend_name(group.blend)).c_str(),
              std::string(mw::policy_name(group.policy)).c_str(), seam.velocity_jump_m_s, seam.source_velocity_jump_m_s,
              seam.velocity_jump_ratio, seam.foot_sliding_m, seam.source_foot_sliding_m, seam.root_spin_rad,
              seam.joint_acceleration_peak_rad_s2, composition->motion.frame_count);
  nlohmann::ordered_json row = {{"a", pair.a.name},
                                {"b", pair.b.name},
                                {"blend", mw::blend_name(group.blend)},
                                {"policy", mw::policy_name(group.policy)},
                                {"frames", report.layout.transition_frames},
                                {"a_frame", report.join.a_frame},
                                {"b_frame", report.join.b_frame},
                                {"output_frames", composition->motion.frame_count},
                                {"paper_frames", paper_frames},
                                {"feet_kept", report.feet.feet_kept},
                                {"root_drop_m", report.feet.root_drop_m}};
  for (const mw::SeamField& field : mw::seam_report_fields(seam)) row[std::string(field.name)] = field.value;
  return row;
}

// The medians of every seam field over a group's pairs (targets: ratio <= 1.5, sliding <= sources' + 0.05 m,
// spin < 0.01 rad, every frame count the paper's).
nlohmann::ordered_json group_medians(const Group& group) {
  nlohmann::ordered_json out = {{"pairs", set_name(group.set)},
                                {"count", group.seams.size()},
                                {"blend", mw::blend_name(group.blend)},
                                {"policy", mw::policy_name(group.policy)},
                                {"paper_frame_counts", group.paper_frames}};
  const size_t fields = mw::seam_report_fields(group.seams.front()).size();
  for (size_t k = 0; k < fields; ++k) {
    std::vector<double> values;
    for (const mw::SeamQuality& seam : group.seams) values.push_back(mw::seam_report_fields(seam)[k].value);
    out[std::string(mw::seam_report_fields(group.seams.front())[k].name)] = median(values);
  }
  std::printf("medians, --join best: %-8s %-6s %-7s %5zu %6.2f %9.3f %9.3f %8.1e %10.1f %10.1f %6d/%zu\n",
              std::string(mw::blend_name(group.blend)).c_str(), std::string(mw::policy_name(group.policy)).c_str(),
              set_name(group.set), group.seams.size(), out["velocity_jump_ratio"].get<double>(),
              out["foot_sliding_m"].get<double>(), out["source_foot_sliding_m"].get<double>(),
              out["root_spin_rad"].get<double>(), out["joint_acceleration_peak_rad_s2"].get<double>(),
              out["source_joint_acceleration_p95_rad_s2"].get<double>(), group.paper_frames, group.seams.size());
  return out;
}

nlohmann::ordered_json seam_report() {
  auto pairs = mw::seam_pairs::load_pairs(std::filesystem::path(MW_SOURCE_DIR) / "data");
  if (!pairs) {
    std::fprintf(stderr, "compose_bench: %s\n", pairs.error().message.c_str());
    std::exit(1);
  }
  std::vector<Group> groups;
  for (auto blend : {mw::TransitionBlend::Linear, mw::TransitionBlend::Hermite, mw::TransitionBlend::Inertial}) {
    for (auto policy : {mw::InterpolationPolicy::AddFrameMix, mw::InterpolationPolicy::FrontFrameMix,
                        mw::InterpolationPolicy::BackFrameMix}) {
      for (auto set : {mw::seam_pairs::PairSet::Data, mw::seam_pairs::PairSet::Bandai})
        groups.push_back({blend, policy, set, {}});
    }
  }
  std::printf("%-30s %-30s %-8s %-6s %9s %9s %7s %8s %8s %9s %10s %6s\n", "A", "B", "blend", "policy", "jump m/s",
              "p95 m/s", "ratio", "slide m", "src m", "spin rad", "acc rad/s2", "frames");
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const mw::seam_pairs::Pair& pair : *pairs) {
    for (Group& group : groups) {
      if (group.set != pair.set) continue;
      if (nlohmann::ordered_json row = seam_row(pair, group); !row.is_null()) rows.push_back(std::move(row));
    }
  }
  std::printf("\nmedians, --join best: %-8s %-6s %-7s %5s %6s %9s %9s %8s %10s %10s %8s\n", "blend", "policy", "set",
              "pairs", "ratio", "slide m", "src m", "spin", "acc", "src acc", "paper");
  nlohmann::ordered_json medians = nlohmann::ordered_json::array();
  for (const Group& group : groups) {
    if (!group.seams.empty()) medians.push_back(group_medians(group));
  }
  return {{"rows", rows}, {"medians", medians}};
}

// The composition of two clips of 10,000 frames each with the default settings (best join in the last and first
// second, Ceres refinement, the default blend, feet kept, score generated and spliced): target within 0.5 s.
nlohmann::ordered_json long_composition_benchmark(int rounds) {
  constexpr int kFrames = 10000;
  const ParsedMotion salsa = load("amc/cmu86/86_01.amc");
  const mw::SourceClip a{"86_01 slowed", salsa.skeleton, stretched(salsa.motion, kFrames), {}};
  const mw::SourceClip b{
      "86_01[2000,4579) slowed", salsa.skeleton, stretched(part(salsa.motion, 2000, 4579), kFrames), {}};
  std::vector<double> wall, cpu;
  int output_frames = 0;
  for (int round = 0; round < rounds; ++round) {
    const auto start = Clock::now();
    const std::clock_t cpu_start = std::clock();
    auto composition = mw::compose_clips(a, b, {});
    cpu.push_back(double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    wall.push_back(seconds_since(start));
    if (!composition) {
      std::fprintf(stderr, "compose_bench: %s\n", composition.error().message.c_str());
      std::exit(1);
    }
    output_frames = composition->motion.frame_count;
    std::printf("composition of two %d-frame clips (defaults), round %d: %.3f s wall, %.3f s CPU, %d frames out\n",
                kFrames, round + 1, wall.back(), cpu.back(), output_frames);
  }
  std::printf("median of %d: %.3f s wall (%.2fx the 0.5 s target), %.3f s CPU (%.2fx)\n", rounds, median(wall),
              median(wall) / 0.5, median(cpu), median(cpu) / 0.5);
  return {{"frames", kFrames},
          {"rounds", rounds},
          {"wall_s", wall},
          {"cpu_s", cpu},
          {"median_wall_s", median(wall)},
          {"median_cpu_s", median(cpu)},
          {"output_frames", output_frames}};
}

nlohmann::ordered_json search_benchmark(bool run_naive) {
  constexpr int kFrames = 10000;
  const ParsedMotion salsa = load("amc/cmu86/86_01.amc"), hdm = load("amc/hdm05/HDM_bd_03-03_01_120.amc");
  const mw::Motion a = stretched(salsa.motion, kFrames), b = stretched(hdm.motion, kFrames);
  std::printf("\nsearch: A = 86_01 slowed to %d frames, B = HDM_bd_03-03_01 slowed to %d frames, %.0f fps\n",
              a.frame_count, b.frame_count, a.frame_rate);

  auto start = Clock::now();
  mw::WindowOptions window;
  window.joints = mw::comparison_joints(salsa.skeleton);
  const mw::WindowSampling sampling = mw::make_window_sampling(a.frame_rate, a.joint_count, window);
  const mw::WindowFeatures fa =
      mw::build_window_features(mw::global_positions(salsa.skeleton, a), a.frame_count, a.joint_count, sampling);
  const mw::WindowFeatures fb =
      mw::build_window_features(mw::global_positions(hdm.skeleton, b), b.frame_count, b.joint_count, sampling);
  const double features_s = seconds_since(start);
  const mw::TransitionSearchRange range{0, a.frame_count, 0, b.frame_count};

  mw::TransitionSearchOptions coarse;
  coarse.frame_rate = a.frame_rate;
  coarse.exhaustive_below = 0;
  start = Clock::now();
  auto fast = mw::find_transitions(fa, fb, range, coarse);
  const double fast_s = seconds_since(start);
  const mw::Transition& fast_best = fast->transitions.front();
  std::printf("features (%d points a window): %.3f s\n", sampling.point_count(), features_s);
  std::printf("coarse-to-fine: %.3f s, %lld pairs, best A %d B %d, distance %.6g m^2\n", fast_s,
              static_cast<long long>(fast->pairs_evaluated), fast_best.a_frame, fast_best.b_frame,
              fast_best.distance_m2);
  nlohmann::ordered_json out = {{"frames", kFrames},
                                {"window_points", sampling.point_count()},
                                {"features_s", features_s},
                                {"coarse_to_fine_s", fast_s},
                                {"coarse_to_fine_pairs", fast->pairs_evaluated},
                                {"coarse_to_fine_best", {fast_best.a_frame, fast_best.b_frame, fast_best.distance_m2}}};
  if (!run_naive) return out;

  mw::TransitionSearchOptions naive;
  naive.coarse_stride_frames = 1;
  start = Clock::now();
  auto full = mw::find_transitions(fa, fb, range, naive);
  const double naive_s = seconds_since(start);
  const mw::Transition& naive_best = full->transitions.front();
  const bool same = naive_best.a_frame == fast_best.a_frame && naive_best.b_frame == fast_best.b_frame;
  std::printf("naive full matrix: %.3f s, %lld pairs, best A %d B %d, distance %.6g m^2\n", naive_s,
              static_cast<long long>(full->pairs_evaluated), naive_best.a_frame, naive_best.b_frame,
              naive_best.distance_m2);
  std::printf("ratio %.1fx, same answer: %s\n", naive_s / fast_s, same ? "yes" : "NO");
  out["naive_s"] = naive_s;
  out["naive_pairs"] = full->pairs_evaluated;
  out["naive_best"] = {naive_best.a_frame, naive_best.b_frame, naive_best.distance_m2};
  out["ratio"] = naive_s / fast_s;
  out["same_answer"] = same;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool run_naive = true, json = false;
  int rounds = 1;
  std::string only;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--skip-naive") == 0) run_naive = false;
    if (std::strcmp(argv[k], "--json") == 0) json = true;
    if (std::strcmp(argv[k], "--rounds") == 0 && k + 1 < argc) rounds = std::max(1, std::atoi(argv[++k]));
    if (std::strcmp(argv[k], "--only") == 0 && k + 1 < argc) only = argv[++k];
  }
  nlohmann::ordered_json document;
  if (only.empty() || only == "seams") document["seams"] = seam_report();
  if (only.empty() || only == "long") document["long_composition"] = long_composition_benchmark(rounds);
  if (only.empty() || only == "search") document["search"] = search_benchmark(run_naive);
  if (json) std::printf("%s\n", document.dump(2).c_str());
  return 0;
}

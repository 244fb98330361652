// Composition benchmark (issues 6 and 15), one run, figures reported and never asserted:
//  1. Seam quality of each blend and policy (--join best) on pairs from data/ and, when ../shared/data is there,
//     Bandai Namco pairs: velocity jump at the seam against the sources' 95th percentile, foot sliding during the
//     transition, root spin, joint-angle acceleration peak; then the medians per blend and policy.
//  1b. The time of a whole composition of two clips of 10,000 frames with the defaults (target <= 0.5 s).
//  2. The best transition between two clips of 10,000 frames each: the coarse-to-fine scan against the naive scan
//     of the full window-distance matrix; the same answer, the time of each and their ratio (target <= 0.5 s and
//     >= 20x).
// Usage: compose_bench [--skip-naive] [--json]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compose/composition.h"
#include "compose/seam_quality.h"
#include "compose/transition_search.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace {

using Clock = std::chrono::steady_clock;
using mw::ParsedMotion;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

ParsedMotion load(const std::string& relative) {
  auto parsed = mw::read_motion_file(std::string(MW_SOURCE_DIR) + "/data/" + relative);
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

std::optional<ParsedMotion> load_shared(const std::string& relative) {
  const std::string path = std::string(MW_SOURCE_DIR) + "/../shared/data/" + relative;
  if (!std::filesystem::exists(path)) return std::nullopt;
  auto parsed = mw::read_motion_file(path);
  if (!parsed) return std::nullopt;
  return std::move(*parsed);
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct Pair {
  mw::SourceClip a, b;
  bool shared = false;  // from ../shared/data (Bandai Namco), not data/
};

std::vector<Pair> seam_pairs() {
  static const ParsedMotion dance_02 = load("bvh/cmu05/005_02.bvh"), dance_06 = load("bvh/cmu05/005_06.bvh");
  static const ParsedMotion dance_11 = load("bvh/cmu05/005_11.bvh"), salsa = load("amc/cmu86/86_01.amc");
  static const ParsedMotion walk = load("bvh/wspr/walk.bvh"), take_131 = load("bvh/cmu131/131_03.bvh");
  std::vector<Pair> pairs = {
      {{"cmu05/005_02", dance_02.skeleton, dance_02.motion, {}},
       {"cmu05/005_06", dance_06.skeleton, dance_06.motion, {}}},
      {{"cmu05/005_06", dance_06.skeleton, dance_06.motion, {}},
       {"cmu05/005_11", dance_11.skeleton, dance_11.motion, {}}},
      {{"cmu86/86_01[0,1500)", salsa.skeleton, part(salsa.motion, 0, 1500), {}},
       {"cmu86/86_01[3000,4579)", salsa.skeleton, part(salsa.motion, 3000, 4579), {}}},
      {{"cmu131/131_03[0,550)", take_131.skeleton, part(take_131.motion, 0, 550), {}},
       {"cmu131/131_03[550,1102)", take_131.skeleton, part(take_131.motion, 550, 1102), {}}},
      {{"wspr/walk[0,172)", walk.skeleton, part(walk.motion, 0, 172), {}},
       {"wspr/walk[172,344)", walk.skeleton, part(walk.motion, 172, 344), {}}},
  };
  // Bandai Namco takes (static joint_Root, six-channel Hips), when the shared folder is beside the checkout.
  const std::string bandai = "bvh/bandai-dataset1/dataset-1_";
  for (const auto& [first, second] :
       {std::pair{"walk_normal_001", "walk_normal_002"}, std::pair{"walk_normal_002", "walk-left_normal_001"},
        std::pair{"walk-right_normal_001", "run_normal_001"}}) {
    auto a = load_shared(bandai + first + ".bvh"), b = load_shared(bandai + second + ".bvh");
    if (!a || !b) continue;
    pairs.push_back({{std::string("bandai/") + first, a->skeleton, a->motion, {}},
                     {std::string("bandai/") + second, b->skeleton, b->motion, {}},
                     true});
  }
  return pairs;
}

nlohmann::ordered_json seam_report() {
  const std::vector<Pair> pairs = seam_pairs();
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::printf("%-26s %-26s %-8s %-6s %-4s %9s %9s %7s %8s %8s %9s %10s\n", "A", "B", "blend", "policy", "join",
              "jump m/s", "p95 m/s", "ratio", "slide m", "src m", "spin rad", "acc rad/s2");
  struct Key {
    mw::TransitionBlend blend;
    mw::InterpolationPolicy policy;
    bool shared;
  };
  std::vector<std::pair<Key, std::vector<mw::SeamQuality>>> groups;
  for (auto blend : {mw::TransitionBlend::Linear, mw::TransitionBlend::Hermite, mw::TransitionBlend::Inertial}) {
    for (auto policy : {mw::InterpolationPolicy::AddFrameMix, mw::InterpolationPolicy::FrontFrameMix,
                        mw::InterpolationPolicy::BackFrameMix}) {
      for (bool shared : {false, true}) groups.push_back({{blend, policy, shared}, {}});
    }
  }
  for (const Pair& pair : pairs) {
    for (auto& [key, seams] : groups) {
      if (key.shared != pair.shared) continue;
      mw::JoinSettings settings;  // join best, h = 1/4 s, S = 1 s, feet kept, root motion auto
      settings.policy = key.policy;
      settings.blend = key.blend;
      auto composition = mw::compose_clips(pair.a, pair.b, settings);
      if (!composition) {
        std::fprintf(stderr, "compose_bench: %s\n", composition.error().message.c_str());
        continue;
      }
      const mw::JoinReport& report = composition->joins.front();
      const mw::SeamQuality seam = mw::measure_seam_quality(composition->skeleton, composition->motion, report.layout,
                                                            pair.a.motion, pair.b.motion);
      seams.push_back(seam);
      std::printf("%-26s %-26s %-8s %-6s %-4s %9.3f %9.3f %7.2f %8.4f %8.4f %9.1e %10.1f\n", pair.a.name.c_str(),
                  pair.b.name.c_str(), std::string(mw::blend_name(key.blend)).c_str(),
                  std::string(mw::policy_name(key.policy)).c_str(), "best", seam.velocity_jump_m_s,
                  seam.source_velocity_jump_m_s, seam.velocity_jump_ratio, seam.foot_sliding_m,
                  seam.source_foot_sliding_m, seam.root_spin_rad, seam.joint_acceleration_peak_rad_s2);
      rows.push_back({{"a", pair.a.name},
                      {"b", pair.b.name},
                      {"blend", mw::blend_name(key.blend)},
                      {"policy", mw::policy_name(key.policy)},
                      {"frames", report.layout.transition_frames},
                      {"a_frame", report.join.a_frame},
                      {"b_frame", report.join.b_frame},
                      {"feet_kept", report.feet.feet_kept},
                      {"velocity_jump_m_s", seam.velocity_jump_m_s},
                      {"source_velocity_jump_p95_m_s", seam.source_velocity_jump_m_s},
                      {"velocity_jump_ratio", seam.velocity_jump_ratio},
                      {"foot_sliding_m", seam.foot_sliding_m},
                      {"source_foot_sliding_m", seam.source_foot_sliding_m},
                      {"root_spin_rad", seam.root_spin_rad},
                      {"joint_acceleration_peak_rad_s2", seam.joint_acceleration_peak_rad_s2},
                      {"source_joint_acceleration_p95_rad_s2", seam.source_joint_acceleration_rad_s2}});
    }
  }
  // Medians per blend and policy (targets: ratio <= 1.5, sliding <= sources' + 0.05 m, spin < 0.01 rad).
  nlohmann::ordered_json medians = nlohmann::ordered_json::array();
  std::printf("\nmedians, --join best: %-8s %-6s %-7s %6s %9s %9s %8s %10s %10s\n", "blend", "policy", "pairs", "ratio",
              "slide m", "src m", "spin", "acc", "src acc");
  for (const auto& [key, seams] : groups) {
    if (seams.empty()) continue;
    std::vector<double> ratio, slide, source_slide, spin, acceleration, source_acceleration;
    for (const mw::SeamQuality& seam : seams) {
      ratio.push_back(seam.velocity_jump_ratio);
      slide.push_back(seam.foot_sliding_m);
      source_slide.push_back(seam.source_foot_sliding_m);
      spin.push_back(seam.root_spin_rad);
      acceleration.push_back(seam.joint_acceleration_peak_rad_s2);
      source_acceleration.push_back(seam.source_joint_acceleration_rad_s2);
    }
    const char* set = key.shared ? "bandai" : "data";
    std::printf("medians, --join best: %-8s %-6s %-7s %6.2f %9.3f %9.3f %8.1e %10.1f %10.1f\n",
                std::string(mw::blend_name(key.blend)).c_str(), std::string(mw::policy_name(key.policy)).c_str(), set,
                median(ratio), median(slide), median(source_slide), median(spin), median(acceleration),
                median(source_acceleration));
    medians.push_back({{"pairs", set},
                       {"count", seams.size()},
                       {"blend", mw::blend_name(key.blend)},
                       {"policy", mw::policy_name(key.policy)},
                       {"velocity_jump_ratio", median(ratio)},
                       {"foot_sliding_m", median(slide)},
                       {"source_foot_sliding_m", median(source_slide)},
                       {"root_spin_rad", median(spin)},
                       {"joint_acceleration_peak_rad_s2", median(acceleration)},
                       {"source_joint_acceleration_p95_rad_s2", median(source_acceleration)}});
  }
  return {{"rows", rows}, {"medians", medians}};
}

// The composition of two clips of 10,000 frames each with the default settings (best join in the last and first
// second, Ceres refinement, the default blend, feet kept, score generated and spliced): target within 0.5 s.
nlohmann::ordered_json long_composition_benchmark() {
  constexpr int kFrames = 10000;
  const ParsedMotion salsa = load("amc/cmu86/86_01.amc");
  const mw::SourceClip a{"86_01 slowed", salsa.skeleton, stretched(salsa.motion, kFrames), {}};
  const mw::SourceClip b{
      "86_01[2000,4579) slowed", salsa.skeleton, stretched(part(salsa.motion, 2000, 4579), kFrames), {}};
  const auto start = Clock::now();
  auto composition = mw::compose_clips(a, b, {});
  const double seconds = seconds_since(start);
  if (!composition) {
    std::fprintf(stderr, "compose_bench: %s\n", composition.error().message.c_str());
    std::exit(1);
  }
  std::printf("\ncomposition of two %d-frame clips (defaults): %.3f s, %d frames out\n", kFrames, seconds,
              composition->motion.frame_count);
  return {{"frames", kFrames}, {"seconds", seconds}, {"output_frames", composition->motion.frame_count}};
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
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--skip-naive") == 0) run_naive = false;
    if (std::strcmp(argv[k], "--json") == 0) json = true;
  }
  nlohmann::ordered_json document;
  document["seams"] = seam_report();
  document["long_composition"] = long_composition_benchmark();
  document["search"] = search_benchmark(run_naive);
  if (json) std::printf("%s\n", document.dump(2).c_str());
  return 0;
}

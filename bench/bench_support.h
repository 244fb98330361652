// Helpers shared by the benchmarks: wall-clock timing, medians, and a long motion made of a real take repeated.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

#include "motion/motion.h"

namespace mw::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

// The take played again and again until it lasts `duration_s`; each repetition continues from where the root
// ended (in X-Z), so the long motion has no jump in place, only one in pose where the take restarts.
inline Motion repeat_to(const Motion& take, double duration_s) {
  const int frames = static_cast<int>(duration_s * take.frame_rate);
  Motion out;
  out.frame_rate = take.frame_rate;
  out.allocate(frames, take.joint_count, take.translated_joints);
  const Eigen::Vector3f drift = take.root_position(take.frame_count - 1) - take.root_position(0);
  const size_t rotations = static_cast<size_t>(take.joint_count) * 4;
  const size_t translations = take.translated_joints.size() * 3;
  for (int f = 0; f < frames; ++f) {
    const int source = f % take.frame_count;
    const float lap = static_cast<float>(f / take.frame_count);
    std::copy_n(take.local_rotations.begin() + source * rotations, rotations,
                out.local_rotations.begin() + f * rotations);
    if (translations > 0) {
      std::copy_n(take.joint_translations.begin() + source * translations, translations,
                  out.joint_translations.begin() + f * translations);
    }
    out.root_position(f) = take.root_position(source) + lap * Eigen::Vector3f(drift.x(), 0, drift.z());
  }
  return out;
}

}  // namespace mw::bench

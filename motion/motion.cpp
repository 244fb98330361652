#include "motion/motion.h"

#include <cmath>
#include <cstdio>

namespace mw {

std::optional<std::string> frame_rate_problem(double frames_per_second) {
  if (std::isfinite(frames_per_second) && frames_per_second >= kMinFrameRate && frames_per_second <= kMaxFrameRate) {
    return std::nullopt;
  }
  char text[96];
  std::snprintf(text, sizeof text, "frame rate %.6g fps is outside %g-%g fps", frames_per_second, kMinFrameRate,
                kMaxFrameRate);
  return std::string(text);
}

void Motion::allocate(int frames, int joints, std::vector<int> translated) {
  frame_count = frames;
  joint_count = joints;
  translated_joints = std::move(translated);
  root_positions.assign(static_cast<size_t>(frames) * 3, 0.0f);
  local_rotations.assign(static_cast<size_t>(frames) * joints * 4, 0.0f);
  for (size_t q = 0; q < static_cast<size_t>(frames) * joints; ++q) local_rotations[4 * q + 3] = 1.0f;
  joint_translations.assign(static_cast<size_t>(frames) * translated_joints.size() * 3, 0.0f);
}

}  // namespace mw

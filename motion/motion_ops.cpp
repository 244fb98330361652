#include "motion/motion_ops.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace mw {

Result<Motion> resample(const Motion& motion, double frame_rate) {
  if (!(frame_rate > 0.0) || !std::isfinite(frame_rate)) {
    return Error{"resample: frame rate must be a positive number, got " + std::to_string(frame_rate)};
  }
  if (motion.frame_count == 0 || !(motion.frame_rate > 0.0)) return Error{"resample: the motion has no frames"};
  const int64_t count = resampled_frame_count(motion, frame_rate);
  if (count > std::numeric_limits<int>::max()) {
    return Error{"resample: " + std::to_string(count) + " frames are more than a motion holds"};
  }
  const int frames = static_cast<int>(count);
  Motion out;
  out.frame_rate = frame_rate;
  out.allocate(frames, motion.joint_count, motion.translated_joints);
  const int translated = static_cast<int>(motion.translated_joints.size());
  for (int f = 0; f < frames; ++f) {
    const double source = f / frame_rate * motion.frame_rate;
    const int f0 = std::min(static_cast<int>(std::floor(source)), motion.frame_count - 1);
    const int f1 = std::min(f0 + 1, motion.frame_count - 1);
    const float t = static_cast<float>(source - f0);
    out.root_position(f) = (1.0f - t) * motion.root_position(f0) + t * motion.root_position(f1);
    for (int j = 0; j < motion.joint_count; ++j) {
      out.local_rotation(f, j) = motion.local_rotation(f0, j).slerp(t, motion.local_rotation(f1, j)).normalized();
    }
    for (int s = 0; s < translated; ++s) {
      out.joint_translation(f, s) = (1.0f - t) * motion.joint_translation(f0, s) + t * motion.joint_translation(f1, s);
    }
  }
  return out;
}

int64_t resampled_frame_count(const Motion& motion, double frame_rate) {
  if (motion.frame_count <= 0 || !(motion.frame_rate > 0.0) || !(frame_rate > 0.0) || !std::isfinite(frame_rate)) {
    return 0;
  }
  const double last_time_s = (motion.frame_count - 1) / motion.frame_rate;
  const double frames = std::floor(last_time_s * frame_rate + 1e-9) + 1;
  return frames >= 9.0e18 ? INT64_MAX : static_cast<int64_t>(frames);
}

Result<Motion> extract_frames(const Motion& motion, int begin, int end) {
  if (begin < 0 || end > motion.frame_count || begin >= end) {
    return Error{"frame range " + std::to_string(begin) + ":" + std::to_string(end) + " is not within [0, " +
                 std::to_string(motion.frame_count) + ") or is empty"};
  }
  Motion out;
  out.frame_rate = motion.frame_rate;
  out.frame_count = end - begin;
  out.joint_count = motion.joint_count;
  out.translated_joints = motion.translated_joints;
  const size_t joints = static_cast<size_t>(motion.joint_count);
  const size_t translated = motion.translated_joints.size();
  auto slice = [&](const std::vector<float>& track, size_t per_frame) {
    return std::vector<float>(track.begin() + begin * per_frame, track.begin() + end * per_frame);
  };
  out.root_positions = slice(motion.root_positions, 3);
  out.local_rotations = slice(motion.local_rotations, joints * 4);
  out.joint_translations = slice(motion.joint_translations, translated * 3);
  return out;
}

}  // namespace mw

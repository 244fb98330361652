// A motion: tracks for a skeleton, stored structure-of-arrays in contiguous floats.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace mw {

// The frame rates every reader accepts and the library stores (docs/formats.md, "Limits"): 1 to 10,000 fps.
inline constexpr double kMinFrameRate = 1.0;
inline constexpr double kMaxFrameRate = 10000.0;

// Why `frames_per_second` is not a rate this project handles ("2.8e-07 fps is outside 1-10,000 fps"), or nullopt.
std::optional<std::string> frame_rate_problem(double frames_per_second);

struct Motion {
  double frame_rate = 0.0;  // frames per second; frame f is at time f / frame_rate
  int frame_count = 0;
  int joint_count = 0;
  std::vector<float> root_positions;   // [frames x 3], metres, world frame
  std::vector<float> local_rotations;  // [frames x joints x 4], unit quaternions stored x, y, z, w
  // Joints other than the root whose translation the file animates: their local translation replaces the rest
  // offset in those frames.
  std::vector<int> translated_joints;
  std::vector<float> joint_translations;  // [frames x translated_joints x 3], metres, in the parent's frame

  double duration_s() const { return frame_rate > 0 ? frame_count / frame_rate : 0.0; }

  Eigen::Map<Eigen::Vector3f> root_position(int frame) {
    return Eigen::Map<Eigen::Vector3f>(&root_positions[3 * frame]);
  }
  Eigen::Map<const Eigen::Vector3f> root_position(int frame) const {
    return Eigen::Map<const Eigen::Vector3f>(&root_positions[3 * frame]);
  }
  Eigen::Map<Eigen::Quaternionf> local_rotation(int frame, int joint) {
    return Eigen::Map<Eigen::Quaternionf>(&local_rotations[4 * (frame * joint_count + joint)]);
  }
  Eigen::Map<const Eigen::Quaternionf> local_rotation(int frame, int joint) const {
    return Eigen::Map<const Eigen::Quaternionf>(&local_rotations[4 * (frame * joint_count + joint)]);
  }
  Eigen::Map<Eigen::Vector3f> joint_translation(int frame, int slot) {
    return Eigen::Map<Eigen::Vector3f>(&joint_translations[3 * (frame * translated_joints.size() + slot)]);
  }
  Eigen::Map<const Eigen::Vector3f> joint_translation(int frame, int slot) const {
    return Eigen::Map<const Eigen::Vector3f>(&joint_translations[3 * (frame * translated_joints.size() + slot)]);
  }

  // Sizes the arrays for frame_count x joint_count (rotations identity, positions zero).
  void allocate(int frames, int joints, std::vector<int> translated = {});
};

}  // namespace mw

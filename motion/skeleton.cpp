#include "motion/skeleton.h"

#include <algorithm>
#include <array>
#include <limits>
#include <unordered_map>

namespace mw {

std::string_view channel_name(Channel channel) {
  static constexpr std::array<std::string_view, 6> kNames = {"Xposition", "Yposition", "Zposition",
                                                             "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<int>(channel)];
}

bool is_position_channel(Channel channel) { return static_cast<int>(channel) < 3; }

bool Joint::has_position_channels() const { return std::any_of(channels.begin(), channels.end(), is_position_channel); }

std::optional<std::string> skeleton_limits_problem(const Skeleton& skeleton) {
  if (skeleton.joint_count() > kMaxJointCount) {
    return std::to_string(skeleton.joint_count()) + " joints; at most " + std::to_string(kMaxJointCount);
  }
  // Parents precede their children, so one pass finds every depth.
  std::vector<int> depth(skeleton.joints.size(), 0);
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0 && static_cast<size_t>(parent) < j) depth[j] = depth[parent] + 1;
    if (depth[j] > kMaxSkeletonDepth) {
      return "joints nested deeper than " + std::to_string(kMaxSkeletonDepth) + " levels (joint '" +
             skeleton.joints[j].name + "')";
    }
  }
  // Joints are found by name: two of one name would make every lookup take the first.
  std::unordered_map<std::string_view, size_t> seen;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (const auto [first, added] = seen.emplace(skeleton.joints[j].name, j); !added) {
      return "two joints named '" + skeleton.joints[j].name + "' (joints " + std::to_string(first->second) + " and " +
             std::to_string(j) + "); expected unique joint names";
    }
  }
  return std::nullopt;
}

int Skeleton::find_joint(std::string_view name) const {
  for (int j = 0; j < joint_count(); ++j) {
    if (joints[j].name == name) return j;
  }
  return -1;
}

int Skeleton::channel_count() const {
  int count = 0;
  for (const Joint& joint : joints) count += static_cast<int>(joint.channels.size());
  return count;
}

float Skeleton::rest_height() const {
  if (joints.empty()) return 0.0f;
  std::vector<Eigen::Vector3f> positions(joints.size());
  float min_y = std::numeric_limits<float>::max();
  float max_y = std::numeric_limits<float>::lowest();
  for (size_t j = 0; j < joints.size(); ++j) {
    const int parent = joints[j].parent;
    positions[j] = parent < 0 ? Eigen::Vector3f::Zero() : Eigen::Vector3f(positions[parent] + joints[j].offset);
    min_y = std::min(min_y, positions[j].y());
    max_y = std::max(max_y, positions[j].y());
    if (joints[j].end_site) {
      const float end_y = positions[j].y() + joints[j].end_site->y();
      min_y = std::min(min_y, end_y);
      max_y = std::max(max_y, end_y);
    }
  }
  return max_y - min_y;
}

}  // namespace mw

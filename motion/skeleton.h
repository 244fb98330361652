// A skeleton: a tree of joints with rest offsets in metres, and the channel layout its source file used.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/euler.h"

namespace mw {

enum class Channel : unsigned char { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

std::string_view channel_name(Channel channel);
bool is_position_channel(Channel channel);

struct Joint {
  std::string name;
  int parent = -1;                                   // index into Skeleton::joints, -1 for the root
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();  // metres, in the parent's frame, at rest
  std::vector<Channel> channels;                     // the source's channels for this joint, in file order
  EulerOrder rotation_order = EulerOrder::ZXY;       // order of the rotation channels (or ASF dof)
  std::optional<Eigen::Vector3f> end_site;           // metres, in this joint's frame; leaf joints only

  bool has_position_channels() const;
};

// One pair of limits for every reader and writer of skeletons (docs/formats.md, "Limits"): what one reader
// accepts, every writer can write and every reader reads back.
inline constexpr int kMaxJointCount = 1024;    // joints, the root included (end sites are not joints)
inline constexpr int kMaxSkeletonDepth = 256;  // joints from the root to the deepest leaf, the root at depth 0

struct Skeleton;
// Why the skeleton is over kMaxJointCount or kMaxSkeletonDepth ("joints nested 300 deep; at most 256") or has two
// joints of one name, or nullopt.
std::optional<std::string> skeleton_limits_problem(const Skeleton& skeleton);

struct Skeleton {
  std::vector<Joint> joints;  // parents precede their children; joints[0] is the root
  double unit_scale = 1.0;    // metres per unit of the source file (0.01 for centimetres)
  std::string source_format;  // "bvh", "asf"

  int joint_count() const { return static_cast<int>(joints.size()); }
  // Index of the joint with exactly this name, or -1.
  int find_joint(std::string_view name) const;
  // Total number of channels over all joints (a BVH motion line has this many numbers).
  int channel_count() const;
  // Height of the rest pose along Y, including end sites, in the skeleton's own length units.
  float rest_height() const;
};

}  // namespace mw

#include "body/standard_skeleton.h"

#include <array>
#include <string>
#include <vector>

namespace mw {
namespace {

struct BoneRow {
  std::string_view name;
  int parent;
  float head[3];  // T-pose head (joint position), metres
  float tail[3];  // T-pose tail; used as the end site of leaf joints
};

// From ../shared/data/bodies/cmu31_joints.json ("tpose_head", "tpose_tail"), LHipJoint and RHipJoint left out.
constexpr std::array<BoneRow, kStandardJointCount> kBones = {{
    {"Hips", -1, {0.00000f, 0.82491f, 0.02336f}, {0.00000f, 0.89703f, -0.02222f}},
    {"LeftUpLeg", 0, {0.09426f, 0.81372f, 0.01749f}, {0.13366f, 0.44577f, 0.04788f}},
    {"LeftLeg", 1, {0.13366f, 0.44577f, 0.04788f}, {0.16340f, 0.06823f, 0.03015f}},
    {"LeftFoot", 2, {0.16340f, 0.06823f, 0.03015f}, {0.17674f, 0.02366f, 0.15152f}},
    {"LeftToeBase", 3, {0.17674f, 0.02366f, 0.15152f}, {0.17951f, 0.02113f, 0.16725f}},
    {"RightUpLeg", 0, {-0.09426f, 0.81372f, 0.01749f}, {-0.13366f, 0.44577f, 0.04788f}},
    {"RightLeg", 5, {-0.13366f, 0.44577f, 0.04788f}, {-0.16340f, 0.06823f, 0.03015f}},
    {"RightFoot", 6, {-0.16340f, 0.06823f, 0.03015f}, {-0.17674f, 0.02366f, 0.15152f}},
    {"RightToeBase", 7, {-0.17674f, 0.02366f, 0.15152f}, {-0.17951f, 0.02113f, 0.16725f}},
    {"LowerBack", 0, {0.00000f, 0.89703f, -0.02222f}, {0.00000f, 1.04992f, 0.01179f}},
    {"Spine", 9, {0.00000f, 1.04992f, 0.01179f}, {0.00000f, 1.20223f, 0.01275f}},
    {"Spine1", 10, {0.00000f, 1.20223f, 0.01275f}, {0.00000f, 1.34483f, -0.00132f}},
    {"Neck", 11, {0.00000f, 1.34483f, -0.00132f}, {0.00000f, 1.39738f, 0.01982f}},
    {"Neck1", 12, {0.00000f, 1.39738f, 0.01982f}, {0.00000f, 1.44993f, 0.04096f}},
    {"Head", 13, {0.00000f, 1.44993f, 0.04096f}, {0.00000f, 1.59012f, 0.03361f}},
    {"LeftShoulder", 11, {0.02270f, 1.27700f, 0.02089f}, {0.15359f, 1.26180f, 0.02079f}},
    {"LeftArm", 15, {0.15359f, 1.26180f, 0.02079f}, {0.38595f, 1.26180f, 0.02079f}},
    {"LeftForeArm", 16, {0.38595f, 1.26180f, 0.02079f}, {0.59654f, 1.26180f, 0.02079f}},
    {"LeftHand", 17, {0.59654f, 1.26180f, 0.02079f}, {0.62533f, 1.26180f, 0.02079f}},
    {"LeftFingerBase", 18, {0.62533f, 1.26180f, 0.02079f}, {0.69161f, 1.26298f, 0.03525f}},
    {"LeftHandFinger1", 19, {0.69161f, 1.26298f, 0.03525f}, {0.71433f, 1.25780f, 0.03634f}},
    {"LThumb", 18, {0.63184f, 1.26046f, 0.03940f}, {0.64461f, 1.24164f, 0.05580f}},
    {"RightShoulder", 11, {-0.02270f, 1.27700f, 0.02089f}, {-0.15359f, 1.26180f, 0.02079f}},
    {"RightArm", 22, {-0.15359f, 1.26180f, 0.02079f}, {-0.38595f, 1.26180f, 0.02079f}},
    {"RightForeArm", 23, {-0.38595f, 1.26180f, 0.02079f}, {-0.59654f, 1.26180f, 0.02079f}},
    {"RightHand", 24, {-0.59654f, 1.26180f, 0.02079f}, {-0.62533f, 1.26180f, 0.02079f}},
    {"RightFingerBase", 25, {-0.62533f, 1.26180f, 0.02079f}, {-0.69161f, 1.26298f, 0.03525f}},
    {"RightHandFinger1", 26, {-0.69161f, 1.26298f, 0.03525f}, {-0.71433f, 1.25780f, 0.03634f}},
    {"RThumb", 25, {-0.63184f, 1.26046f, 0.03940f}, {-0.64461f, 1.24164f, 0.05580f}},
}};

bool has_child(int joint) {
  for (const BoneRow& row : kBones) {
    if (row.parent == joint) return true;
  }
  return false;
}

Skeleton make_standard_skeleton() {
  Skeleton skeleton;
  skeleton.source_format = "standard";
  skeleton.unit_scale = 1.0;
  for (int j = 0; j < kStandardJointCount; ++j) {
    const BoneRow& row = kBones[j];
    Joint joint;
    joint.name = std::string(row.name);
    joint.parent = row.parent;
    const Eigen::Vector3f head(row.head[0], row.head[1], row.head[2]);
    const Eigen::Vector3f tail(row.tail[0], row.tail[1], row.tail[2]);
    if (row.parent < 0) {
      joint.offset = head;
      joint.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                        Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    } else {
      const BoneRow& parent = kBones[row.parent];
      joint.offset = head - Eigen::Vector3f(parent.head[0], parent.head[1], parent.head[2]);
      joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    }
    joint.rotation_order = EulerOrder::ZXY;
    if (!has_child(j)) joint.end_site = tail - head;
    skeleton.joints.push_back(std::move(joint));
  }
  return skeleton;
}

}  // namespace

std::span<const std::string_view> standard_joint_names() {
  static const std::array<std::string_view, kStandardJointCount> names = [] {
    std::array<std::string_view, kStandardJointCount> out{};
    for (int j = 0; j < kStandardJointCount; ++j) out[j] = kBones[j].name;
    return out;
  }();
  return names;
}

const Skeleton& standard_skeleton() {
  static const Skeleton skeleton = make_standard_skeleton();
  return skeleton;
}

std::span<const Eigen::Vector3f> standard_rest_positions() {
  static const std::vector<Eigen::Vector3f> positions = [] {
    std::vector<Eigen::Vector3f> out;
    for (const BoneRow& row : kBones) out.emplace_back(row.head[0], row.head[1], row.head[2]);
    return out;
  }();
  return positions;
}

}  // namespace mw

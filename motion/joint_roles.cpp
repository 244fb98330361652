#include "motion/joint_roles.h"

#include <algorithm>
#include <cctype>
#include <optional>

#include "motion/text_scan.h"

namespace mw {
namespace {

using R = JointRole;

constexpr std::array<JointRole, kJointRoleCount> kAllRoles = {
    R::Root,       R::Spine,     R::Neck,       R::Head,       R::LeftShoulder, R::RightShoulder, R::LeftElbow,
    R::RightElbow, R::LeftWrist, R::RightWrist, R::LeftHand,   R::RightHand,    R::LeftHip,       R::RightHip,
    R::LeftKnee,   R::RightKnee, R::LeftAnkle,  R::RightAnkle, R::LeftToe,      R::RightToe};

constexpr std::array<std::string_view, kJointRoleCount> kRoleNames = {
    "root",        "spine",      "neck",        "head",        "left_shoulder", "right_shoulder", "left_elbow",
    "right_elbow", "left_wrist", "right_wrist", "left_hand",   "right_hand",    "left_hip",       "right_hip",
    "left_knee",   "right_knee", "left_ankle",  "right_ankle", "left_toe",      "right_toe"};

struct NamedRole {
  JointRole role;
  std::string_view name;  // compared case-insensitively, after the namespace prefix ("mixamorig:") is removed
};

struct Convention {
  std::string_view id;
  std::span<const NamedRole> names;  // several names may give the same role: the first present wins
};

constexpr NamedRole kCmuBvh[] = {
    {R::Root, "Hips"},
    {R::Spine, "Spine"},
    {R::Spine, "Spine1"},
    {R::Neck, "Neck"},
    {R::Head, "Head"},
    {R::LeftShoulder, "LeftArm"},
    {R::RightShoulder, "RightArm"},
    {R::LeftElbow, "LeftForeArm"},
    {R::RightElbow, "RightForeArm"},
    {R::LeftWrist, "LeftHand"},
    {R::RightWrist, "RightHand"},
    {R::LeftHand, "LeftFingerBase"},
    {R::RightHand, "RightFingerBase"},
    {R::LeftHand, "LeftHandMiddle1"},
    {R::RightHand, "RightHandMiddle1"},
    {R::LeftHip, "LeftUpLeg"},
    {R::RightHip, "RightUpLeg"},
    {R::LeftKnee, "LeftLeg"},
    {R::RightKnee, "RightLeg"},
    {R::LeftAnkle, "LeftFoot"},
    {R::RightAnkle, "RightFoot"},
    {R::LeftToe, "LeftToeBase"},
    {R::RightToe, "RightToeBase"},
};

constexpr NamedRole kBiovision[] = {
    {R::Root, "Hips"},
    {R::Spine, "Chest"},
    {R::Neck, "Neck"},
    {R::Head, "Head"},
    {R::LeftShoulder, "LeftShoulder"},
    {R::RightShoulder, "RightShoulder"},
    {R::LeftElbow, "LeftElbow"},
    {R::RightElbow, "RightElbow"},
    {R::LeftWrist, "LeftWrist"},
    {R::RightWrist, "RightWrist"},
    {R::LeftHand, "lhand"},
    {R::RightHand, "rhand"},
    {R::LeftHip, "LeftHip"},
    {R::RightHip, "RightHip"},
    {R::LeftKnee, "LeftKnee"},
    {R::RightKnee, "RightKnee"},
    {R::LeftAnkle, "LeftAnkle"},
    {R::RightAnkle, "RightAnkle"},
    {R::LeftToe, "LeftToe"},
    {R::RightToe, "RightToe"},
};

constexpr NamedRole kCmuAsf[] = {
    {R::Root, "root"},
    {R::Spine, "upperback"},
    {R::Spine, "lowerback"},
    {R::Neck, "lowerneck"},
    {R::Head, "head"},
    {R::LeftShoulder, "lhumerus"},
    {R::RightShoulder, "rhumerus"},
    {R::LeftElbow, "lradius"},
    {R::RightElbow, "rradius"},
    {R::LeftWrist, "lwrist"},
    {R::RightWrist, "rwrist"},
    {R::LeftHand, "lhand"},
    {R::RightHand, "rhand"},
    {R::LeftHip, "lfemur"},
    {R::RightHip, "rfemur"},
    {R::LeftKnee, "ltibia"},
    {R::RightKnee, "rtibia"},
    {R::LeftAnkle, "lfoot"},
    {R::RightAnkle, "rfoot"},
    {R::LeftToe, "ltoes"},
    {R::RightToe, "rtoes"},
};

constexpr NamedRole kIcloneCc[] = {
    {R::Root, "CC_Base_Hip"},
    {R::Spine, "CC_Base_Spine01"},
    {R::Neck, "CC_Base_NeckTwist01"},
    {R::Head, "CC_Base_Head"},
    {R::LeftShoulder, "CC_Base_L_Upperarm"},
    {R::RightShoulder, "CC_Base_R_Upperarm"},
    {R::LeftElbow, "CC_Base_L_Forearm"},
    {R::RightElbow, "CC_Base_R_Forearm"},
    {R::LeftWrist, "CC_Base_L_Hand"},
    {R::RightWrist, "CC_Base_R_Hand"},
    {R::LeftHand, "CC_Base_L_Mid1"},
    {R::RightHand, "CC_Base_R_Mid1"},
    {R::LeftHip, "CC_Base_L_Thigh"},
    {R::RightHip, "CC_Base_R_Thigh"},
    {R::LeftKnee, "CC_Base_L_Calf"},
    {R::RightKnee, "CC_Base_R_Calf"},
    {R::LeftAnkle, "CC_Base_L_Foot"},
    {R::RightAnkle, "CC_Base_R_Foot"},
    {R::LeftToe, "CC_Base_L_ToeBase"},
    {R::RightToe, "CC_Base_R_ToeBase"},
};

constexpr NamedRole kBandai[] = {
    {R::Root, "Hips"},
    {R::Spine, "Spine"},
    {R::Spine, "Chest"},
    {R::Neck, "Neck"},
    {R::Head, "Head"},
    {R::LeftShoulder, "UpperArm_L"},
    {R::RightShoulder, "UpperArm_R"},
    {R::LeftElbow, "LowerArm_L"},
    {R::RightElbow, "LowerArm_R"},
    {R::LeftWrist, "Hand_L"},
    {R::RightWrist, "Hand_R"},
    {R::LeftHip, "UpperLeg_L"},
    {R::RightHip, "UpperLeg_R"},
    {R::LeftKnee, "LowerLeg_L"},
    {R::RightKnee, "LowerLeg_R"},
    {R::LeftAnkle, "Foot_L"},
    {R::RightAnkle, "Foot_R"},
    {R::LeftToe, "Toes_L"},
    {R::RightToe, "Toes_R"},
};

constexpr NamedRole kKinectV2[] = {
    {R::Root, "SpineBase"},
    {R::Spine, "SpineMid"},
    {R::Neck, "Neck"},
    {R::Head, "Head"},
    {R::LeftShoulder, "ShoulderLeft"},
    {R::RightShoulder, "ShoulderRight"},
    {R::LeftElbow, "ElbowLeft"},
    {R::RightElbow, "ElbowRight"},
    {R::LeftWrist, "WristLeft"},
    {R::RightWrist, "WristRight"},
    {R::LeftHand, "HandLeft"},
    {R::RightHand, "HandRight"},
    {R::LeftHip, "HipLeft"},
    {R::RightHip, "HipRight"},
    {R::LeftKnee, "KneeLeft"},
    {R::RightKnee, "KneeRight"},
    {R::LeftAnkle, "AnkleLeft"},
    {R::RightAnkle, "AnkleRight"},
    {R::LeftToe, "FootLeft"},
    {R::RightToe, "FootRight"},
};

// The shipped conventions, in the order they are tried: of two that name as many roles, the first wins.
constexpr std::array<Convention, 6> kConventions = {{
    {"cmu-bvh", kCmuBvh},
    {"biovision", kBiovision},
    {"cmu-asf", kCmuAsf},
    {"iclone-cc", kIcloneCc},
    {"bandai", kBandai},
    {"kinect-v2", kKinectV2},
}};

// "mixamorig:LeftArm" -> "leftarm"; "Bip01 L UpperArm" keeps its words.
std::string bare_name(std::string_view name) {
  const auto colon = name.rfind(':');
  if (colon != std::string_view::npos) name.remove_prefix(colon + 1);
  return to_lower_ascii(name);
}

enum class Side { None, Left, Right };

// Side from the usual markers: "left"/"right" words, "_l"/"_r" or "l_"/"r_" tokens, a leading "l"/"r" before a
// known part ("lhumerus"), " l "/" r " words.
Side side_of(const std::string& n) {
  if (n.find("left") != std::string::npos) return Side::Left;
  if (n.find("right") != std::string::npos) return Side::Right;
  auto token = [&](char s) {
    const std::string a = std::string("_") + s + "_", b = std::string(" ") + s + " ";
    if (n.find(a) != std::string::npos || n.find(b) != std::string::npos) return true;
    if (n.size() > 2 && (n.ends_with(std::string("_") + s) || n.ends_with(std::string(".") + s))) return true;
    if (n.size() > 2 && (n.starts_with(std::string(1, s) + "_") || n.starts_with(std::string(1, s) + "."))) {
      return true;
    }
    return false;
  };
  if (token('l')) return Side::Left;
  if (token('r')) return Side::Right;
  return Side::None;
}

bool contains(const std::string& n, std::string_view word) { return n.find(word) != std::string::npos; }

// A guess for one name: the role it most likely plays, from its words. Twist, share, end and finger bones are not
// body points.
std::optional<JointRole> guess_role(std::string_view raw) {
  const std::string n = bare_name(raw);
  for (std::string_view skip : {"twist", "share", "_end", "end_site", "thumb", "index", "pinky", "ring", "mid2", "mid3",
                                "eye", "jaw", "tongue", "teeth", "facial", "breast", "tip"}) {
    if (contains(n, skip)) return std::nullopt;
  }
  const Side side = side_of(n);
  auto sided = [&](JointRole left, JointRole right) -> std::optional<JointRole> {
    if (side == Side::Left) return left;
    if (side == Side::Right) return right;
    return std::nullopt;
  };
  // Order matters: "forearm" before "arm", "upleg"/"thigh" before "leg", "hand" after "wrist".
  if (contains(n, "forearm") || contains(n, "elbow") || contains(n, "lowerarm") || contains(n, "radius")) {
    return sided(R::LeftElbow, R::RightElbow);
  }
  if (contains(n, "upperarm") || contains(n, "humerus") || n.ends_with("arm")) {
    return sided(R::LeftShoulder, R::RightShoulder);
  }
  if (contains(n, "wrist")) return sided(R::LeftWrist, R::RightWrist);
  if (contains(n, "hand")) return sided(R::LeftWrist, R::RightWrist);
  if (contains(n, "upleg") || contains(n, "thigh") || contains(n, "femur") || contains(n, "upperleg")) {
    return sided(R::LeftHip, R::RightHip);
  }
  if (contains(n, "knee") || contains(n, "calf") || contains(n, "shin") || contains(n, "tibia") ||
      contains(n, "lowerleg") || n.ends_with("leg")) {
    return sided(R::LeftKnee, R::RightKnee);
  }
  if (contains(n, "ankle") || contains(n, "foot")) return sided(R::LeftAnkle, R::RightAnkle);
  if (contains(n, "toe")) return sided(R::LeftToe, R::RightToe);
  if (side != Side::None) return std::nullopt;
  if (contains(n, "head")) return R::Head;
  if (contains(n, "neck")) return R::Neck;
  if (contains(n, "hip") || contains(n, "pelvis") || n == "root") return R::Root;
  if (contains(n, "spine") || contains(n, "chest") || contains(n, "back") || contains(n, "torso")) return R::Spine;
  return std::nullopt;
}

JointRoleMap map_from_names(std::span<const std::string> names, const std::vector<int>* parents) {
  std::vector<std::string> bare;
  bare.reserve(names.size());
  for (const std::string& name : names) bare.push_back(bare_name(name));
  auto find = [&](std::string_view wanted) {
    const std::string w = to_lower_ascii(wanted);
    for (size_t i = 0; i < bare.size(); ++i) {
      if (bare[i] == w) return static_cast<int>(i);
    }
    return -1;
  };

  // The convention that names the most roles wins.
  JointRoleMap best;
  int best_count = 0;
  for (const Convention& convention : kConventions) {
    JointRoleMap map;
    map.convention = std::string(convention.id);
    for (const NamedRole& named : convention.names) {
      if (map.has(named.role)) continue;
      const int index = find(named.name);
      if (index >= 0) map[named.role] = index;
    }
    const int count = kJointRoleCount - static_cast<int>(map.missing().size());
    if (count > best_count) {
      best = map;
      best_count = count;
    }
  }
  if (best_count < kJointRoleCount / 2) {
    best = JointRoleMap();
    best.convention = "guessed";
  }

  // Fill what the convention left open from the names; the first joint (nearest the root) of a role wins.
  for (size_t i = 0; i < names.size(); ++i) {
    const std::optional<JointRole> role = guess_role(names[i]);
    if (!role || best.has(*role)) continue;
    const bool used = std::find(best.joints.begin(), best.joints.end(), static_cast<int>(i)) != best.joints.end();
    if (!used) {
      best[*role] = static_cast<int>(i);
      best.guessed[static_cast<int>(*role)] = true;
    }
  }

  // With parents, a missing elbow is the wrist's parent, a missing knee the ankle's, and so on up the chain.
  if (parents != nullptr) {
    auto from_child = [&](JointRole child, JointRole role) {
      if (best.has(role) || !best.has(child)) return;
      const int parent = (*parents)[best[child]];
      if (parent >= 0) {
        best[role] = parent;
        best.guessed[static_cast<int>(role)] = true;
      }
    };
    for (auto [child, role] : std::array<std::pair<JointRole, JointRole>, 8>{{{R::LeftWrist, R::LeftElbow},
                                                                              {R::RightWrist, R::RightElbow},
                                                                              {R::LeftElbow, R::LeftShoulder},
                                                                              {R::RightElbow, R::RightShoulder},
                                                                              {R::LeftAnkle, R::LeftKnee},
                                                                              {R::RightAnkle, R::RightKnee},
                                                                              {R::LeftKnee, R::LeftHip},
                                                                              {R::RightKnee, R::RightHip}}}) {
      from_child(child, role);
    }
    if (!best.has(R::Root) && !parents->empty()) {
      best[R::Root] = 0;
      best.guessed[static_cast<int>(R::Root)] = true;
    }
  }
  return best;
}

}  // namespace

std::string_view joint_role_name(JointRole role) { return kRoleNames[static_cast<int>(role)]; }

std::span<const JointRole> all_joint_roles() { return kAllRoles; }

std::vector<JointRole> JointRoleMap::missing(std::span<const JointRole> wanted) const {
  std::vector<JointRole> out;
  for (JointRole role : wanted) {
    if (!has(role)) out.push_back(role);
  }
  return out;
}

JointRoleMap map_joint_roles(const Skeleton& skeleton) {
  std::vector<std::string> names;
  std::vector<int> parents;
  for (const Joint& joint : skeleton.joints) {
    names.push_back(joint.name);
    parents.push_back(joint.parent);
  }
  return map_from_names(names, &parents);
}

JointRoleMap map_joint_roles(std::span<const std::string> joint_names) { return map_from_names(joint_names, nullptr); }

std::span<const std::string_view> kinect_v2_joint_names() {
  static constexpr std::array<std::string_view, 25> names = {
      "SpineBase",   "SpineMid",      "Neck",         "Head",       "ShoulderLeft", "ElbowLeft", "WristLeft",
      "HandLeft",    "ShoulderRight", "ElbowRight",   "WristRight", "HandRight",    "HipLeft",   "KneeLeft",
      "AnkleLeft",   "FootLeft",      "HipRight",     "KneeRight",  "AnkleRight",   "FootRight", "SpineShoulder",
      "HandTipLeft", "ThumbLeft",     "HandTipRight", "ThumbRight"};
  return names;
}

}  // namespace mw

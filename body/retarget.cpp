#include "body/retarget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "body/standard_skeleton.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using R = JointRole;
using S = StandardJoint;
using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;
using Mat3 = Eigen::Matrix3f;

constexpr std::array<JointRole, 13> kRequired = {
    R::Root,    R::LeftShoulder, R::RightShoulder, R::LeftElbow, R::RightElbow, R::LeftWrist, R::RightWrist,
    R::LeftHip, R::RightHip,     R::LeftKnee,      R::RightKnee, R::LeftAnkle,  R::RightAnkle};

constexpr float kTiny = 1e-6f;

// An orthonormal frame whose first axis is `primary` and whose second is `secondary` made orthogonal to it;
// nullopt when either is degenerate.
std::optional<Mat3> frame_of(const Vec3& primary, const Vec3& secondary) {
  const float p_norm = primary.norm();
  if (p_norm < kTiny) return std::nullopt;
  const Vec3 p = primary / p_norm;
  Vec3 s = secondary - p * p.dot(secondary);
  const float s_norm = s.norm();
  if (s_norm < 1e-3f * std::max(1.0f, secondary.norm())) return std::nullopt;
  s /= s_norm;
  Mat3 frame;
  frame.col(0) = p;
  frame.col(1) = s;
  frame.col(2) = p.cross(s);
  return frame;
}

// The smallest rotation taking direction `from` onto `to`.
Quat swing(const Vec3& from, const Vec3& to) { return Quat::FromTwoVectors(from, to); }

// One standard bone driven by a pair of source roles: its world rotation turns the standard rest direction
// `rest_direction` onto the source's current direction, with the twist of `twist_joint`'s world rotation applied
// to `twist_axis`.
struct LimbBone {
  S joint;
  R from, to;          // the source roles at the ends of the bone
  S std_from, std_to;  // the standard joints at the ends of the bone
  Vec3 twist_axis;     // a world axis at rest perpendicular to the bone (facing frame)
};

struct Side {
  S clavicle, arm, forearm, hand, finger_base, finger1, thumb, up_leg, leg, foot, toe;
  R shoulder, elbow, wrist, hand_end, hip, knee, ankle, toe_role;
};

constexpr Side kLeft = {S::LeftShoulder,    S::LeftArm,      S::LeftForeArm, S::LeftHand,  S::LeftFingerBase,
                        S::LeftHandFinger1, S::LThumb,       S::LeftUpLeg,   S::LeftLeg,   S::LeftFoot,
                        S::LeftToeBase,     R::LeftShoulder, R::LeftElbow,   R::LeftWrist, R::LeftHand,
                        R::LeftHip,         R::LeftKnee,     R::LeftAnkle,   R::LeftToe};
constexpr Side kRight = {S::RightShoulder,    S::RightArm,      S::RightForeArm, S::RightHand,  S::RightFingerBase,
                         S::RightHandFinger1, S::RThumb,        S::RightUpLeg,   S::RightLeg,   S::RightFoot,
                         S::RightToeBase,     R::RightShoulder, R::RightElbow,   R::RightWrist, R::RightHand,
                         R::RightHip,         R::RightKnee,     R::RightAnkle,   R::RightToe};

// Everything about the source rig that does not change from frame to frame.
struct SourceRig {
  const Skeleton& skeleton;
  JointRoleMap roles;
  std::vector<Vec3> rest_positions;           // world positions with every rotation identity, root at the origin
  Quat facing;                                // yaw taking +Z onto the rig's rest forward
  std::array<int, 2> clavicle_start{-1, -1};  // source joint where each clavicle begins, or -1
};

std::vector<Vec3> rest_positions_of(const Skeleton& skeleton) {
  std::vector<Vec3> out(skeleton.joints.size(), Vec3::Zero());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) out[j] = out[parent] + skeleton.joints[j].offset;
  }
  return out;
}

Quat rest_facing(const SourceRig& rig) {
  const auto& roles = rig.roles;
  Vec3 side = Vec3::Zero();
  if (roles.has(R::LeftHip) && roles.has(R::RightHip)) {
    side = rig.rest_positions[roles[R::LeftHip]] - rig.rest_positions[roles[R::RightHip]];
  } else if (roles.has(R::LeftShoulder) && roles.has(R::RightShoulder)) {
    side = rig.rest_positions[roles[R::LeftShoulder]] - rig.rest_positions[roles[R::RightShoulder]];
  }
  // The character's left is +X when it faces +Z: forward = left x up.
  Vec3 forward = side.cross(Vec3::UnitY());
  forward.y() = 0.0f;
  if (forward.norm() < kTiny) return Quat::Identity();
  return swing(Vec3::UnitZ(), forward.normalized());
}

int clavicle_start_of(const SourceRig& rig, R shoulder) {
  if (!rig.roles.has(shoulder)) return -1;
  const int parent = rig.skeleton.joints[rig.roles[shoulder]].parent;
  if (parent < 0) return -1;
  for (R trunk : {R::Root, R::Spine, R::Neck, R::Head}) {
    if (rig.roles[trunk] == parent) return -1;
  }
  if ((rig.rest_positions[parent] - rig.rest_positions[rig.roles[shoulder]]).norm() < 0.01f) return -1;
  return parent;
}

float leg_length(const std::vector<Vec3>& rest, int hip, int knee, int ankle) {
  return (rest[knee] - rest[hip]).norm() + (rest[ankle] - rest[knee]).norm();
}

Vec3 std_rest(S joint) { return standard_rest_positions()[index_of(joint)]; }

// The pose of one source frame in world space, and the rules that turn it into standard world rotations.
class FrameRetargeter {
 public:
  explicit FrameRetargeter(const SourceRig& rig) : rig_(rig) {}

  // Fills `world` [kStandardJointCount] from the source's global positions and rotations of one frame.
  void run(const float* positions, const float* rotations, std::array<Quat, kStandardJointCount>& world) {
    positions_ = positions;
    rotations_ = rotations;
    world_ = &world;
    trunk();
    for (const Side* side : {&kLeft, &kRight}) {
      arm(*side);
      leg(*side);
    }
  }

 private:
  bool has(R role) const { return rig_.roles.has(role); }
  Vec3 point(R role) const { return point_of(rig_.roles[role]); }
  Vec3 point_of(int joint) const { return Eigen::Map<const Vec3>(positions_ + 3 * joint); }
  Quat rotation_of(int joint) const { return Quat(Eigen::Map<const Quat>(rotations_ + 4 * joint)); }
  Quat rotation(R role) const { return rotation_of(rig_.roles[role]); }
  Quat& world(S joint) { return (*world_)[index_of(joint)]; }
  Quat parent_world(S joint) {
    const int parent = standard_skeleton().joints[index_of(joint)].parent;
    return parent < 0 ? Quat::Identity() : (*world_)[parent];
  }

  // W = F_source(t) * F_standard_rest^T: the rotation that carries the standard rest frame onto the source's frame.
  std::optional<Quat> from_frames(const Vec3& p, const Vec3& s, const Vec3& p_rest, const Vec3& s_rest) const {
    const auto now = frame_of(p, s);
    const auto rest = frame_of(p_rest, s_rest);
    if (!now || !rest) return std::nullopt;
    return Quat(Mat3(*now * rest->transpose())).normalized();
  }

  // A bone from role `from` to role `to`, twisted as the source joint at `from` twists; held at rest relative to
  // its parent when a role is missing or the frame is degenerate.
  void limb(S joint, R from, R to, S std_from, S std_to, const Vec3& rest_twist_axis) {
    const Quat parent = parent_world(joint);
    if (!has(from) || !has(to)) {
      world(joint) = parent;
      return;
    }
    const Vec3 direction = point(to) - point(from);
    const Vec3 rest_direction = std_rest(std_to) - std_rest(std_from);
    const Vec3 twist = rotation(from) * (rig_.facing * rest_twist_axis);
    if (auto w = from_frames(direction, twist, rest_direction, rest_twist_axis)) {
      world(joint) = *w;
    } else if (direction.norm() > kTiny) {
      world(joint) = (swing(parent * rest_direction, direction) * parent).normalized();
    } else {
      world(joint) = parent;
    }
  }

  // A leaf bone: the source's rotation relative to its parent joint, applied to the retargeted parent.
  void leaf(S joint, R parent_role, R role) {
    const Quat parent = parent_world(joint);
    if (!has(parent_role) || !has(role)) {
      world(joint) = parent;
      return;
    }
    world(joint) = (parent * (rotation(parent_role).conjugate() * rotation(role))).normalized();
  }

  void trunk() {
    // Pelvis: the hip line first, then the way up to the neck.
    const R top = has(R::Neck) ? R::Neck : (has(R::Head) ? R::Head : R::Spine);
    const S std_top = has(R::Neck) ? S::Neck : (has(R::Head) ? S::Head : S::Spine1);
    const Vec3 std_hip_line = std_rest(S::LeftUpLeg) - std_rest(S::RightUpLeg);
    const Vec3 std_up = std_rest(std_top) - std_rest(S::Hips);
    std::optional<Quat> pelvis;
    if (has(R::LeftHip) && has(R::RightHip) && has(top)) {
      pelvis = from_frames(point(R::LeftHip) - point(R::RightHip), point(top) - point(R::Root), std_hip_line, std_up);
    }
    world(S::Hips) = pelvis ? *pelvis : (rotation(R::Root) * rig_.facing).normalized();

    // Chest: the way up from the spine point (or the pelvis) to the neck, then the shoulder line.
    std::optional<Quat> chest;
    if (has(R::LeftShoulder) && has(R::RightShoulder) && has(top)) {
      const R low = has(R::Spine) && top != R::Spine ? R::Spine : R::Root;
      const S std_low = low == R::Spine ? S::Spine : S::Hips;
      chest = from_frames(point(top) - point(low), point(R::LeftShoulder) - point(R::RightShoulder),
                          std_rest(std_top) - std_rest(std_low), std_rest(S::LeftArm) - std_rest(S::RightArm));
    }
    const Quat hips = world(S::Hips);
    const Quat chest_world = chest ? *chest : hips;
    // The three spine bones share the bend from the pelvis to the chest.
    world(S::LowerBack) = hips.slerp(1.0f / 3.0f, chest_world).normalized();
    world(S::Spine) = hips.slerp(2.0f / 3.0f, chest_world).normalized();
    world(S::Spine1) = chest_world;

    std::optional<Quat> neck;
    if (has(R::Neck) && has(R::Head) && has(R::LeftShoulder) && has(R::RightShoulder)) {
      neck = from_frames(point(R::Head) - point(R::Neck), point(R::LeftShoulder) - point(R::RightShoulder),
                         std_rest(S::Head) - std_rest(S::Neck), std_rest(S::LeftArm) - std_rest(S::RightArm));
    }
    world(S::Neck) = neck ? *neck : chest_world;
    world(S::Neck1) = world(S::Neck);
    leaf(S::Head, has(R::Neck) ? R::Neck : R::Spine, R::Head);
  }

  void arm(const Side& side) {
    // Clavicle: the smallest turn from the chest's rest direction onto the source's clavicle.
    const int start = rig_.clavicle_start[&side == &kLeft ? 0 : 1];
    const Quat chest = world(S::Spine1);
    world(side.clavicle) = chest;
    if (start >= 0 && has(side.shoulder)) {
      const Vec3 direction = point(side.shoulder) - point_of(start);
      const Vec3 rest_direction = std_rest(side.arm) - std_rest(side.clavicle);
      if (direction.norm() > kTiny)
        world(side.clavicle) = (swing(chest * rest_direction, direction) * chest).normalized();
    }
    limb(side.arm, side.shoulder, side.elbow, side.arm, side.forearm, Vec3::UnitZ());
    limb(side.forearm, side.elbow, side.wrist, side.forearm, side.hand, Vec3::UnitZ());
    if (has(side.hand_end)) {
      limb(side.hand, side.wrist, side.hand_end, side.hand, side.finger_base, Vec3::UnitZ());
    } else {
      leaf(side.hand, side.elbow, side.wrist);
    }
    // Fingers and thumb: no role drives them; they keep their rest pose in the hand.
    for (S finger : {side.finger_base, side.finger1, side.thumb}) world(finger) = world(side.hand);
  }

  void leg(const Side& side) {
    limb(side.up_leg, side.hip, side.knee, side.up_leg, side.leg, Vec3::UnitZ());
    limb(side.leg, side.knee, side.ankle, side.leg, side.foot, Vec3::UnitZ());
    if (has(side.toe_role)) {
      limb(side.foot, side.ankle, side.toe_role, side.foot, side.toe, Vec3::UnitX());
      leaf(side.toe, side.ankle, side.toe_role);
    } else {
      leaf(side.foot, side.knee, side.ankle);
      world(side.toe) = world(side.foot);
    }
  }

  const SourceRig& rig_;
  const float* positions_ = nullptr;
  const float* rotations_ = nullptr;
  std::array<Quat, kStandardJointCount>* world_ = nullptr;
};

RetargetReport report_of(const JointRoleMap& roles, const Skeleton& skeleton) {
  RetargetReport report;
  report.convention = roles.convention;
  for (JointRole role : all_joint_roles()) {
    if (!roles.has(role)) {
      report.missing.push_back(role);
      continue;
    }
    RoleSource source{role, skeleton.joints[roles[role]].name};
    (roles.is_guessed(role) || roles.convention == "guessed" ? report.guessed : report.mapped).push_back(source);
  }
  return report;
}

// The lowest foot point of the retargeted take, relative to its rest height (0 when a foot stands as at rest).
float lowest_foot_clearance(const Motion& motion) {
  const Skeleton& skeleton = standard_skeleton();
  std::vector<float> positions(3 * kStandardJointCount), rotations(4 * kStandardJointCount);
  float lowest = std::numeric_limits<float>::max();
  for (int f = 0; f < motion.frame_count; ++f) {
    frame_global_pose(skeleton, motion, f, positions.data(), rotations.data());
    for (S joint : {S::LeftFoot, S::LeftToeBase, S::RightFoot, S::RightToeBase}) {
      const int j = index_of(joint);
      const float rest_y = std_rest(joint).y();
      lowest = std::min(lowest, positions[3 * j + 1] - rest_y);
      if (skeleton.joints[j].end_site) {
        const Quat world = Eigen::Map<const Quat>(&rotations[4 * j]);
        const Vec3 tip = Eigen::Map<const Vec3>(&positions[3 * j]) + world * *skeleton.joints[j].end_site;
        lowest = std::min(lowest, tip.y() - (std_rest(joint) + *skeleton.joints[j].end_site).y());
      }
    }
  }
  return motion.frame_count > 0 ? lowest : 0.0f;
}

}  // namespace

std::string RetargetReport::summary() const {
  std::ostringstream out;
  out << convention << ": " << mapped.size() << " roles mapped, " << guessed.size() << " guessed, " << missing.size()
      << " missing";
  if (!missing.empty()) {
    out << " (";
    for (size_t i = 0; i < missing.size(); ++i) out << (i ? ", " : "") << joint_role_name(missing[i]);
    out << ")";
  }
  out.precision(3);
  out << "; root scale " << root_scale;
  if (partial) out << "; partial: missing limbs held at rest";
  return out.str();
}

std::span<const JointRole> required_retarget_roles() { return kRequired; }

Result<RetargetedMotion> retarget_to_standard(const Skeleton& skeleton, const Motion& motion,
                                              const RetargetOptions& options, std::string_view source_name) {
  if (skeleton.joint_count() == 0 || skeleton.joint_count() != motion.joint_count) {
    return Error{std::string(source_name) + ": cannot retarget: the motion does not match its skeleton"};
  }
  SourceRig rig{skeleton, map_joint_roles(skeleton), rest_positions_of(skeleton), Quat::Identity(), {-1, -1}};
  RetargetReport report = report_of(rig.roles, skeleton);
  const std::vector<JointRole> missing_required = rig.roles.missing(kRequired);
  if (!missing_required.empty()) {
    if (!options.allow_partial || !rig.roles.has(R::Root)) {
      std::string names;
      for (JointRole role : missing_required) names += (names.empty() ? "" : ", ") + std::string(joint_role_name(role));
      return Error{std::string(source_name) + ": cannot retarget onto the standard skeleton: the rig lacks " + names +
                   (rig.roles.has(R::Root) ? " (--allow-partial holds those limbs at rest)" : "")};
    }
    report.partial = true;
  }
  rig.facing = rest_facing(rig);
  rig.clavicle_start = {clavicle_start_of(rig, R::LeftShoulder), clavicle_start_of(rig, R::RightShoulder)};

  // Root translation scaled by leg length (the hip height when the rig has no legs).
  const auto& roles = rig.roles;
  const Skeleton& standard = standard_skeleton();
  const auto std_rest_all = rest_positions_of(standard);
  float source_leg = 0.0f, standard_leg = 0.0f;
  for (const Side* side : {&kLeft, &kRight}) {
    if (roles.has(side->hip) && roles.has(side->knee) && roles.has(side->ankle)) {
      source_leg += leg_length(rig.rest_positions, roles[side->hip], roles[side->knee], roles[side->ankle]);
      standard_leg += leg_length(std_rest_all, index_of(side->up_leg), index_of(side->leg), index_of(side->foot));
    }
  }
  if (source_leg <= kTiny) {
    source_leg = skeleton.rest_height();
    standard_leg = standard.rest_height();
  }
  report.root_scale = source_leg > kTiny ? standard_leg / source_leg : 1.0f;

  RetargetedMotion out;
  out.report = std::move(report);
  Motion& target = out.motion;
  target.frame_rate = motion.frame_rate;
  target.allocate(motion.frame_count, kStandardJointCount);
  std::vector<float> positions(3 * skeleton.joints.size()), rotations(4 * skeleton.joints.size());
  std::array<Quat, kStandardJointCount> world;
  FrameRetargeter retargeter(rig);
  for (int f = 0; f < motion.frame_count; ++f) {
    frame_global_pose(skeleton, motion, f, positions.data(), rotations.data());
    retargeter.run(positions.data(), rotations.data(), world);
    for (int j = 0; j < kStandardJointCount; ++j) {
      const int parent = standard.joints[j].parent;
      target.local_rotation(f, j) = parent < 0 ? world[j] : (world[parent].conjugate() * world[j]).normalized();
    }
    const Vec3 root = Eigen::Map<const Vec3>(&positions[3 * roles[R::Root]]);
    target.root_position(f) = root * out.report.root_scale;
  }

  // Feet on the floor: the lowest foot contact of the take is put on y = 0.
  out.report.floor_shift_m = -lowest_foot_clearance(target);
  for (int f = 0; f < target.frame_count; ++f) target.root_position(f).y() += out.report.floor_shift_m;
  return out;
}

}  // namespace mw

#include "body/retarget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "body/rig_geometry.h"
#include "body/standard_skeleton.h"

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

using rig::frame_of;
using rig::kTiny;
using rig::Side;

// The smallest rotation taking direction `from` onto `to`.
Quat swing(const Vec3& from, const Vec3& to) { return Quat::FromTwoVectors(from, to); }

Vec3 std_rest(S joint) { return standard_rest_positions()[index_of(joint)]; }

// A world rotation from two source directions, prepared once per take: W = F_now * F_rest^T carries the standard
// rest frame (primary, secondary) onto the source's current one. The primary direction runs from joint pb to pa;
// the secondary from sb to sa, or, when sb < 0, is `axis` turned by joint sa's world rotation (the bone's twist).
struct FramePlan {
  int pa = -1, pb = -1, sa = -1, sb = -1;
  Vec3 axis = Vec3::Zero();
  Mat3 rest_t = Mat3::Identity();
  bool usable = false;
};

// A standard bone that follows the direction of a source bone, twisted as the source joint where it begins.
struct LimbPlan {
  int joint = -1;  // standard joint
  FramePlan frame;
  Vec3 rest_direction = Vec3::Zero();  // the standard bone's rest direction (for the swing fallback)
  bool present = false;                // both source roles exist
};

// A leaf bone: the source's rotation of `child` relative to `parent`, applied to the retargeted parent.
struct LeafPlan {
  int joint = -1, parent = -1, child = -1;
};

struct ClaviclePlan {
  int joint = -1, start = -1, shoulder = -1;
  Vec3 rest_direction = Vec3::Zero();
};

struct SidePlan {
  const Side* side;
  ClaviclePlan clavicle;
  LimbPlan arm, forearm, hand, up_leg, leg, foot;
  LeafPlan hand_leaf, foot_leaf, toe_leaf;
  bool hand_limb = false, foot_limb = false;
};

// Turns one source frame (world positions and rotations) into standard world rotations. Everything that does not
// change from frame to frame (rest frames, twist axes, joint indices) is prepared in the constructor.
class FrameRetargeter {
 public:
  FrameRetargeter(const Skeleton& skeleton, const JointRoleMap& roles, const std::vector<Vec3>& rest) : roles_(roles) {
    const std::array<int, 2> clavicle = {rig::clavicle_start(skeleton, roles, rest, R::LeftShoulder),
                                         rig::clavicle_start(skeleton, roles, rest, R::RightShoulder)};
    facing_ = rig::rest_facing(roles, rest);
    const auto& standard = standard_skeleton();
    for (int j = 0; j < kStandardJointCount; ++j) std_parent_[j] = standard.joints[j].parent;
    plan_trunk();
    for (int s = 0; s < 2; ++s) sides_[s] = plan_side(s == 0 ? rig::kLeftSide : rig::kRightSide, clavicle[s]);
    for (JointRole role : all_joint_roles()) {
      if (roles.has(role)) wanted_.push_back(roles[role]);
    }
    for (int start : clavicle) {
      if (start >= 0) wanted_.push_back(start);
    }
  }

  // The source joints whose world pose run() reads.
  const std::vector<int>& wanted_joints() const { return wanted_; }

  // Fills `world` [kStandardJointCount] from the source's global positions and rotations of one frame.
  void run(const float* positions, const float* rotations, std::array<Quat, kStandardJointCount>& world) {
    positions_ = positions;
    rotations_ = rotations;
    world_ = world.data();
    trunk();
    for (const SidePlan& side : sides_) {
      arm(side);
      leg(side);
    }
  }

 private:
  int role(R r) const { return roles_[r]; }
  Vec3 point_of(int joint) const { return Eigen::Map<const Vec3>(positions_ + 3 * joint); }
  Quat rotation_of(int joint) const { return Quat(Eigen::Map<const Quat>(rotations_ + 4 * joint)); }
  Quat& world(S joint) { return world_[index_of(joint)]; }
  Quat parent_world(int joint) const {
    const int parent = std_parent_[joint];
    return parent < 0 ? Quat::Identity() : world_[parent];
  }

  // A frame plan whose primary runs pb -> pa and secondary sb -> sa (or twist of sa about `axis` when sb < 0),
  // against the standard rest directions `p_rest` and `s_rest`.
  static FramePlan frame_plan(int pa, int pb, int sa, int sb, const Vec3& axis, const Vec3& p_rest,
                              const Vec3& s_rest) {
    FramePlan plan{pa, pb, sa, sb, axis, Mat3::Identity(), false};
    const auto rest = frame_of(p_rest, s_rest);
    if (pa < 0 || pb < 0 || sa < 0 || !rest) return plan;
    plan.rest_t = rest->transpose();
    plan.usable = true;
    return plan;
  }

  std::optional<Quat> evaluate(const FramePlan& plan) const {
    if (!plan.usable) return std::nullopt;
    const Vec3 secondary =
        plan.sb >= 0 ? Vec3(point_of(plan.sa) - point_of(plan.sb)) : Vec3(rotation_of(plan.sa) * plan.axis);
    const auto now = frame_of(point_of(plan.pa) - point_of(plan.pb), secondary);
    if (!now) return std::nullopt;
    return Quat(Mat3(*now * plan.rest_t)).normalized();
  }

  LimbPlan limb_plan(S joint, R from, R to, S std_from, S std_to, const Vec3& rest_twist_axis) const {
    LimbPlan plan;
    plan.joint = index_of(joint);
    plan.present = roles_.has(from) && roles_.has(to);
    plan.rest_direction = std_rest(std_to) - std_rest(std_from);
    plan.frame = frame_plan(role(to), role(from), role(from), -1, facing_ * rest_twist_axis, plan.rest_direction,
                            rest_twist_axis);
    return plan;
  }

  LeafPlan leaf_plan(S joint, R parent, R child) const {
    if (!roles_.has(parent) || !roles_.has(child)) return {index_of(joint), -1, -1};
    return {index_of(joint), role(parent), role(child)};
  }

  void plan_trunk() {
    const bool neck = roles_.has(R::Neck), head = roles_.has(R::Head);
    top_ = neck ? R::Neck : (head ? R::Head : R::Spine);
    const S std_top = neck ? S::Neck : (head ? S::Head : S::Spine1);
    const bool shoulders = roles_.has(R::LeftShoulder) && roles_.has(R::RightShoulder);
    const Vec3 std_shoulder_line = std_rest(S::LeftArm) - std_rest(S::RightArm);
    pelvis_ = frame_plan(role(R::LeftHip), role(R::RightHip), role(top_), role(R::Root), Vec3::Zero(),
                         std_rest(S::LeftUpLeg) - std_rest(S::RightUpLeg), std_rest(std_top) - std_rest(S::Hips));
    if (shoulders) {
      const R low = roles_.has(R::Spine) && top_ != R::Spine ? R::Spine : R::Root;
      const S std_low = low == R::Spine ? S::Spine : S::Hips;
      chest_ = frame_plan(role(top_), role(low), role(R::LeftShoulder), role(R::RightShoulder), Vec3::Zero(),
                          std_rest(std_top) - std_rest(std_low), std_shoulder_line);
      if (neck && head) {
        neck_ = frame_plan(role(R::Head), role(R::Neck), role(R::LeftShoulder), role(R::RightShoulder), Vec3::Zero(),
                           std_rest(S::Head) - std_rest(S::Neck), std_shoulder_line);
      }
    }
    head_ = leaf_plan(S::Head, neck ? R::Neck : R::Spine, R::Head);
  }

  SidePlan plan_side(const Side& side, int clavicle_start) const {
    SidePlan plan;
    plan.side = &side;
    plan.clavicle = {index_of(side.clavicle), clavicle_start, roles_.has(side.shoulder) ? role(side.shoulder) : -1,
                     std_rest(side.arm) - std_rest(side.clavicle)};
    plan.arm = limb_plan(side.arm, side.shoulder, side.elbow, side.arm, side.forearm, Vec3::UnitZ());
    plan.forearm = limb_plan(side.forearm, side.elbow, side.wrist, side.forearm, side.hand, Vec3::UnitZ());
    plan.hand_limb = roles_.has(side.hand_end);
    plan.hand = limb_plan(side.hand, side.wrist, side.hand_end, side.hand, side.finger_base, Vec3::UnitZ());
    plan.hand_leaf = leaf_plan(side.hand, side.elbow, side.wrist);
    plan.up_leg = limb_plan(side.up_leg, side.hip, side.knee, side.up_leg, side.leg, Vec3::UnitZ());
    plan.leg = limb_plan(side.leg, side.knee, side.ankle, side.leg, side.foot, Vec3::UnitZ());
    plan.foot_limb = roles_.has(side.toe_role);
    plan.foot = limb_plan(side.foot, side.ankle, side.toe_role, side.foot, side.toe, Vec3::UnitX());
    plan.foot_leaf = leaf_plan(side.foot, side.knee, side.ankle);
    plan.toe_leaf = leaf_plan(side.toe, side.ankle, side.toe_role);
    return plan;
  }

  // A bone following its source bone; held at rest relative to its parent when a role is missing, swung onto the
  // source direction when the twist is degenerate.
  void limb(const LimbPlan& plan) {
    const Quat parent = parent_world(plan.joint);
    Quat& out = world_[plan.joint];
    if (!plan.present) {
      out = parent;
      return;
    }
    if (auto w = evaluate(plan.frame)) {
      out = *w;
      return;
    }
    const Vec3 direction = point_of(plan.frame.pa) - point_of(plan.frame.pb);
    out = direction.norm() > kTiny ? (swing(parent * plan.rest_direction, direction) * parent).normalized() : parent;
  }

  void leaf(const LeafPlan& plan) {
    const Quat parent = parent_world(plan.joint);
    world_[plan.joint] = plan.parent < 0
                             ? parent
                             : (parent * (rotation_of(plan.parent).conjugate() * rotation_of(plan.child))).normalized();
  }

  void trunk() {
    // Pelvis: the hip line first, then the way up to the neck.
    const auto pelvis = evaluate(pelvis_);
    world(S::Hips) = pelvis ? *pelvis : (rotation_of(role(R::Root)) * facing_).normalized();
    // Chest: the way up from the spine point (or the pelvis) to the neck, then the shoulder line.
    const auto chest = evaluate(chest_);
    const Quat hips = world(S::Hips);
    const Quat chest_world = chest ? *chest : hips;
    // The three spine bones share the bend from the pelvis to the chest.
    world(S::LowerBack) = hips.slerp(1.0f / 3.0f, chest_world).normalized();
    world(S::Spine) = hips.slerp(2.0f / 3.0f, chest_world).normalized();
    world(S::Spine1) = chest_world;
    const auto neck = evaluate(neck_);
    world(S::Neck) = neck ? *neck : chest_world;
    world(S::Neck1) = world(S::Neck);
    leaf(head_);
  }

  void arm(const SidePlan& plan) {
    // Clavicle: the smallest turn from the chest's rest direction onto the source's clavicle.
    const Quat chest = world(S::Spine1);
    Quat& clavicle = world_[plan.clavicle.joint];
    clavicle = chest;
    if (plan.clavicle.start >= 0 && plan.clavicle.shoulder >= 0) {
      const Vec3 direction = point_of(plan.clavicle.shoulder) - point_of(plan.clavicle.start);
      if (direction.norm() > kTiny)
        clavicle = (swing(chest * plan.clavicle.rest_direction, direction) * chest).normalized();
    }
    limb(plan.arm);
    limb(plan.forearm);
    if (plan.hand_limb) {
      limb(plan.hand);
    } else {
      leaf(plan.hand_leaf);
    }
    // Fingers and thumb: no role drives them; they keep their rest pose in the hand.
    const Side& side = *plan.side;
    for (S finger : {side.finger_base, side.finger1, side.thumb}) world(finger) = world(side.hand);
  }

  void leg(const SidePlan& plan) {
    limb(plan.up_leg);
    limb(plan.leg);
    if (plan.foot_limb) {
      limb(plan.foot);
      leaf(plan.toe_leaf);
    } else {
      leaf(plan.foot_leaf);
      world(plan.side->toe) = world(plan.side->foot);
    }
  }

  const JointRoleMap& roles_;
  Quat facing_ = Quat::Identity();
  std::array<int, kStandardJointCount> std_parent_{};
  R top_ = R::Spine;
  FramePlan pelvis_, chest_, neck_;
  LeafPlan head_;
  std::array<SidePlan, 2> sides_;
  std::vector<int> wanted_;
  const float* positions_ = nullptr;
  const float* rotations_ = nullptr;
  Quat* world_ = nullptr;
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

// The lowest foot point of a retargeted take relative to its rest height (0 when a foot stands as at rest), fed one
// frame at a time from the standard world rotations: the leg chains' forward kinematics only.
class FootClearance {
 public:
  FootClearance() {
    const Skeleton& standard = standard_skeleton();
    for (int s = 0; s < 2; ++s) {
      const Side& side = s == 0 ? rig::kLeftSide : rig::kRightSide;
      const std::array<S, 4> chain = {side.up_leg, side.leg, side.foot, side.toe};
      for (int i = 0; i < 4; ++i) {
        chains_[s][i] = index_of(chain[i]);
        offsets_[s][i] = standard.joints[chains_[s][i]].offset;
      }
      const auto& toe = standard.joints[chains_[s][3]];
      tip_[s] = toe.end_site ? *toe.end_site : Vec3::Zero();
      rest_y_[s] = {std_rest(side.foot).y(), std_rest(side.toe).y(), (std_rest(side.toe) + tip_[s]).y()};
    }
  }

  void add(const Vec3& root, const std::array<Quat, kStandardJointCount>& world) {
    for (int s = 0; s < 2; ++s) {
      Vec3 position = root;
      int parent = index_of(S::Hips);
      for (int i = 0; i < 4; ++i) {
        position += world[parent] * offsets_[s][i];
        parent = chains_[s][i];
        if (i == 2) lowest_ = std::min(lowest_, position.y() - rest_y_[s][0]);
        if (i == 3) lowest_ = std::min(lowest_, position.y() - rest_y_[s][1]);
      }
      lowest_ = std::min(lowest_, (position + world[parent] * tip_[s]).y() - rest_y_[s][2]);
    }
    any_ = true;
  }

  float lowest() const { return any_ ? lowest_ : 0.0f; }

 private:
  std::array<std::array<int, 4>, 2> chains_{};  // UpLeg, Leg, Foot, ToeBase per side
  std::array<std::array<Vec3, 4>, 2> offsets_{};
  std::array<Vec3, 2> tip_{};
  std::array<std::array<float, 3>, 2> rest_y_{};  // rest heights of the foot, the toe and the toe tip
  float lowest_ = std::numeric_limits<float>::max();
  bool any_ = false;
};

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
  const JointRoleMap roles = map_joint_roles(skeleton);
  const std::vector<Vec3> rest = rig::rest_positions_of(skeleton);
  RetargetReport report = report_of(roles, skeleton);
  const std::vector<JointRole> missing_required = roles.missing(kRequired);
  if (!missing_required.empty()) {
    if (!options.allow_partial || !roles.has(R::Root)) {
      std::string names;
      for (JointRole role : missing_required) names += (names.empty() ? "" : ", ") + std::string(joint_role_name(role));
      return Error{std::string(source_name) + ": cannot retarget onto the standard skeleton: the rig lacks " + names +
                   (roles.has(R::Root) ? " (a partial retarget, allow_partial, holds those limbs at rest)" : "")};
    }
    report.partial = true;
  }

  // Root translation scaled by leg length (the hip height when the rig has no legs).
  const Skeleton& standard = standard_skeleton();
  float standard_leg = 0.0f;
  float source_leg = rig::leg_length(roles, rest, standard_leg);
  if (source_leg <= kTiny) {
    source_leg = skeleton.rest_height();
    standard_leg = standard.rest_height();
  }
  report.root_scale = source_leg > kTiny ? standard_leg / source_leg : 1.0f;

  RetargetedMotion out;
  out.report = std::move(report);
  Motion& target = out.motion;
  target.frame_rate = motion.frame_rate;
  // Filled frame by frame (appended, so each float is written once) into storage reserved up front.
  target.frame_count = motion.frame_count;
  target.joint_count = kStandardJointCount;
  rig::reserve_large(target.local_rotations, size_t(motion.frame_count) * kStandardJointCount * 4);
  rig::reserve_large(target.root_positions, size_t(motion.frame_count) * 3);
  std::array<float, 4 * kStandardJointCount> local{};
  FrameRetargeter retargeter(skeleton, roles, rest);
  const rig::PartialPose source_pose(skeleton, motion, retargeter.wanted_joints());
  std::vector<float> positions(3 * skeleton.joints.size()), rotations(4 * skeleton.joints.size());
  std::array<Quat, kStandardJointCount> world;
  std::array<int, kStandardJointCount> parents{};
  for (int j = 0; j < kStandardJointCount; ++j) parents[j] = standard.joints[j].parent;
  FootClearance feet;
  const int root_joint = roles[R::Root];
  const float scale = out.report.root_scale;
  for (int f = 0; f < motion.frame_count; ++f) {
    source_pose.pose(f, positions.data(), rotations.data());
    retargeter.run(positions.data(), rotations.data(), world);
    for (int j = 0; j < kStandardJointCount; ++j) {
      const int parent = parents[j];
      Eigen::Map<Quat> local_j(&local[4 * j]);
      local_j = parent < 0 ? world[j] : (world[parent].conjugate() * world[j]).normalized();
    }
    target.local_rotations.insert(target.local_rotations.end(), local.begin(), local.end());
    const Vec3 root = Eigen::Map<const Vec3>(&positions[3 * root_joint]) * scale;
    target.root_positions.insert(target.root_positions.end(), root.data(), root.data() + 3);
    feet.add(root, world);
  }

  // Feet on the floor: the lowest foot contact of the take is put on y = 0.
  out.report.floor_shift_m = -feet.lowest();
  for (int f = 0; f < target.frame_count; ++f) target.root_position(f).y() += out.report.floor_shift_m;
  return out;
}

}  // namespace mw

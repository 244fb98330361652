#include "body/retarget_back.h"

#include <array>
#include <string>
#include <vector>

#include "body/rig_geometry.h"
#include "body/standard_skeleton.h"
#include "motion/joint_roles.h"

namespace mw {
namespace {

using R = JointRole;
using S = StandardJoint;
using rig::Mat3;
using rig::Quat;
using rig::Vec3;

// How one joint of the rig gets its world rotation T from the standard world rotations W of a frame:
//  Offset:   T = W[a] * offset (a bone following the standard bone a; offset carries the rig's rest frame onto the
//            standard one, so the rig's A-pose, T-pose or facing is corrected per bone);
//  Relative: T = T[ref] * W[a]^-1 * W[b] (a leaf, turned as the standard's b turns relative to a);
//  Swing:    T = swing(T[parent] * rest_direction onto W[a] * std_direction) * T[parent] (a clavicle).
struct Rule {
  enum Kind : unsigned char { None, Offset, Relative, Swing } kind = None;
  int a = -1, b = -1, ref = -1;
  Quat offset = Quat::Identity();
  Vec3 rest_direction = Vec3::Zero(), std_direction = Vec3::Zero();
};

Vec3 std_rest(S joint) { return standard_rest_positions()[index_of(joint)]; }

// The rotation taking the rig's rest frame (p_rig, s_rig) onto the standard rest frame (p_std, s_std); when a frame
// is degenerate, the smallest turn of p_rig onto p_std.
Quat rest_offset(const Vec3& p_std, const Vec3& s_std, const Vec3& p_rig, const Vec3& s_rig) {
  const auto standard = rig::frame_of(p_std, s_std), own = rig::frame_of(p_rig, s_rig);
  if (standard && own) return Quat(Mat3(*standard * own->transpose())).normalized();
  return Quat::FromTwoVectors(p_rig, p_std);
}

class RulePlanner {
 public:
  RulePlanner(const Skeleton& skeleton, const JointRoleMap& roles)
      : skeleton_(skeleton),
        roles_(roles),
        rest_(rig::rest_positions_of(skeleton)),
        facing_(rig::rest_facing(roles, rest_)),
        rules_(skeleton.joints.size()) {}

  std::vector<Rule> plan() {
    trunk();
    for (const rig::Side* side : {&rig::kLeftSide, &rig::kRightSide}) {
      arm(*side);
      leg(*side);
    }
    return std::move(rules_);
  }

 private:
  bool has(R role) const { return roles_.has(role); }
  int at(R role) const { return roles_[role]; }
  Vec3 rest(R role) const { return rest_[at(role)]; }

  // The rig's bone from role `from` to role `to` follows the standard bone `joint` (from std_from to std_to),
  // twisted about `axis` (a rest axis across the bone, in the standard's facing).
  void limb(R from, R to, S joint, S std_to, const Vec3& axis) {
    if (!has(from) || !has(to)) return;
    Rule& rule = rules_[at(from)];
    rule.kind = Rule::Offset;
    rule.a = index_of(joint);
    rule.offset = rest_offset(std_rest(std_to) - std_rest(joint), axis, rest(to) - rest(from), facing_ * axis);
  }

  // The rig's joint of role `child` turns relative to the rig's `parent` as the standard's b does relative to a.
  void relative(R parent, R child, S a, S b) {
    if (!has(parent) || !has(child)) return;
    rules_[at(child)] = Rule{Rule::Relative, index_of(a), index_of(b), at(parent), Quat::Identity(), Vec3::Zero(), Vec3::Zero()};
  }

  void trunk() {
    const bool neck = has(R::Neck), head = has(R::Head);
    const R top = neck ? R::Neck : (head ? R::Head : R::Spine);
    const S std_top = neck ? S::Neck : (head ? S::Head : S::Spine1);
    const bool shoulders = has(R::LeftShoulder) && has(R::RightShoulder);
    Rule& pelvis = rules_[at(R::Root)];
    pelvis.kind = Rule::Offset;
    pelvis.a = index_of(S::Hips);
    pelvis.offset = facing_.conjugate();
    if (has(R::LeftHip) && has(R::RightHip) && has(top)) {
      pelvis.offset =
          rest_offset(std_rest(S::LeftUpLeg) - std_rest(S::RightUpLeg), std_rest(std_top) - std_rest(S::Hips),
                      rest(R::LeftHip) - rest(R::RightHip), rest(top) - rest(R::Root));
    }
    if (!shoulders) return;
    const Vec3 std_shoulder_line = std_rest(S::LeftArm) - std_rest(S::RightArm);
    const Vec3 shoulder_line = rest(R::LeftShoulder) - rest(R::RightShoulder);
    if (has(R::Spine) && top != R::Spine && has(top) && at(R::Spine) != at(R::Root)) {
      Rule& chest = rules_[at(R::Spine)];
      chest.kind = Rule::Offset;
      chest.a = index_of(S::Spine1);
      chest.offset = rest_offset(std_rest(std_top) - std_rest(S::Spine), std_shoulder_line, rest(top) - rest(R::Spine),
                                 shoulder_line);
    }
    if (neck && head) {
      Rule& rule = rules_[at(R::Neck)];
      rule.kind = Rule::Offset;
      rule.a = index_of(S::Neck);
      rule.offset = rest_offset(std_rest(S::Head) - std_rest(S::Neck), std_shoulder_line, rest(R::Head) - rest(R::Neck),
                                shoulder_line);
    }
    relative(neck ? R::Neck : R::Spine, R::Head, S::Neck1, S::Head);
  }

  void arm(const rig::Side& side) {
    const int start = rig::clavicle_start(skeleton_, roles_, rest_, side.shoulder);
    if (start >= 0) {
      rules_[start] = Rule{Rule::Swing,
                           index_of(side.clavicle),
                           -1,
                           -1,
                           Quat::Identity(),
                           rest(side.shoulder) - rest_[start],
                           std_rest(side.arm) - std_rest(side.clavicle)};
    }
    limb(side.shoulder, side.elbow, side.arm, side.forearm, Vec3::UnitZ());
    limb(side.elbow, side.wrist, side.forearm, side.hand, Vec3::UnitZ());
    if (has(side.hand_end)) {
      limb(side.wrist, side.hand_end, side.hand, side.finger_base, Vec3::UnitZ());
    } else {
      relative(side.elbow, side.wrist, side.forearm, side.hand);
    }
  }

  void leg(const rig::Side& side) {
    limb(side.hip, side.knee, side.up_leg, side.leg, Vec3::UnitZ());
    limb(side.knee, side.ankle, side.leg, side.foot, Vec3::UnitZ());
    if (has(side.toe_role)) {
      limb(side.ankle, side.toe_role, side.foot, side.toe, Vec3::UnitX());
      relative(side.ankle, side.toe_role, side.foot, side.toe);
    } else {
      relative(side.knee, side.ankle, side.leg, side.foot);
    }
  }

  const Skeleton& skeleton_;
  const JointRoleMap& roles_;
  std::vector<Vec3> rest_;
  Quat facing_;
  std::vector<Rule> rules_;
};

// The world rotation of joint `j` of the rig in one frame, from the standard world rotations `w`.
Quat world_of(const Rule& rule, const Quat& parent, const Quat* w, const std::vector<Quat>& rig_world) {
  switch (rule.kind) {
    case Rule::Offset:
      return (w[rule.a] * rule.offset).normalized();
    case Rule::Relative:
      return (rig_world[rule.ref] * (w[rule.a].conjugate() * w[rule.b])).normalized();
    case Rule::Swing: {
      const Vec3 now = w[rule.a] * rule.std_direction;
      const Vec3 was = parent * rule.rest_direction;
      if (now.norm() < rig::kTiny || was.norm() < rig::kTiny) return parent;
      return (Quat::FromTwoVectors(was, now) * parent).normalized();
    }
    case Rule::None:
      break;
  }
  return parent;
}

}  // namespace

Result<Motion> retarget_from_standard(const Motion& standard_motion, const Skeleton& rig, std::string_view rig_name) {
  const Skeleton& standard = standard_skeleton();
  if (standard_motion.joint_count != kStandardJointCount) {
    return Error{std::string(rig_name) + ": cannot retarget back: the motion is not on the standard skeleton (" +
                 std::to_string(standard_motion.joint_count) + " joints, expected " +
                 std::to_string(kStandardJointCount) + ")"};
  }
  const JointRoleMap roles = map_joint_roles(rig);
  if (rig.joint_count() == 0 || !roles.has(R::Root)) {
    return Error{std::string(rig_name) + ": cannot retarget onto this rig: it has no joint the hips role maps to"};
  }
  const std::vector<Rule> rules = RulePlanner(rig, roles).plan();
  const std::vector<Vec3> rest = rig::rest_positions_of(rig);
  float standard_leg = 0.0f;
  const float rig_leg = rig::leg_length(roles, rest, standard_leg);
  const float scale = rig_leg > rig::kTiny && standard_leg > rig::kTiny ? rig_leg / standard_leg
                                                                        : rig.rest_height() / standard.rest_height();

  Motion out;
  out.frame_rate = standard_motion.frame_rate;
  out.allocate(standard_motion.frame_count, rig.joint_count());
  std::vector<int> all(kStandardJointCount);
  for (int j = 0; j < kStandardJointCount; ++j) all[j] = j;
  const rig::PartialPose standard_pose(standard, standard_motion, all);
  std::array<float, 3 * kStandardJointCount> positions{};
  std::array<Quat, kStandardJointCount> world;
  std::vector<Quat> rig_world(rig.joints.size(), Quat::Identity());
  const int hips = roles[R::Root];
  for (int f = 0; f < standard_motion.frame_count; ++f) {
    standard_pose.pose(f, positions.data(), world.front().coeffs().data());
    for (int j = 0; j < rig.joint_count(); ++j) {
      const int parent = rig.joints[j].parent;
      const Quat parent_world = parent < 0 ? Quat::Identity() : rig_world[parent];
      rig_world[j] = world_of(rules[j], parent_world, world.data(), rig_world);
      out.local_rotation(f, j) = (parent_world.conjugate() * rig_world[j]).normalized();
    }
    // The joints above the hips keep their rest pose, so the root sits at the hips' place less their rest offset.
    out.root_position(f) = standard_motion.root_position(f) * scale - rest[hips];
  }
  return out;
}

}  // namespace mw

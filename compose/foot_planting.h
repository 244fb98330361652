// Planted feet through a transition. A foot on the floor at A's end pose and still on the floor at B's end pose
// (height within a few centimetres of its lowest, ankle or toe slower than a walking foot's stance) is kept where A
// left it: through the interpolated frames and on into B while B's own contact lasts, then released over a short
// blend while it swings (or as soon as keeping it would lower the root by more than max_root_drop_m). Each kept leg is
// solved with analytic two-bone IK on hip-knee-ankle, the knee staying in the plane of hip, target and its own blended
// position; the foot keeps A's global orientation. When the stance leg cannot reach, the body root is lowered along a
// smooth envelope until it can.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string_view>

#include "compose/interpolation.h"
#include "motion/motion.h"
#include "motion/skeleton.h"

namespace mw {

enum class FeetPolicy : unsigned char { Keep, Free };
std::string_view feet_policy_name(FeetPolicy feet);  // "keep", "free"
Result<FeetPolicy> parse_feet_policy(std::string_view name);
std::vector<std::string> feet_policy_names();

struct FootPlantOptions {
  double contact_height_m = 0.05;  // above the foot's lowest height in its clip
  double contact_speed_m_s = 0.5;  // horizontal speed of the ankle or toe
  double release_s = 0.15;         // blend back to the source once B's contact ends
  double reach = 0.995;            // the fraction of the leg's length the IK lets it stretch to
  double max_root_drop_m = 0.10;   // the most the body root is lowered for a kept leg; beyond, the foot is released
  double max_root_acceleration_m_s2 = 2.0;  // of the lowering: the drop is spread over as long as this needs
};

struct FootPlantReport {
  int feet_kept = 0;         // legs kept planted through this transition
  int frames_solved = 0;     // frames where a leg was solved
  double root_drop_m = 0.0;  // the largest lowering of the body root
};

// One leg of a skeleton: hip, knee and ankle joints (the knee a descendant of the hip, the ankle of the knee).
struct LegJoints {
  int hip = -1, knee = -1, ankle = -1;
};

// Analytic two-bone IK on frame `frame` of `motion`: turns the hip and the knee so the ankle reaches `target` (in
// world space; clamped between the folded leg and `reach` times its length along the hip-target line), the knee
// staying in the plane of the hip, the target and its present position, then gives the ankle the global rotation
// `foot`. Only the three joints' local rotations change. False (nothing changed) when the leg or the target is
// degenerate (a zero-length bone, the target on the hip).
bool solve_two_bone_ik(const Skeleton& skeleton, Motion& motion, int frame, const LegJoints& leg,
                       const Eigen::Vector3f& target, const Eigen::Quaternionf& foot, double reach = 0.995);

// `motion` is the composed motion with `layout` (A's frames before the transition, B's from its end); changed in
// place, only from the first interpolated frame on.
FootPlantReport plant_feet(const Skeleton& skeleton, Motion& motion, const TransitionLayout& layout,
                           const FootPlantOptions& options = {});

}  // namespace mw

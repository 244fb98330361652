// How the h interpolated frames of a transition go from A's end pose to B's (the frame arithmetic is the paper's,
// see interpolation.h; this is only the curve between the two end poses).
//   Linear (the paper, section 6.4): slerp / lerp at t = k / (h + 1). Every joint moves at constant speed, so its
//     velocity jumps at both seams.
//   Hermite: a Hermite curve per track, matching A's velocity at its end pose and B's at its end pose, on the
//     quintic basis with zero acceleration at both ends (h0 = 1 - 10t³ + 15t⁴ - 6t⁵, h1 = t - 6t³ + 8t⁴ - 3t⁵,
//     h2 = 10t³ - 15t⁴ + 6t⁵, h3 = -4t³ + 7t⁴ - 3t⁵): the cubic basis puts its largest acceleration right at the
//     seams, where the velocity-jump statistic looks; the quintic moves it into the transition. For rotations it
//     runs in the tangent (log) space of A's end rotation: q(t) = q_A exp(H(t)), with H(0) = 0,
//     H(1) = log(q_A⁻¹ q_B) and the end tangents the one-frame angular velocities (Kim, Kim and Shin, "A general
//     construction scheme for unit quaternion curves", SIGGRAPH 1995, in its simplest log-space form).
//   Inertial: inertialization (Bollo, "Inertialization: High-Performance Animation Transitions in Gears of War",
//     GDC 2018). The target is B, extrapolated backward from its end pose at its velocity there; A's offset from
//     it (position and rotation vector) and the offset's velocity decay to zero over the h + 1 steps along Bollo's
//     quintic x(t) = A t^5 + B t^4 + C t^3 + a0/2 t^2 + v0 t + x0 with a0 = (-8 v0 T - 20 x0) / T^2 and
//     x(T) = x'(T) = x''(T) = 0, per component (no shortening of T: B's end pose must land where the paper puts
//     it). The output leaves A with A's velocity and enters B with B's velocity and acceleration.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

enum class TransitionBlend : unsigned char { Linear, Hermite, Inertial };
std::string_view blend_name(TransitionBlend blend);  // "linear", "hermite", "inertial"
Result<TransitionBlend> parse_blend(std::string_view name);
std::vector<std::string> blend_names();

// One track at the transition's ends: A's frame before its end pose and the end pose, B's end pose and the frame
// after it (the end pose itself at a clip's edge, which means no velocity there).
template <class T>
struct TrackEnds {
  T a_before, a, b, b_after;
};

// Frame k = 1..h of a transition of h frames.
Eigen::Vector3f blend_vector(TransitionBlend blend, const TrackEnds<Eigen::Vector3f>& ends, int k, int h);
Eigen::Quaternionf blend_rotation(TransitionBlend blend, TrackEnds<Eigen::Quaternionf> ends, int k, int h);

// Rotation vector (axis times angle, |angle| <= pi) of a unit quaternion, and back.
Eigen::Vector3f quaternion_log(const Eigen::Quaternionf& q);
Eigen::Quaternionf quaternion_exp(const Eigen::Vector3f& v);

}  // namespace mw

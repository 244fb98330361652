// Synthetic motions with known boundaries: a small humanoid (CMU BVH joint names, arms hanging, facing +Z, left
// +X) and movements built from its joint rotations, joined one after another.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/skeleton.h"

namespace mw::synthetic {

inline constexpr double kPi = 3.14159265358979323846;

enum J {
  Hips,
  Spine,
  Neck,
  Head,
  LeftArm,
  LeftForeArm,
  LeftHand,
  RightArm,
  RightForeArm,
  RightHand,
  LeftUpLeg,
  LeftLeg,
  LeftFoot,
  LeftToeBase,
  RightUpLeg,
  RightLeg,
  RightFoot,
  RightToeBase,
  kJointCount
};

// `scale` multiplies every length (a taller or shorter performer).
inline Skeleton humanoid(float scale = 1.0f) {
  struct Def {
    const char* name;
    int parent;
    Eigen::Vector3f offset;
  };
  const Def defs[] = {{"Hips", -1, {0, 0, 0}},
                      {"Spine", Hips, {0, 0.1f, 0}},
                      {"Neck", Spine, {0, 0.4f, 0}},
                      {"Head", Neck, {0, 0.1f, 0}},
                      {"LeftArm", Spine, {0.18f, 0.35f, 0}},
                      {"LeftForeArm", LeftArm, {0, -0.28f, 0}},
                      {"LeftHand", LeftForeArm, {0, -0.25f, 0}},
                      {"RightArm", Spine, {-0.18f, 0.35f, 0}},
                      {"RightForeArm", RightArm, {0, -0.28f, 0}},
                      {"RightHand", RightForeArm, {0, -0.25f, 0}},
                      {"LeftUpLeg", Hips, {0.1f, -0.05f, 0}},
                      {"LeftLeg", LeftUpLeg, {0, -0.42f, 0}},
                      {"LeftFoot", LeftLeg, {0, -0.42f, 0}},
                      {"LeftToeBase", LeftFoot, {0, -0.05f, 0.12f}},
                      {"RightUpLeg", Hips, {-0.1f, -0.05f, 0}},
                      {"RightLeg", RightUpLeg, {0, -0.42f, 0}},
                      {"RightFoot", RightLeg, {0, -0.42f, 0}},
                      {"RightToeBase", RightFoot, {0, -0.05f, 0.12f}}};
  Skeleton skeleton;
  skeleton.source_format = "bvh";
  for (const Def& def : defs) {
    Joint joint;
    joint.name = def.name;
    joint.parent = def.parent;
    joint.offset = def.offset * scale;
    joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    if (def.parent < 0) {
      joint.channels.insert(joint.channels.begin(), {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    }
    skeleton.joints.push_back(joint);
  }
  skeleton.joints[Head].end_site = Eigen::Vector3f(0, 0.15f * scale, 0);
  skeleton.joints[LeftHand].end_site = Eigen::Vector3f(0, -0.08f * scale, 0);
  skeleton.joints[RightHand].end_site = Eigen::Vector3f(0, -0.08f * scale, 0);
  skeleton.joints[LeftToeBase].end_site = Eigen::Vector3f(0, 0, 0.05f * scale);
  skeleton.joints[RightToeBase].end_site = Eigen::Vector3f(0, 0, 0.05f * scale);
  return skeleton;
}

// One frame's pose: local rotations per joint and the root position.
struct Pose {
  std::vector<Eigen::Quaternionf> rotations =
      std::vector<Eigen::Quaternionf>(kJointCount, Eigen::Quaternionf::Identity());
  Eigen::Vector3f root = Eigen::Vector3f(0, 0.94f, 0);
};

// A movement: the pose at time t seconds from its start.
using Movement = std::function<Pose(double t)>;

inline Eigen::Quaternionf about(const Eigen::Vector3f& axis, double angle_rad) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(static_cast<float>(angle_rad), axis));
}

// Still, standing.
inline Movement stand() {
  return [](double) { return Pose{}; };
}

// Both arms raised sideways by `lift_rad` and swept round in horizontal circles at constant speed: no minimum of
// speed inside. `ramp_s` eases the speed in and out, so that the movement starts and ends at rest.
inline Movement arm_circles(double duration_s, double turns_per_s = 0.8, double lift_rad = 1.2, double ramp_s = 0.15) {
  return [=](double t) {
    Pose pose;
    // The phase integrates a speed that is eased at both ends, so the arms stand still there.
    const double in = std::min(t, ramp_s);
    const double out = std::max(0.0, t - (duration_s - ramp_s));
    const double phase = 2 * kPi * turns_per_s * (t - in + in * in / (2 * ramp_s) - out * out / (2 * ramp_s));
    pose.rotations[LeftArm] = about(Eigen::Vector3f::UnitY(), phase) * about(Eigen::Vector3f::UnitZ(), lift_rad);
    pose.rotations[RightArm] = about(Eigen::Vector3f::UnitY(), -phase) * about(Eigen::Vector3f::UnitZ(), -lift_rad);
    return pose;
  };
}

// Alternate knee lifts (marching on the spot), arms still.
inline Movement march(double lifts_per_s = 1.5) {
  return [=](double t) {
    Pose pose;
    const double s = std::sin(kPi * lifts_per_s * t);
    const double left = std::max(0.0, s) * 1.2;
    const double right = std::max(0.0, -s) * 1.2;
    pose.rotations[LeftUpLeg] = about(Eigen::Vector3f::UnitX(), -left);
    pose.rotations[LeftLeg] = about(Eigen::Vector3f::UnitX(), left * 1.2);
    pose.rotations[RightUpLeg] = about(Eigen::Vector3f::UnitX(), -right);
    pose.rotations[RightLeg] = about(Eigen::Vector3f::UnitX(), right * 1.2);
    return pose;
  };
}

// Deep knee bends with the arms held forward.
inline Movement squats(double per_s = 0.6) {
  return [=](double t) {
    Pose pose;
    const double bend = 0.5 * (1 - std::cos(2 * kPi * per_s * t)) * 1.1;
    pose.rotations[LeftUpLeg] = about(Eigen::Vector3f::UnitX(), -bend);
    pose.rotations[RightUpLeg] = about(Eigen::Vector3f::UnitX(), -bend);
    pose.rotations[LeftLeg] = about(Eigen::Vector3f::UnitX(), 2 * bend);
    pose.rotations[RightLeg] = about(Eigen::Vector3f::UnitX(), 2 * bend);
    pose.rotations[LeftFoot] = about(Eigen::Vector3f::UnitX(), -bend);
    pose.rotations[RightFoot] = about(Eigen::Vector3f::UnitX(), -bend);
    pose.rotations[LeftArm] = about(Eigen::Vector3f::UnitX(), -1.5);
    pose.rotations[RightArm] = about(Eigen::Vector3f::UnitX(), -1.5);
    pose.root.y() = static_cast<float>(0.94 - 0.84 * (1 - std::cos(bend)));
    return pose;
  };
}

// Side bends of the spine with the arms up.
inline Movement side_bends(double per_s = 0.5) {
  return [=](double t) {
    Pose pose;
    pose.rotations[Spine] = about(Eigen::Vector3f::UnitZ(), 0.5 * std::sin(2 * kPi * per_s * t));
    pose.rotations[LeftArm] = about(Eigen::Vector3f::UnitZ(), 2.8);
    pose.rotations[RightArm] = about(Eigen::Vector3f::UnitZ(), -2.8);
    return pose;
  };
}

struct Piece {
  Movement movement;
  double duration_s;
};

// Plays the pieces one after another at `frame_rate`; `blend_s` crossfades each piece into the next (slerp).
// Also turns the whole body by `yaw_rad` and places it at `origin`. Returns the frame at which each piece after
// the first begins (the known boundaries).
inline Motion join(const std::vector<Piece>& pieces, double frame_rate, std::vector<int>* starts = nullptr,
                   double blend_s = 0.0, double yaw_rad = 0.0, Eigen::Vector3f origin = Eigen::Vector3f::Zero(),
                   float scale = 1.0f) {
  double total_s = 0;
  std::vector<double> begin_s;
  for (const Piece& piece : pieces) {
    begin_s.push_back(total_s);
    total_s += piece.duration_s;
  }
  Motion motion;
  motion.frame_rate = frame_rate;
  motion.allocate(static_cast<int>(std::lround(total_s * frame_rate)), kJointCount);
  if (starts) {
    starts->clear();
    for (size_t i = 1; i < pieces.size(); ++i)
      starts->push_back(static_cast<int>(std::lround(begin_s[i] * frame_rate)));
  }
  const Eigen::Quaternionf turn = about(Eigen::Vector3f::UnitY(), yaw_rad);
  size_t piece = 0;
  for (int f = 0; f < motion.frame_count; ++f) {
    const double t = f / frame_rate;
    while (piece + 1 < pieces.size() && t >= begin_s[piece + 1]) ++piece;
    Pose pose = pieces[piece].movement(t - begin_s[piece]);
    if (blend_s > 0 && piece + 1 < pieces.size() && t > begin_s[piece + 1] - blend_s) {
      const float w = static_cast<float>((t - (begin_s[piece + 1] - blend_s)) / blend_s);
      const Pose next = pieces[piece + 1].movement(0.0);
      for (int j = 0; j < kJointCount; ++j) pose.rotations[j] = pose.rotations[j].slerp(w, next.rotations[j]);
      pose.root = (1 - w) * pose.root + w * next.root;
    }
    for (int j = 0; j < kJointCount; ++j)
      motion.local_rotation(f, j) = j == 0 ? turn * pose.rotations[j] : pose.rotations[j];
    motion.root_position(f) = origin + turn * (pose.root * scale);
  }
  return motion;
}

// Four behaviours of 6 s each (arm circles, squats, side bends, marching), crossfaded over 0.3 s: the session the
// behaviour-level methods are checked on. `joins` receives the three boundaries.
inline Motion four_behaviours(double frame_rate, std::vector<int>* joins) {
  return join({{arm_circles(6.0, 0.8), 6.0}, {squats(0.6), 6.0}, {side_bends(0.5), 6.0}, {march(1.5), 6.0}}, frame_rate,
              joins, 0.3);
}

}  // namespace mw::synthetic

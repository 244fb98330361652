#include "compose/foot_planting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "motion/body_root.h"
#include "motion/enum_names.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"

namespace mw {

namespace {

constexpr EnumName<FeetPolicy> kFeetPolicies[] = {{FeetPolicy::Keep, "keep"}, {FeetPolicy::Free, "free"}};

}  // namespace

std::string_view feet_policy_name(FeetPolicy feet) { return enum_name(kFeetPolicies, feet); }
Result<FeetPolicy> parse_feet_policy(std::string_view name) {
  return parse_enum_name(kFeetPolicies, name, "feet policy");
}
std::vector<std::string> feet_policy_names() { return enum_names(kFeetPolicies); }

namespace {

struct Leg {
  int hip = -1, knee = -1, ankle = -1, toe = -1;
};

bool is_ancestor(const Skeleton& skeleton, int ancestor, int joint) {
  for (int j = skeleton.joints[joint].parent; j >= 0; j = skeleton.joints[j].parent) {
    if (j == ancestor) return true;
  }
  return false;
}

std::vector<Leg> find_legs(const Skeleton& skeleton) {
  using R = JointRole;
  const JointRoleMap roles = map_joint_roles(skeleton);
  std::vector<Leg> legs;
  for (auto [hip, knee, ankle, toe] : {std::array{R::LeftHip, R::LeftKnee, R::LeftAnkle, R::LeftToe},
                                       std::array{R::RightHip, R::RightKnee, R::RightAnkle, R::RightToe}}) {
    Leg leg{roles[hip], roles[knee], roles[ankle], roles[toe]};
    if (leg.hip < 0 || leg.knee < 0 || leg.ankle < 0) continue;
    if (!is_ancestor(skeleton, leg.hip, leg.knee) || !is_ancestor(skeleton, leg.knee, leg.ankle)) continue;
    if (leg.toe >= 0 && !is_ancestor(skeleton, leg.ankle, leg.toe)) leg.toe = -1;
    legs.push_back(leg);
  }
  return legs;
}

// Global positions and rotations of one frame.
struct Pose {
  std::vector<float> positions, rotations;
  Eigen::Vector3f p(int j) const { return Eigen::Map<const Eigen::Vector3f>(&positions[3 * j]); }
  Eigen::Quaternionf q(int j) const { return Eigen::Map<const Eigen::Quaternionf>(&rotations[4 * j]); }
};

Pose pose_at(const Skeleton& skeleton, const Motion& motion, int frame) {
  Pose pose;
  pose.positions.resize(size_t(skeleton.joint_count()) * 3);
  pose.rotations.resize(size_t(skeleton.joint_count()) * 4);
  frame_global_pose(skeleton, motion, frame, pose.positions.data(), pose.rotations.data());
  return pose;
}

// Whether a foot is on the floor at `frame` of the part [begin, end) of the motion: its ankle or toe within the
// contact height of its lowest in the part, moving slower than the contact speed (to the neighbour `step` away).
class ContactDetector {
 public:
  ContactDetector(const std::vector<float>& positions, int joints, double fps, const FootPlantOptions& options)
      : positions_(positions), joints_(joints), fps_(fps), options_(options) {}

  bool on_floor(const Leg& leg, int frame, int begin, int end, int step) const {
    for (int point : {leg.ankle, leg.toe}) {
      if (point < 0) continue;
      const float lowest = lowest_height(point, begin, end);
      const int other = std::clamp(frame + step, begin, end - 1);
      Eigen::Vector3f move = at(other, point) - at(frame, point);
      move.y() = 0;
      const double speed = other == frame ? 0.0 : move.norm() * fps_;
      if (at(frame, point).y() <= lowest + options_.contact_height_m && speed <= options_.contact_speed_m_s) {
        return true;
      }
    }
    return false;
  }

  // The joint's lowest height over the frames [begin, end), computed once per part.
  float lowest_height(int joint, int begin, int end) const {
    const auto key = std::array{joint, begin, end};
    if (auto found = lowest_.find(key); found != lowest_.end()) return found->second;
    float lowest = INFINITY;
    for (int f = begin; f < end; ++f) lowest = std::min(lowest, at(f, joint).y());
    lowest_.emplace(key, lowest);
    return lowest;
  }

 private:
  Eigen::Vector3f at(int frame, int joint) const {
    return Eigen::Map<const Eigen::Vector3f>(&positions_[(size_t(frame) * joints_ + joint) * 3]);
  }
  const std::vector<float>& positions_;
  int joints_;
  double fps_;
  const FootPlantOptions& options_;
  mutable std::map<std::array<int, 3>, float> lowest_;
};

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

struct Plant {
  Leg leg;
  Eigen::Vector3f position;      // the ankle where A left it
  Eigen::Quaternionf rotation;   // the ankle's global rotation there
  Eigen::Quaternionf toe_local;  // the toe's local rotation there
  std::vector<double> weight;    // per output frame
};

// The drop of the hips that lets a leg of the given length reach `target` from `hip`.
double needed_drop(const Eigen::Vector3f& hip, const Eigen::Vector3f& target, double length) {
  const Eigen::Vector3f d = target - hip;
  const double horizontal2 = double(d.x()) * d.x() + double(d.z()) * d.z();
  if (d.norm() <= length || horizontal2 >= length * length) return 0.0;
  return std::max(0.0, -double(d.y()) - std::sqrt(length * length - horizontal2));
}

// Two-bone IK: turns the hip and knee joints so the ankle reaches `target` (clamped to the leg's reach), the knee
// staying in the plane of hip, target and its present position, then gives the ankle the global rotation `foot`.
template <class L>
bool solve_leg(const Skeleton& skeleton, Motion& motion, int frame, const Pose& pose, const L& leg,
               const Eigen::Vector3f& target, const Eigen::Quaternionf& foot, double reach) {
  const Eigen::Vector3f H = pose.p(leg.hip), K = pose.p(leg.knee), A = pose.p(leg.ankle);
  const float l1 = (K - H).norm(), l2 = (A - K).norm();
  if (l1 < 1e-5f || l2 < 1e-5f) return false;
  const Eigen::Vector3f to_target = target - H;
  if (to_target.norm() < 1e-5f) return false;
  const Eigen::Vector3f dir = to_target.normalized();
  const float d = std::clamp(to_target.norm(), std::abs(l1 - l2) + 1e-4f, float(reach) * (l1 + l2));
  Eigen::Vector3f pole = (K - H) - (K - H).dot(dir) * dir;
  if (pole.norm() < 1e-6f) pole = (A - K).cross(dir).cross(dir);
  if (pole.norm() < 1e-6f) return false;
  pole.normalize();
  const float x = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
  const float y = std::sqrt(std::max(0.0f, l1 * l1 - x * x));
  const Eigen::Vector3f knee = H + x * dir + y * pole, ankle = H + d * dir;
  const Eigen::Quaternionf r1 = Eigen::Quaternionf::FromTwoVectors(K - H, knee - H);
  const Eigen::Vector3f ankle_1 = H + r1 * (A - H);
  const Eigen::Quaternionf r2 = Eigen::Quaternionf::FromTwoVectors(ankle_1 - knee, ankle - knee);
  // New global rotations: joints from the hip down to the knee's parent turn by r1, from the knee down by r2 r1.
  const auto turned = [&](int joint) -> Eigen::Quaternionf {
    if (joint == leg.knee || is_ancestor(skeleton, leg.knee, joint)) return r2 * r1 * pose.q(joint);
    if (joint == leg.hip || is_ancestor(skeleton, leg.hip, joint)) return r1 * pose.q(joint);
    return pose.q(joint);
  };
  const int hip_parent = skeleton.joints[leg.hip].parent;
  const Eigen::Quaternionf hip_parent_q = hip_parent >= 0 ? pose.q(hip_parent) : Eigen::Quaternionf::Identity();
  motion.local_rotation(frame, leg.hip) = (hip_parent_q.conjugate() * turned(leg.hip)).normalized();
  motion.local_rotation(frame, leg.knee) =
      (turned(skeleton.joints[leg.knee].parent).conjugate() * turned(leg.knee)).normalized();
  motion.local_rotation(frame, leg.ankle) = (turned(skeleton.joints[leg.ankle].parent).conjugate() * foot).normalized();
  return true;
}

// The feet kept through the transition [begin, end) and their weight per output frame.
//  - On the floor at A's end pose and at B's: held where A left it through the transition and on into B while B's
//    contact lasts, then released over `release` frames.
//  - On the floor on one side only: held where that side has it while the blended foot stays low (within the
//    contact height of that side's lowest), and moved to the free side's pose over `release` frames (fewer where
//    the transition is shorter) once it has lifted, so that it travels in the air rather than along the floor. A
//    foot that never lifts during the transition is left to the blend.
std::vector<Plant> plan_plants(const Skeleton& skeleton, const Motion& motion, const std::vector<float>& positions,
                               const ContactDetector& contact, int begin, int end, int release,
                               const FootPlantOptions& options) {
  const int frames = motion.frame_count, joints = motion.joint_count;
  const auto height = [&](int f, int joint) { return positions[(size_t(f) * joints + joint) * 3 + 1]; };
  const auto lowest = [&](int joint, int from, int to) { return contact.lowest_height(joint, from, to); };
  const auto plant_at = [&](const Leg& leg, int frame) {
    const Pose pose = pose_at(skeleton, motion, frame);
    return Plant{
        leg, pose.p(leg.ankle), pose.q(leg.ankle),
        leg.toe >= 0 ? Eigen::Quaternionf(motion.local_rotation(frame, leg.toe)) : Eigen::Quaternionf::Identity(),
        std::vector<double>(frames, 0.0)};
  };
  std::vector<Plant> plants;
  for (const Leg& leg : find_legs(skeleton)) {
    const bool on_a = contact.on_floor(leg, begin - 1, 0, begin, -1);
    const bool on_b = contact.on_floor(leg, end, end, frames, 1);
    if (on_a && on_b) {
      Plant plant = plant_at(leg, begin - 1);
      int last = end;
      while (last + 1 < frames && contact.on_floor(leg, last + 1, end, frames, 1)) ++last;
      for (int f = begin; f <= last; ++f) plant.weight[f] = 1.0;
      for (int r = 1; r <= release && last + r < frames; ++r)
        plant.weight[last + r] = 1.0 - smoothstep(r / (release + 1.0));
      plants.push_back(std::move(plant));
    } else if (on_a) {
      const float low = lowest(leg.ankle, 0, begin) + float(options.contact_height_m);
      int lift = begin;
      while (lift < end && height(lift, leg.ankle) <= low) ++lift;
      if (lift == end) continue;
      Plant plant = plant_at(leg, begin - 1);
      const int ramp = std::min(release, end - lift);
      for (int f = begin; f < lift; ++f) plant.weight[f] = 1.0;
      for (int r = 0; r < ramp; ++r) plant.weight[lift + r] = 1.0 - smoothstep((r + 1.0) / (ramp + 1.0));
      plants.push_back(std::move(plant));
    } else if (on_b) {
      const float low = lowest(leg.ankle, end, frames) + float(options.contact_height_m);
      int land = end - 1;
      while (land >= begin && height(land, leg.ankle) <= low) --land;
      if (land < begin) continue;
      Plant plant = plant_at(leg, end);
      const int ramp = std::min(release, land - begin + 1);
      for (int f = land + 1; f < end; ++f) plant.weight[f] = 1.0;
      for (int r = 0; r < ramp; ++r) plant.weight[land - r] = 1.0 - smoothstep((r + 1.0) / (ramp + 1.0));
      plants.push_back(std::move(plant));
    }
  }
  return plants;
}

}  // namespace

bool solve_two_bone_ik(const Skeleton& skeleton, Motion& motion, int frame, const LegJoints& leg,
                       const Eigen::Vector3f& target, const Eigen::Quaternionf& foot, double reach) {
  const int joints = skeleton.joint_count();
  for (int j : {leg.hip, leg.knee, leg.ankle}) {
    if (j < 0 || j >= joints) return false;
  }
  if (!is_ancestor(skeleton, leg.hip, leg.knee) || !is_ancestor(skeleton, leg.knee, leg.ankle)) return false;
  return solve_leg(skeleton, motion, frame, pose_at(skeleton, motion, frame), leg, target, foot, reach);
}

namespace {

// The last frame at which any plant holds its foot (at least `begin`).
int last_planted_frame(const std::vector<Plant>& plants, int begin, int frames) {
  int last_frame = begin;
  for (const Plant& plant : plants) {
    for (int f = begin; f < frames; ++f) {
      if (plant.weight[f] > 0) last_frame = std::max(last_frame, f);
    }
  }
  return last_frame;
}

// Pass 1: how far the body root must come down at each frame for each kept leg to reach. A foot the leg could reach
// only with the root lower than max_root_drop_m is released from that frame on (the body has walked on: the foot
// steps instead of dragging the body down), fading out over twice `release` frames.
std::vector<double> root_drops(const Skeleton& skeleton, const Motion& motion, std::vector<Plant>& plants, int begin,
                               int last_frame, int release, const FootPlantOptions& options) {
  const int frames = motion.frame_count;
  std::vector<double> drop(frames, 0.0);
  for (int f = begin; f <= last_frame; ++f) {
    const Pose pose = pose_at(skeleton, motion, f);
    for (Plant& plant : plants) {
      if (plant.weight[f] <= 0) continue;
      const Leg& leg = plant.leg;
      const double length =
          options.reach * ((pose.p(leg.knee) - pose.p(leg.hip)).norm() + (pose.p(leg.ankle) - pose.p(leg.knee)).norm());
      const auto needed = [&] {
        const Eigen::Vector3f target =
            pose.p(leg.ankle) + float(plant.weight[f]) * (plant.position - pose.p(leg.ankle));
        return needed_drop(pose.p(leg.hip), target, length);
      };
      double need = needed();
      if (need > options.max_root_drop_m) {
        const double from = plant.weight[f];
        for (int g = f; g < frames; ++g) {
          const double fade = g - f < 2 * release ? 1.0 - smoothstep((g - f + 1.0) / (2 * release + 1.0)) : 0.0;
          plant.weight[g] = std::min(plant.weight[g], from * fade);
        }
        need = plant.weight[f] > 0 ? needed() : 0.0;
      }
      drop[f] = std::max(drop[f], std::min(need, options.max_root_drop_m));
    }
  }
  return drop;
}

// Lowers the body root by a smooth envelope over the drops. The envelope's half-width: at least 0.2 s, and wide
// enough that lowering the whole body by the largest drop accelerates it by at most max_root_acceleration_m_s2 (a
// cos² bump of height d and half-width w peaks at π² d / (2 w²)): every joint moves with the root, so a fast drop is
// a velocity jump of the whole body. The report gets the deepest lowering.
void lower_root(const BodyRoot& root, Motion& motion, const std::vector<double>& drop, int begin, int last_frame,
                const FootPlantOptions& options, FootPlantReport& report) {
  const int frames = motion.frame_count;
  const double largest_drop = *std::max_element(drop.begin(), drop.end());
  const double width_s =
      std::max(0.2, std::numbers::pi * std::sqrt(largest_drop / (2.0 * options.max_root_acceleration_m_s2)));
  const int width = std::max(1, int(std::lround(width_s * motion.frame_rate)));
  for (int f = begin; f < std::min(frames, last_frame + width + 1); ++f) {
    double envelope = 0.0;
    for (int g = std::max(begin, f - width); g <= std::min(last_frame, f + width); ++g) {
      const double c = std::cos(0.5 * std::numbers::pi * (f - g) / (width + 1.0));
      envelope = std::max(envelope, drop[g] * c * c);
    }
    envelope *= smoothstep((f - begin + 1.0) / width);
    if (envelope <= 0) continue;
    RootTransform transform = body_root_transform(root, motion, f);
    transform.position.y() -= float(envelope);
    set_body_root_transform(root, motion, f, transform);
    report.root_drop_m = std::max(report.root_drop_m, envelope);
  }
}

// Pass 2: each kept leg reaches for its plant by its weight, the foot and toe turning to the plant's rotations.
void solve_planted_legs(const Skeleton& skeleton, Motion& motion, const std::vector<Plant>& plants, int begin,
                        int last_frame, const FootPlantOptions& options, FootPlantReport& report) {
  for (int f = begin; f <= last_frame; ++f) {
    for (const Plant& plant : plants) {
      const double w = plant.weight[f];
      if (w <= 0) continue;
      const Pose pose = pose_at(skeleton, motion, f);
      const Leg& leg = plant.leg;
      const Eigen::Vector3f target = pose.p(leg.ankle) + float(w) * (plant.position - pose.p(leg.ankle));
      const Eigen::Quaternionf foot = pose.q(leg.ankle).slerp(float(w), plant.rotation);
      solve_leg(skeleton, motion, f, pose, leg, target, foot, options.reach);
      if (leg.toe >= 0) {
        motion.local_rotation(f, leg.toe) =
            Eigen::Quaternionf(motion.local_rotation(f, leg.toe)).slerp(float(w), plant.toe_local).normalized();
      }
      ++report.frames_solved;
    }
  }
}

}  // namespace

FootPlantReport plant_feet(const Skeleton& skeleton, Motion& motion, const TransitionLayout& layout,
                           const FootPlantOptions& options) {
  FootPlantReport report;
  const int begin = layout.transition_begin_frame, end = layout.transition_end_frame, frames = motion.frame_count;
  if (begin < 1 || end >= frames || motion.frame_rate <= 0) return report;
  const std::vector<float> positions = global_positions(skeleton, motion);
  const ContactDetector contact(positions, motion.joint_count, motion.frame_rate, options);
  const int release = std::max(1, int(std::lround(options.release_s * motion.frame_rate)));

  std::vector<Plant> plants = plan_plants(skeleton, motion, positions, contact, begin, end, release, options);
  report.feet_kept = int(plants.size());
  if (plants.empty()) return report;
  const int last_frame = last_planted_frame(plants, begin, frames);

  // The body root comes down as far as the kept legs need, smoothly, then the legs reach for their plants.
  const BodyRoot root = find_body_root(skeleton);
  const std::vector<double> drop = root_drops(skeleton, motion, plants, begin, last_frame, release, options);
  lower_root(root, motion, drop, begin, last_frame, options, report);
  solve_planted_legs(skeleton, motion, plants, begin, last_frame, options, report);
  return report;
}

}  // namespace mw

#include "segment/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "motion/body_frame.h"
#include "motion/body_root.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

constexpr JointRole kRequiredRoles[] = {JointRole::Root,      JointRole::LeftHip,   JointRole::RightHip,
                                        JointRole::Head,      JointRole::LeftWrist, JointRole::RightWrist,
                                        JointRole::LeftAnkle, JointRole::RightAnkle};
// Feature roles in a fixed order; the optional ones are skipped when absent. The hips are left out of the
// features: they are rigid with the root and would only add dimensions without variance.
constexpr JointRole kFeatureRoles[] = {JointRole::Head,       JointRole::LeftShoulder, JointRole::RightShoulder,
                                       JointRole::LeftElbow,  JointRole::RightElbow,   JointRole::LeftWrist,
                                       JointRole::RightWrist, JointRole::LeftKnee,     JointRole::RightKnee,
                                       JointRole::LeftAnkle,  JointRole::RightAnkle,   JointRole::LeftToe,
                                       JointRole::RightToe};

// The mean squared speed of the tracked points (`world`: [frames x tracked x 3], in body sizes) per frame.
std::vector<float> body_energy(const std::vector<float>& world, int frames, int tracked, float rate) {
  std::vector<float> energy(frames, 0.0f);
  // Speed from the lesser of the backward and forward differences, then a 3-frame median: one bad frame (a
  // T-pose prepended to the take, a marker swap) then leaves no spike that would pass for movement.
  auto squared_speed = [&](int a, int b) {
    const float* p = world.data() + static_cast<size_t>(a) * tracked * 3;
    const float* q = world.data() + static_cast<size_t>(b) * tracked * 3;
    float sum = 0.0f;
    for (int k = 0; k < tracked * 3; ++k) {
      const float v = (q[k] - p[k]) * rate;
      sum += v * v;
    }
    return sum / static_cast<float>(tracked);
  };
  std::vector<float> raw(frames, 0.0f);
  for (int f = 0; f < frames && frames > 1; ++f) {
    const float backward = f > 0 ? squared_speed(f - 1, f) : std::numeric_limits<float>::max();
    const float forward = f + 1 < frames ? squared_speed(f, f + 1) : std::numeric_limits<float>::max();
    raw[f] = std::min(backward, forward);
  }
  for (int f = 0; f < frames; ++f) {
    if (frames < 3) {
      energy[f] = raw[f];
      continue;
    }
    // The window moves inwards at the ends, so that the first and last frames are filtered too.
    const int first = std::clamp(f - 1, 0, frames - 3);
    const float a = raw[first];
    const float b = raw[first + 1];
    const float c = raw[first + 2];
    energy[f] = std::max(std::min(a, b), std::min(std::max(a, b), c));
  }
  return energy;
}

}  // namespace

Result<BodySignals> body_signals(const Skeleton& skeleton, const Motion& motion) {
  if (skeleton.joint_count() != motion.joint_count) {
    return Error{"segment: the motion has " + std::to_string(motion.joint_count) + " joints, the skeleton " +
                 std::to_string(skeleton.joint_count())};
  }
  if (!(motion.frame_rate > 0)) return Error{"segment: the motion has no frame rate"};
  const JointRoleMap map = map_joint_roles(skeleton);
  std::string missing;
  for (JointRole role : kRequiredRoles) {
    if (!map.has(role)) missing += std::string(missing.empty() ? "" : ", ") + std::string(joint_role_name(role));
  }
  if (!missing.empty()) return Error{"segment: the skeleton has no joint for " + missing};
  // The body's size along its rest bones (root to head plus hip to ankle), the measure the rest of the library
  // scales bodies by; the rest pose's vertical extent where the chains are not known.
  const BodyLengths lengths = rest_body_lengths(skeleton, map);
  const double height_m = lengths.known() ? lengths.body_m() : skeleton.rest_height();
  if (!std::isfinite(height_m) || height_m < 0.1) {
    return Error{"segment: the skeleton's body size (" + std::to_string(height_m) + " m) is too small to scale by"};
  }

  BodySignals signals;
  signals.frame_rate = motion.frame_rate;
  signals.frame_count = motion.frame_count;
  signals.height_m = height_m;
  std::vector<int> feature_joints;
  for (JointRole role : kFeatureRoles) {
    if (!map.has(role)) continue;
    signals.roles.push_back(role);
    feature_joints.push_back(map[role]);
  }
  const int roles = static_cast<int>(feature_joints.size());
  signals.feature_count = 3 * roles + 1;
  const int frames = motion.frame_count;
  signals.pose_features.resize(static_cast<size_t>(frames) * signals.feature_count);
  signals.energy.assign(frames, 0.0f);
  signals.root_track.resize(static_cast<size_t>(frames) * BodySignals::kRootTrackValues);
  if (frames == 0) return signals;

  // World positions of the root and the feature roles, kept for the speeds below.
  const int tracked = roles + 1;
  std::vector<float> world(static_cast<size_t>(frames) * tracked * 3);
  std::vector<float> positions(static_cast<size_t>(skeleton.joint_count()) * 3);
  std::vector<float> rotations(static_cast<size_t>(skeleton.joint_count()) * 4);
  const int root = body_root_joint(skeleton);  // the hips, with every joint above them folded in (global pose)
  const int left_hip = map[JointRole::LeftHip];
  const int right_hip = map[JointRole::RightHip];
  const float inverse_height = static_cast<float>(1.0 / height_m);
  HeadingTracker heading;
  for (int f = 0; f < frames; ++f) {
    frame_global_pose(skeleton, motion, f, positions.data(), rotations.data());
    auto joint = [&](int j) { return Eigen::Map<const Eigen::Vector3f>(positions.data() + 3 * j); };
    const Eigen::Vector3f root_position = joint(root);
    // Heading from the line across the hips, which every skeleton has, rather than the root's rotation, whose
    // rest orientation differs between rigs; a frame edge-on keeps the previous frame's.
    const BodyHeading& facing = heading.update(joint(left_hip) - joint(right_hip));
    float* out = signals.pose_features.data() + static_cast<size_t>(f) * signals.feature_count;
    float* w = world.data() + static_cast<size_t>(f) * tracked * 3;
    for (int r = 0; r < tracked; ++r) {
      const Eigen::Vector3f p = joint(r < roles ? feature_joints[r] : root);
      w[3 * r + 0] = p.x() * inverse_height;
      w[3 * r + 1] = p.y() * inverse_height;
      w[3 * r + 2] = p.z() * inverse_height;
      if (r == roles) break;
      // In the heading frame: x the body's left, y up, z its forward.
      const Eigen::Vector3f d = facing.to_heading_frame((p - root_position) * inverse_height);
      out[3 * r + 0] = d.x();
      out[3 * r + 1] = d.y();
      out[3 * r + 2] = d.z();
    }
    out[3 * roles] = root_position.y() * inverse_height;
    float* track = signals.root_track.data() + static_cast<size_t>(f) * BodySignals::kRootTrackValues;
    track[0] = root_position.x() * inverse_height;
    track[1] = root_position.z() * inverse_height;
    track[2] = facing.left.x();
    track[3] = facing.left.z();
  }

  signals.energy = body_energy(world, frames, tracked, static_cast<float>(motion.frame_rate));
  return signals;
}

}  // namespace mw

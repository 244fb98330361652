#include "compose/seam_quality.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "compose/root_alignment.h"
#include "compose/transition_blend.h"
#include "motion/body_root.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

// The velocity-jump statistic of every frame with two neighbours (0 at the edges).
std::vector<double> velocity_jumps(const std::vector<float>& positions, int frames, int joints, double frame_rate) {
  std::vector<double> jumps(frames, 0.0);
  for (int f = 1; f + 1 < frames; ++f) {
    double sum = 0.0;
    for (int j = 0; j < joints; ++j) {
      const auto p = [&](int frame) {
        return Eigen::Map<const Eigen::Vector3f>(&positions[(size_t(frame) * joints + j) * 3]).cast<double>();
      };
      sum += (p(f + 1) - 2.0 * p(f) + p(f - 1)).norm();
    }
    jumps[f] = sum / joints * frame_rate;
  }
  return jumps;
}

// The joint-angle acceleration statistic of every frame with two neighbours (0 at the edges).
std::vector<double> angular_accelerations(const Motion& motion) {
  std::vector<double> out(motion.frame_count, 0.0);
  const double fps2 = motion.frame_rate * motion.frame_rate;
  for (int f = 1; f + 1 < motion.frame_count; ++f) {
    double sum = 0.0;
    for (int j = 0; j < motion.joint_count; ++j) {
      const Eigen::Quaternionf before(motion.local_rotation(f - 1, j)), now(motion.local_rotation(f, j)),
          after(motion.local_rotation(f + 1, j));
      sum += (quaternion_log(now.conjugate() * after) - quaternion_log(before.conjugate() * now)).norm();
    }
    out[f] = motion.joint_count > 0 ? sum / motion.joint_count * fps2 : 0.0;
  }
  return out;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, size_t(p * double(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

std::vector<int> foot_joints(const Skeleton& skeleton) {
  const JointRoleMap roles = map_joint_roles(skeleton);
  std::vector<int> feet;
  for (JointRole role : {JointRole::LeftAnkle, JointRole::RightAnkle, JointRole::LeftToe, JointRole::RightToe}) {
    if (roles.has(role) && std::find(feet.begin(), feet.end(), roles[role]) == feet.end()) feet.push_back(roles[role]);
  }
  return feet;
}

// Horizontal travel of the feet between frames f-1 and f while both are on the floor, per step f in [begin, end).
std::vector<double> foot_sliding_steps(const std::vector<float>& positions, int frames, int joints,
                                       const std::vector<int>& feet, double contact_height_m) {
  std::vector<double> steps(frames, 0.0);
  for (int foot : feet) {
    float lowest = INFINITY;
    for (int f = 0; f < frames; ++f) lowest = std::min(lowest, positions[(size_t(f) * joints + foot) * 3 + 1]);
    for (int f = 1; f < frames; ++f) {
      const float* now = &positions[(size_t(f) * joints + foot) * 3];
      const float* before = &positions[(size_t(f - 1) * joints + foot) * 3];
      if (now[1] > lowest + contact_height_m || before[1] > lowest + contact_height_m) continue;
      steps[f] += std::hypot(double(now[0]) - before[0], double(now[2]) - before[2]);
    }
  }
  return steps;
}

}  // namespace

SeamQuality measure_seam_quality(const Skeleton& skeleton, const Motion& composed, const TransitionLayout& layout,
                                 const Motion& a, const Motion& b, const SeamOptions& options) {
  SeamQuality quality;
  const int joints = composed.joint_count;
  const double fps = composed.frame_rate;
  const std::vector<float> positions = global_positions(skeleton, composed);
  const std::vector<double> jumps = velocity_jumps(positions, composed.frame_count, joints, fps);
  // The seams lie between the last frame of A and the first interpolated frame, and between the last interpolated
  // frame and B's pose frame: the statistic at the frames on either side of each sees the seam.
  for (int f : {layout.transition_begin_frame - 1, layout.transition_begin_frame, layout.transition_end_frame - 1,
                layout.transition_end_frame}) {
    if (f >= 0 && f < composed.frame_count) quality.velocity_jump_m_s = std::max(quality.velocity_jump_m_s, jumps[f]);
  }
  std::vector<double> source;
  double source_sliding = 0.0;
  int source_steps = 0;
  const std::vector<int> feet = foot_joints(skeleton);
  for (const Motion* clip : {&a, &b}) {
    const std::vector<float> clip_positions = global_positions(skeleton, *clip);
    const std::vector<double> clip_jumps = velocity_jumps(clip_positions, clip->frame_count, joints, clip->frame_rate);
    if (clip->frame_count > 2) source.insert(source.end(), clip_jumps.begin() + 1, clip_jumps.end() - 1);
    const std::vector<double> slides =
        foot_sliding_steps(clip_positions, clip->frame_count, joints, feet, options.contact_height_m);
    for (int f = 1; f < clip->frame_count; ++f) source_sliding += slides[f];
    source_steps += std::max(0, clip->frame_count - 1);
  }
  if (!source.empty()) quality.source_velocity_jump_m_s = percentile(source, options.percentile);
  quality.velocity_jump_ratio =
      quality.source_velocity_jump_m_s > 0 ? quality.velocity_jump_m_s / quality.source_velocity_jump_m_s : 0.0;

  // Foot sliding over the transition's h + 1 steps (into the first interpolated frame, out into B's pose frame).
  const std::vector<double> slides =
      foot_sliding_steps(positions, composed.frame_count, joints, feet, options.contact_height_m);
  const int first_step = std::max(1, layout.transition_begin_frame);
  const int last_step = std::min(composed.frame_count - 1, layout.transition_end_frame);
  for (int f = first_step; f <= last_step; ++f) quality.foot_sliding_m += slides[f];
  if (source_steps > 0) quality.source_foot_sliding_m = source_sliding / source_steps * (last_step - first_step + 1);

  // Joint-angle acceleration from A's end pose through B's end pose, against the sources'.
  const std::vector<double> accelerations = angular_accelerations(composed);
  for (int f = std::max(1, layout.transition_begin_frame - 1); f <= last_step && f + 1 < composed.frame_count; ++f) {
    quality.joint_acceleration_peak_rad_s2 = std::max(quality.joint_acceleration_peak_rad_s2, accelerations[f]);
  }
  std::vector<double> source_accelerations;
  for (const Motion* clip : {&a, &b}) {
    const std::vector<double> clip_accelerations = angular_accelerations(*clip);
    if (clip->frame_count > 2) {
      source_accelerations.insert(source_accelerations.end(), clip_accelerations.begin() + 1,
                                  clip_accelerations.end() - 1);
    }
  }
  quality.source_joint_acceleration_rad_s2 = percentile(std::move(source_accelerations), options.percentile);

  // Root spin: heading across the transition, from A's pose frame to B's, against A's pose frame.
  if (layout.transition_begin_frame >= 1) {
    const BodyRoot root = find_body_root(skeleton);
    const auto root_heading = [&](int frame) {
      return rotation_heading_rad(body_root_transform(root, composed, frame).rotation, root.forward_local);
    };
    const double heading = root_heading(layout.transition_begin_frame - 1);
    for (int f = layout.transition_begin_frame; f <= last_step; ++f) {
      const double spin = std::abs(wrap_heading_rad(root_heading(f) - heading));
      quality.root_spin_rad = std::max(quality.root_spin_rad, spin);
    }
  }
  return quality;
}

}  // namespace mw

#include "compose/interpolation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "motion/enum_names.h"

namespace mw {

namespace {

constexpr EnumName<InterpolationPolicy> kPolicies[] = {{InterpolationPolicy::AddFrameMix, "add"},
                                                       {InterpolationPolicy::FrontFrameMix, "front"},
                                                       {InterpolationPolicy::BackFrameMix, "back"}};
constexpr EnumName<RootMotion> kRootMotions[] = {
    {RootMotion::Hold, "hold"}, {RootMotion::Carry, "carry"}, {RootMotion::Auto, "auto"}};

}  // namespace

std::string_view policy_name(InterpolationPolicy policy) { return enum_name(kPolicies, policy); }
Result<InterpolationPolicy> parse_policy(std::string_view name) { return parse_enum_name(kPolicies, name, "policy"); }
std::vector<std::string> policy_names() { return enum_names(kPolicies); }

std::string_view root_motion_name(RootMotion root_motion) { return enum_name(kRootMotions, root_motion); }
Result<RootMotion> parse_root_motion(std::string_view name) {
  return parse_enum_name(kRootMotions, name, "root motion");
}
std::vector<std::string> root_motion_names() { return enum_names(kRootMotions); }

RootMotion resolved_root_motion(RootMotion root_motion, TransitionBlend blend) {
  if (root_motion != RootMotion::Auto) return root_motion;
  return blend == TransitionBlend::Linear ? RootMotion::Hold : RootMotion::Carry;
}

Result<TransitionLayout> plan_transition(int a_frame_count, int b_frame_count, JoinFrames join,
                                         InterpolationPolicy policy, int transition_frames) {
  const int h = transition_frames;
  if (h < 0) return Error{"transition frames must be >= 0, not " + std::to_string(h)};
  if (join.a_frame < 0 || join.a_frame >= a_frame_count) {
    return Error{"A's joining frame " + std::to_string(join.a_frame) + " is not within [0, " +
                 std::to_string(a_frame_count) + ")"};
  }
  if (join.b_frame < 0 || join.b_frame >= b_frame_count) {
    return Error{"B's joining frame " + std::to_string(join.b_frame) + " is not within [0, " +
                 std::to_string(b_frame_count) + ")"};
  }
  const int n = join.a_frame + 1, m = b_frame_count - join.b_frame;
  TransitionLayout layout;
  layout.policy = policy;
  layout.transition_frames = h;
  layout.a_pose_frame = join.a_frame;
  layout.b_pose_frame = join.b_frame;
  switch (policy) {
    case InterpolationPolicy::AddFrameMix:
      layout.output_frames = n + h + m;
      break;
    case InterpolationPolicy::FrontFrameMix:
      if (n - 1 - h < 0) {
        return Error{"front policy: A keeps " + std::to_string(n) + " frames, too few for " + std::to_string(h) +
                     " interpolation frames"};
      }
      layout.a_pose_frame = n - 1 - h;
      layout.output_frames = n + m;
      break;
    case InterpolationPolicy::BackFrameMix:
      if (h >= m) {
        return Error{"back policy: B keeps " + std::to_string(m) + " frames, too few for " + std::to_string(h) +
                     " interpolation frames"};
      }
      layout.b_pose_frame = join.b_frame + h;
      layout.output_frames = n + m;
      break;
  }
  layout.transition_begin_frame = layout.a_pose_frame + 1;
  layout.transition_end_frame = layout.transition_begin_frame + h;
  return layout;
}

JoinFrames join_for_end_poses(InterpolationPolicy policy, int transition_frames, int a_pose_frame, int b_pose_frame) {
  switch (policy) {
    case InterpolationPolicy::FrontFrameMix:
      return {a_pose_frame + transition_frames, b_pose_frame};
    case InterpolationPolicy::BackFrameMix:
      return {a_pose_frame, b_pose_frame - transition_frames};
    case InterpolationPolicy::AddFrameMix:
      break;
  }
  return {a_pose_frame, b_pose_frame};
}

namespace {

// The body root's travel per frame in X-Z at a frame, from its neighbour on the given side (0 at a clip's edge).
Eigen::Vector3f root_step_xz(const BodyRoot& root, const Motion& motion, int frame, bool forward) {
  const int other = forward ? frame + 1 : frame - 1;
  if (other < 0 || other >= motion.frame_count) return Eigen::Vector3f::Zero();
  const Eigen::Vector3f here = body_root_transform(root, motion, frame).position;
  const Eigen::Vector3f there = body_root_transform(root, motion, other).position;
  Eigen::Vector3f step = forward ? Eigen::Vector3f(there - here) : Eigen::Vector3f(here - there);
  step.y() = 0.0f;
  return step;
}

void copy_frame(const Motion& from, int from_frame, Motion& to, int to_frame) {
  to.root_position(to_frame) = from.root_position(from_frame);
  for (int j = 0; j < from.joint_count; ++j) to.local_rotation(to_frame, j) = from.local_rotation(from_frame, j);
  for (size_t s = 0; s < from.translated_joints.size(); ++s) {
    to.joint_translation(to_frame, int(s)) = from.joint_translation(from_frame, int(s));
  }
}

}  // namespace

Result<ComposedMotion> compose_motions(const Motion& a, const Motion& b, JoinFrames join,
                                       const InterpolationOptions& options) {
  if (a.joint_count != b.joint_count) {
    return Error{"A has " + std::to_string(a.joint_count) + " joints and B " + std::to_string(b.joint_count) +
                 ": both motions must be of one skeleton"};
  }
  if (a.translated_joints != b.translated_joints) return Error{"A and B animate different joint translations"};
  if (std::abs(a.frame_rate - b.frame_rate) > 1e-6 * a.frame_rate) {
    return Error{"A runs at " + std::to_string(a.frame_rate) + " fps and B at " + std::to_string(b.frame_rate) +
                 " fps: resample one first"};
  }
  auto layout = plan_transition(a.frame_count, b.frame_count, join, options.policy, options.transition_frames);
  if (!layout) return layout.error();
  const int h = layout->transition_frames;
  const int i = layout->a_pose_frame, j = layout->b_pose_frame;

  ComposedMotion out;
  out.layout = *layout;
  const BodyRoot root = options.body_root ? *options.body_root : joint0_body_root(options.root_forward_local);
  const Eigen::Vector3f& forward = root.forward_local;
  // Section 6.3 at the end poses, on the body's root.
  out.b_alignment = align_root(root, a, i, b, j);
  if (resolved_root_motion(options.root_motion, options.blend) == RootMotion::Carry) {
    // The root crosses the h + 1 steps of the transition at the mean of A's last and B's first velocity.
    const Eigen::Vector3f step_a = root_step_xz(root, a, i, false);
    const Eigen::Vector3f step_b = out.b_alignment.rotation() * root_step_xz(root, b, j, true);
    const Eigen::Vector3f travel = 0.5f * (step_a + step_b) * float(h + 1);
    out.b_alignment.dx_m += travel.x();
    out.b_alignment.dz_m += travel.z();
  }
  Motion aligned_b = b;
  apply_root_alignment(root, aligned_b, out.b_alignment);

  Motion& motion = out.motion;
  motion.allocate(layout->output_frames, a.joint_count, a.translated_joints);
  motion.frame_rate = a.frame_rate;
  int f = 0;
  for (int k = 0; k <= i; ++k) copy_frame(a, k, motion, f++);

  // Each track's ends: A's frame before its end pose and the end pose, B's end pose and the frame after it.
  const int a_before = std::max(0, i - 1), b_after = std::min(b.frame_count - 1, j + 1);
  const auto track = [&](auto sample) {
    using T = std::decay_t<decltype(sample(a, 0))>;
    return TrackEnds<T>{sample(a, a_before), sample(a, i), sample(aligned_b, j), sample(aligned_b, b_after)};
  };
  const Eigen::Quaternionf heading =
      heading_rotation(rotation_heading_rad(body_root_transform(root, a, i).rotation, forward));
  const auto tilts = track([&](const Motion& m, int frame) -> Eigen::Quaternionf {
    return root_tilt(body_root_transform(root, m, frame).rotation, forward);
  });
  const auto root_positions = track(
      [&](const Motion& m, int frame) -> Eigen::Vector3f { return body_root_transform(root, m, frame).position; });
  const auto joint0_positions =
      track([](const Motion& m, int frame) -> Eigen::Vector3f { return m.root_position(frame); });
  for (int k = 1; k <= h; ++k, ++f) {
    motion.root_position(f) = blend_vector(options.blend, joint0_positions, k, h);
    for (int joint = 0; joint < a.joint_count; ++joint) {
      motion.local_rotation(f, joint) = blend_rotation(
          options.blend,
          track([joint](const Motion& m, int frame) -> Eigen::Quaternionf { return m.local_rotation(frame, joint); }),
          k, h);
    }
    for (size_t s = 0; s < a.translated_joints.size(); ++s) {
      const int slot = int(s);
      motion.joint_translation(f, slot) = blend_vector(
          options.blend,
          track([slot](const Motion& m, int frame) -> Eigen::Vector3f { return m.joint_translation(frame, slot); }), k,
          h);
    }
    // The body root: heading held, tilt blended; the blend's own small yaw is removed again so the body cannot
    // spin. Its position blended in world space; the joints above it keep their blended values.
    const Eigen::Quaternionf tilt = root_tilt(blend_rotation(options.blend, tilts, k, h), forward);
    set_body_root_transform(root, motion, f,
                            {(heading * tilt).normalized(), blend_vector(options.blend, root_positions, k, h)});
  }
  for (int k = j; k < b.frame_count; ++k) copy_frame(aligned_b, k, motion, f++);
  return out;
}

}  // namespace mw

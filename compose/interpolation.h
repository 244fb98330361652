// The paper's three interpolation policies (section 6.4) and the joined motion they make.
//
// With A cut at its joining frame (n frames kept: 0 .. a_frame), B starting at its joining frame (m frames:
// b_frame .. end) and h interpolation frames:
//   AddFrameMix:   all n frames of A, h new frames from A's last frame to B's first, all of B: n + h + m frames.
//   FrontFrameMix: A up to frame n-1-h, h frames from that pose to B's first frame, all of B: n + m frames.
//   BackFrameMix:  all of A, h frames from A's last frame to B's frame h, B from frame h: n + m frames.
// The end poses of the transition (A's frame where it starts, B's frame where it ends) are the frames the root
// alignment pairs (section 6.3), so the heading is the same at both ends.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compose/root_alignment.h"
#include "compose/transition_blend.h"
#include "motion/body_root.h"
#include "motion/motion.h"
#include "motion/result.h"

namespace mw {

enum class InterpolationPolicy : unsigned char { AddFrameMix, FrontFrameMix, BackFrameMix };
std::string_view policy_name(InterpolationPolicy policy);  // "add", "front", "back"
Result<InterpolationPolicy> parse_policy(std::string_view name);
std::vector<std::string> policy_names();

// What the root does during the interpolated frames. Hold (the paper): its position is lerped between the two end
// poses, which the alignment puts on the same X-Z spot. Carry: B is moved on so that the root travels across the
// transition at the mean of the two end velocities. Auto (the default): hold with the linear blend, carry with the
// velocity-continuous ones (which would otherwise walk the root forward and back to the same spot).
enum class RootMotion : unsigned char { Hold, Carry, Auto };
std::string_view root_motion_name(RootMotion root_motion);  // "hold", "carry", "auto"
Result<RootMotion> parse_root_motion(std::string_view name);
std::vector<std::string> root_motion_names();

// Where A is cut and B starts: A keeps frames [0, a_frame], B starts at b_frame.
struct JoinFrames {
  int a_frame = 0;
  int b_frame = 0;
  bool operator==(const JoinFrames&) const = default;
};

// Frames of one join, in A's, B's and the output's numbering.
struct TransitionLayout {
  InterpolationPolicy policy = InterpolationPolicy::AddFrameMix;
  int transition_frames = 0;       // h
  int a_pose_frame = 0;            // A's frame where the interpolation starts; A is kept up to it, inclusive
  int b_pose_frame = 0;            // B's frame where the interpolation ends; B is kept from it
  int transition_begin_frame = 0;  // output frame of the first interpolated frame (= frames of A kept)
  int transition_end_frame = 0;    // one past the last interpolated frame: B's pose frame lands here
  int output_frames = 0;
};

// Checks the frames (FrontFrameMix needs a_frame >= h, BackFrameMix b_frame + h < B's frames) and lays them out.
Result<TransitionLayout> plan_transition(int a_frame_count, int b_frame_count, JoinFrames join,
                                         InterpolationPolicy policy, int transition_frames);

// The join frames whose transition runs between the end poses (a_pose_frame, b_pose_frame): what a transition
// search finds is the pair of end poses.
JoinFrames join_for_end_poses(InterpolationPolicy policy, int transition_frames, int a_pose_frame, int b_pose_frame);

struct InterpolationOptions {
  InterpolationPolicy policy = InterpolationPolicy::AddFrameMix;
  int transition_frames = 15;  // h
  RootMotion root_motion = RootMotion::Auto;
  TransitionBlend blend = TransitionBlend::Hermite;
  Eigen::Vector3f root_forward_local = Eigen::Vector3f::UnitZ();  // without body_root: joint 0's forward axis
  std::optional<BodyRoot> body_root = std::nullopt;               // find_body_root(skeleton); absent: joint 0
};

// Root motion as applied: Auto resolved for the blend.
RootMotion resolved_root_motion(RootMotion root_motion, TransitionBlend blend);

struct ComposedMotion {
  Motion motion;
  TransitionLayout layout;
  RootAlignment b_alignment;  // applied to every frame of B
};

// Joins A and B (same joint count, frame rate and translated joints). B is aligned to A at the end poses
// (align_root, on the body's root), then the interpolated frames blend every joint's local rotation, the joint
// translations and the body root's global position between the end poses (linear: slerp / lerp at t = k / (h + 1)
// for k = 1..h; see transition_blend.h for the others). The body root's heading is held at the start pose's
// heading while its tilt follows the blend (section 6.2: no spin while no joint turns).
Result<ComposedMotion> compose_motions(const Motion& a, const Motion& b, JoinFrames join,
                                       const InterpolationOptions& options);

}  // namespace mw

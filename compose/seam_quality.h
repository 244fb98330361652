// Seam quality of a join: how much the joint velocities jump at the seams against the same statistic within the
// source clips, how far the feet slide during the transition, and whether the root spins (it must not).
#pragma once

#include "compose/interpolation.h"
#include "motion/motion.h"
#include "motion/skeleton.h"

namespace mw {

struct SeamOptions {
  double contact_height_m = 0.05;  // a foot is on the floor within this height of its lowest point
  double percentile = 0.95;        // of the source clips' statistic
};

struct SeamQuality {
  // Change of joint velocity in one frame, mean over joints: |p(f+1) - 2 p(f) + p(f-1)| * fps (m/s).
  double velocity_jump_m_s = 0.0;         // the largest at the two seams (the frames on either side of each)
  double source_velocity_jump_m_s = 0.0;  // the percentile of the same within the source clips
  double velocity_jump_ratio = 0.0;       // the first over the second
  double foot_sliding_m = 0.0;            // horizontal travel of feet on the floor during the transition frames
  double source_foot_sliding_m = 0.0;     // the sources' mean sliding per frame, times the transition's steps
  double root_spin_rad = 0.0;             // the largest change of root heading across the transition
  // Joint-angle acceleration: per frame, the change of each joint's one-frame angular velocity (of its local
  // rotation), |log(q(f)⁻¹ q(f+1)) - log(q(f-1)⁻¹ q(f))| * fps², mean over joints (rad/s²).
  double joint_acceleration_peak_rad_s2 = 0.0;    // the largest from A's end pose through B's end pose
  double source_joint_acceleration_rad_s2 = 0.0;  // the percentile of the same within the source clips
};

// `composed` is the joined motion with `layout`; `a` and `b` the source clips (any placement).
SeamQuality measure_seam_quality(const Skeleton& skeleton, const Motion& composed, const TransitionLayout& layout,
                                 const Motion& a, const Motion& b, const SeamOptions& options = {});

}  // namespace mw

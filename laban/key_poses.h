// Key poses: the frames where the limbs come to rest, from minima of their smoothed speed, merged across limbs.
#pragma once

#include <span>
#include <vector>

namespace mw {

struct KeyPoseOptions {
  // Gaussian smoothing of the limb trajectories before differentiating. LabanotationSuite smooths with sigma 5
  // frames at 30 fps; the same in seconds.
  double smoothing_sigma_s = 5.0 / 30.0;
  // A speed minimum is a rest only if the speed rises by this much between it and the neighbouring rests.
  double min_rise_m_s = 0.10;
  // Rests of different limbs closer than this are one key pose.
  double merge_window_s = 0.20;
  // Also a key pose where, during a movement, a limb enters a direction or level it then holds for at least
  // min_sign_hold_s: a long movement is written as the directions it passes through, as a notator writes it.
  bool passing_directions = true;
  // Signs held for less than this are noise (a limb resting on a sector boundary) and do not count.
  double min_sign_hold_s = 0.10;
};

// Speed (m/s) of a trajectory [frames x 3] after Gaussian smoothing of each coordinate (motion/smoothing.h);
// central differences.
std::vector<float> smoothed_speed(std::span<const float> trajectory, int frame_count, double frame_rate,
                                  double sigma_s);

// Local minima of a speed curve that are separated from each other by a rise of at least min_rise: of two minima
// with too small a peak between them the higher goes, until every pair is separated.
std::vector<int> rest_frames(std::span<const float> speed, float min_rise);

// Merges per-limb rest frames: rests within window_frames of the first of a group form one key pose, placed at the
// group's latest rest (by then every limb of the group has arrived). Sorted, unique.
std::vector<int> merge_rest_frames(const std::vector<std::vector<int>>& per_limb, int window_frames);

// The naive mode for comparison: every n frames from 0.
std::vector<int> every_n_frames(int frame_count, int n);

}  // namespace mw

// Operations that make a new motion from an existing one.
#pragma once

#include <cstdint>

#include "motion/motion.h"
#include "motion/result.h"

namespace mw {

// Resamples to another frame rate over the same duration: rotations are slerped, positions lerped.
// The last output frame lands at or before the last input frame's time.
Result<Motion> resample(const Motion& motion, double frame_rate);
// The frames resample(motion, frame_rate) makes, without making them (0 for an empty motion or a rate <= 0); a
// caller can refuse a size before it is allocated.
int64_t resampled_frame_count(const Motion& motion, double frame_rate);

// Frames [begin, end): 0 <= begin < end <= frame_count.
Result<Motion> extract_frames(const Motion& motion, int begin, int end);

}  // namespace mw

// What every skeleton reader takes and returns (BVH, ASF/AMC, and any reader joining motion/motion_file.cpp's
// table): the read options, and the skeleton and motion in metres with how the unit was decided.
#pragma once

#include <optional>
#include <string>

#include "motion/motion.h"
#include "motion/skeleton.h"
#include "motion/units.h"

namespace mw {

struct ReadOptions {
  std::optional<LengthUnit> unit;  // overrides inference (BVH) or the ASF `units` (AMC)
};

// How a BVH root's position channels were read: as absolute positions, or as displacements from its OFFSET.
enum class RootReading { Absolute, Displacement };

// What a reader returns: the skeleton and motion in metres, and how the unit was decided.
struct ParsedMotion {
  Skeleton skeleton;
  Motion motion;
  std::string unit_source;  // "inferred from height 1.71 m", "given", "ASF units"; BVH adds the root reading
  RootReading root_reading = RootReading::Absolute;
  // The unit was inferred or read from the ASF and gives a body outside a standing human's height (unit_source says
  // by how much): the caller may want the unit given.
  bool unit_in_doubt = false;
};

}  // namespace mw

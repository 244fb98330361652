// BVH (Biovision hierarchy) reading and writing.
#pragma once

#include <string>
#include <string_view>

#include "motion/parsed_motion.h"
#include "motion/result.h"

namespace mw {

// Parses BVH text in one pass. `file_name` is used in error messages ("walk.bvh:12:5: expected '{'").
// Lengths are converted to metres: by options.unit, else inferred from the skeleton's rest height.
// A root's position channels are absolute positions or displacements from its OFFSET (the BVH convention; iClone's
// export of CMU's data), whichever puts the feet on the floor over the whole take, not an OFFSET's height above
// or below it (an OFFSET with no height: the first frame decides). The choice is ParsedMotion::root_reading and
// is noted in unit_source ("; root positions: absolute").
Result<ParsedMotion> read_bvh(std::string_view text, std::string_view file_name, const ReadOptions& options = {});

struct BvhWriteOptions {
  bool source_units = true;  // write lengths in the skeleton's source unit (else metres)
  int precision = 6;         // digits after the point
};

// A BVH that read_bvh, Blender and three.js accept: the root has 6 channels, the others 3 rotation channels
// (6 where the motion animates their translation), each joint's rotation order as in its skeleton.
std::string write_bvh(const Skeleton& skeleton, const Motion& motion, const BvhWriteOptions& options = {});

}  // namespace mw

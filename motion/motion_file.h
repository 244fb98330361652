// Reading any supported motion file into the one motion model.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "motion/file_io.h"
#include "motion/motion.h"
#include "motion/result.h"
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

// Reads the whole file into memory; error messages name the path. Only a regular file of at most `max_bytes` is
// read: see read_regular_file.
Result<std::string> read_file_bytes(const std::filesystem::path& path, uint64_t max_bytes = kMaxMotionFileBytes);

// Dispatches on the extension: .bvh, or .amc with an ASF (`asf_path`, else the only .asf beside it, else the
// .asf whose name prefixes the AMC's, as CMU names them: 86.asf for 86_01.amc).
Result<ParsedMotion> read_motion_file(const std::filesystem::path& path, const ReadOptions& options = {},
                                      const std::optional<std::filesystem::path>& asf_path = std::nullopt);

// Finds the ASF for an AMC file, as read_motion_file does.
Result<std::filesystem::path> find_asf_for(const std::filesystem::path& amc_path);

}  // namespace mw

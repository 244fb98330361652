// The body models that ship with MotionWave: their folder and its manifest, bodies.json (docs/bodies.md). A new
// library starts with these bodies (init and the schema-3 migration); this is the one reader of the manifest.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "motion/result.h"

namespace mw {

// A body that ships with MotionWave, as bodies.json lists it.
struct ShippedBody {
  std::string name;     // "female", "mascot", "skeleton", "stick"
  std::string file;     // the GLB's file name in the bodies folder
  std::string licence;  // "CC0 1.0", "CC BY 3.0"
  std::string credit;   // the line that must be shown wherever the body appears, or empty
};

// The folder holding the shipped GLBs: $MOTIONWAVE_BODIES_DIR when set, else the source tree's data/bodies.
std::filesystem::path shipped_bodies_dir();

// The bodies `dir`/bodies.json lists: an empty list when the folder or its manifest is absent (a machine without
// shipped bodies); an error naming the file when the manifest is not an object with a "bodies" array of objects,
// each with a non-empty "name" and "file".
Result<std::vector<ShippedBody>> read_shipped_bodies(const std::filesystem::path& dir = shipped_bodies_dir());

}  // namespace mw

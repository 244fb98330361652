// Helpers shared by the db tests: temporary library paths, hand-made motions, raw SQL on a library file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "db/library.h"
#include "motion/marker_capture.h"
#include "motion/motion_file.h"

namespace mw::test {

// A fresh path under MW_TEST_TMP/db named after the running test; any earlier file (and its -wal, -shm) is gone.
std::filesystem::path temp_library_path(std::string_view suffix = "");

// A chain of `joints` joints (the root with 6 channels, the others 3), `frames` frames of pseudo-random unit
// rotations and root positions, 1.8 m tall, as a BVH reader in metres would return it.
ParsedMotion synthetic_motion(int frames, int joints, uint32_t seed = 1);

// Markers on a real take: the first `frames` (at least 30) frames of data/bvh/wspr/walk.bvh at 120 fps with six
// markers placed on its joints by place_markers (markers/marker_solve.h): LFHD (Head), LWRA (LeftHand), RWRA
// (RightHand), LKNE (LeftLeg), RANK (RightFoot), STRN (Spine1). LWRA is missing for frames [10, 16), RANK filled for
// [20, 24) (its positions kept), and the capture has a residual per sample and one event ("LHS", "Left", 0.1 s).
MarkerCapture walk_markers(int frames);

// Metadata with every field set.
TakeMetadata sample_metadata();

std::string read_bytes(const std::filesystem::path& path);

// Runs SQL on the file directly through SQLite (not through Library), failing the test on an error.
void raw_exec(const std::filesystem::path& path, std::string_view sql);

// Runs SQL on the file directly and returns SQLite's error message, "" on success.
std::string raw_sql_error(const std::filesystem::path& path, std::string_view sql);

// What search(text) finds, in its order, as "take 2", "dance 1", ...; fails the test on an error.
std::vector<std::string> search_order(const Library& library, std::string_view text);

// Library::open(create_if_missing), failing the test on an error.
Library create_library(const std::filesystem::path& path);

}  // namespace mw::test

// The pose index beside its library file: building it from the library's takes, telling whether it is current,
// and opening it for a query (rebuilding a stale or missing one). The library is seen through PoseLibraryView,
// which the caller fills from the catalogue: this module knows nothing of SQLite. See docs/pose-index.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "index/pose_index.h"
#include "motion/motion_file.h"
#include "motion/result.h"

namespace mw {

struct PoseLibraryTake {
  int64_t take_id = 0;
  std::string name;  // the source file name
  int frame_count = 0;
  double frame_rate = 0.0;
};

// What the index needs to know of a library, at one generation.
struct PoseLibraryView {
  std::filesystem::path library_path;
  int64_t generation = 0;
  std::vector<PoseLibraryTake> takes;
  std::vector<PoseClipSpan> clips;
  std::function<Result<ParsedMotion>(int64_t take_id)> load_motion;
};

// "<library file>.poseindex", in the library's folder.
std::filesystem::path pose_index_path_for(const std::filesystem::path& library_path);

enum class PoseIndexState : unsigned char {
  Missing,     // no index file
  Current,     // built from this library at its generation, with its takes and clips
  Stale,       // built from another generation (or another library, or other takes or clips)
  Unreadable,  // damaged, or of a format this build does not read
};
std::string_view pose_index_state_name(PoseIndexState state);  // "current"

struct PoseIndexStatus {
  std::filesystem::path path;
  PoseIndexState state = PoseIndexState::Missing;
  std::string reason;                 // why it is not current: "built for generation 3; the library is at 5"
  std::optional<PoseIndexInfo> info;  // the file's header, when it could be read
  uintmax_t size_bytes = 0;           // on disk
};

// Reads the header only. Current means: the same absolute library path, the same generation, the same takes
// (indexed or skipped, with their frame counts) and the same clips.
PoseIndexStatus pose_index_status(const PoseLibraryView& library);

struct PoseIndexBuildOptions {
  PoseFeatureOptions features;
  PoseIndexParams params;
  // Called before each take is loaded (done so far, total, the take's name); for progress display.
  std::function<void(size_t done, size_t total, const std::string& name)> progress;
};

// Loads every take, computes its features and builds the index (not saved). Takes that cannot be featured (their
// joints cannot be mapped to the roles, their motion does not load) are left out and listed with the reason in
// info().source.skipped_takes.
Result<PoseIndex> pose_index_build(const PoseLibraryView& library, const PoseIndexBuildOptions& options);

struct PoseIndexOpenOptions {
  bool rebuild = true;  // build a missing or stale index (and save it); false: refuse with a message
  PoseIndexBuildOptions build;
  // Told when the index is (re)built, with the reason ("the pose index is stale: ...; rebuilding").
  std::function<void(const std::string& message)> notice;
};

// The current index of the library: loaded when current, else built and saved beside the library. Never returns
// an index that does not match the library. Under rebuild = false it fails whenever the index is not current (and
// only then), saying what is missing or stale and that the index must be rebuilt; a caller may add how.
Result<PoseIndex> pose_index_open(const PoseLibraryView& library, const PoseIndexOpenOptions& options);

}  // namespace mw

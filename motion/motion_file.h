// The one front door for motion files: one table of {extension, kind, reader} (motion/motion_file.cpp), read by
// the import workflow, score generation and every command that takes a file. A reader of a new format is one
// reader file and one row of the table (docs/formats.md, "Adding a format", lists the files it touches).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/file_io.h"
#include "motion/kinect_csv.h"
#include "motion/marker_capture.h"
#include "motion/parsed_motion.h"
#include "motion/result.h"

namespace mw {

// A file a motion was read from, as read: its name (no folder) and its exact bytes.
struct SourceFile {
  std::string name;
  std::string bytes;
};

// What a motion file holds, and every file read to get it.
struct MotionFile {
  std::string_view kind;                     // "BVH", "ASF/AMC", "Kinect CSV", "C3D": the table's name for it
  std::optional<ParsedMotion> motion;        // a skeleton and its motion (BVH, ASF/AMC)
  std::optional<PositionCapture> positions;  // joint positions only, no skeleton (Kinect CSV)
  std::optional<MarkerCapture> markers;      // labelled marker tracks, no skeleton (C3D, Qualisys TSV)
  std::vector<SourceFile> files;             // the file named first, then what it needed (an AMC's ASF)
};

// One row of the table. `read` gets the file's path (for messages and to find what it needs beside it), its
// bytes, the options, and a companion file when the caller names one (an AMC's ASF).
struct MotionFormat {
  std::string_view extension;  // ".bvh", lower case
  std::string_view kind;       // "BVH"
  bool has_skeleton;           // gives a ParsedMotion (importable as a take); else positions only
  Result<MotionFile> (*read)(const std::filesystem::path& path, std::string bytes, const ReadOptions& options,
                             const std::optional<std::filesystem::path>& companion);
};

std::span<const MotionFormat> motion_formats();
// The row for the path's extension (any case), or null.
const MotionFormat* find_motion_format(const std::filesystem::path& path);
// "BVH (.bvh), ASF/AMC (.amc) or Kinect CSV (.csv)"; with `skeleton_only`, only the kinds that give a skeleton.
std::string motion_format_list(bool skeleton_only = false);

// Reads the whole file into memory; error messages name the path. Only a regular file of at most `max_bytes` is
// read: see read_regular_file.
Result<std::string> read_file_bytes(const std::filesystem::path& path, uint64_t max_bytes = kMaxMotionFileBytes);

// Reads a motion file of any kind in the table, from `bytes` (already read, as import does to hash them first)
// or from disk. A path of no kind in the table is refused (Invalid), naming its extension and the kinds read.
Result<MotionFile> read_motion_file(const std::filesystem::path& path, std::string bytes,
                                    const ReadOptions& options = {},
                                    const std::optional<std::filesystem::path>& companion = std::nullopt);
Result<MotionFile> read_motion_file(const std::filesystem::path& path, const ReadOptions& options = {},
                                    const std::optional<std::filesystem::path>& companion = std::nullopt);

// A skeleton and its motion from a file of a kind that has one (.bvh, or .amc with an ASF: `asf_path`, else the
// only .asf beside it, else the .asf whose name prefixes the AMC's, as CMU names them: 86.asf for 86_01.amc). A
// kind without a skeleton (a Kinect CSV's joint positions) is refused, saying so.
Result<ParsedMotion> read_skeleton_motion(const std::filesystem::path& path, const ReadOptions& options = {},
                                          const std::optional<std::filesystem::path>& asf_path = std::nullopt);

// Finds the ASF for an AMC file, as read_skeleton_motion does.
Result<std::filesystem::path> find_asf_for(const std::filesystem::path& amc_path);

}  // namespace mw

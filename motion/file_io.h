// Reading and writing files safely, for every reader and writer of the project: inputs are regular files of a
// bounded size (a device, a FIFO or a directory is refused at once, never read until memory runs out or blocked
// on), and outputs are written to a fresh temporary beside the target and renamed onto it. See docs/formats.md,
// "Limits".
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw {

// The largest input file read whole: motion files (BVH, AMC, ASF) and the library's originals.
inline constexpr uint64_t kMaxMotionFileBytes = uint64_t{1} << 30;  // 1 GiB
// The largest text input of any other kind: scores, manifests, recipes, labels, Kinect CSV.
inline constexpr uint64_t kMaxTextFileBytes = uint64_t{256} << 20;  // 256 MiB

// Reads a regular file whole (a symbolic link is followed to its file). Refuses, with one message naming the
// path, what is not a regular file (directory, character or block device, FIFO, socket) and a file over
// `max_bytes`; opening never blocks (O_NONBLOCK), so a FIFO with no writer is refused, not waited on.
Result<std::string> read_regular_file(const std::filesystem::path& path, uint64_t max_bytes);

// "a directory", "a character device", "a FIFO"... for the file type of a stat mode.
std::string_view file_type_name(unsigned mode);

// A temporary file beside `target`, named TARGET.part-PID-XXXXXX and created with O_CREAT | O_EXCL | O_NOFOLLOW
// (so a planted file or symbolic link is never followed or reused, and two writers never share one). Written
// through stream(), then published: flushed, fsync'ed and renamed onto the target. Removed unless published.
class TemporaryFile {
 public:
  // Creates the temporary; first removes the temporaries of this target left by processes that no longer run.
  static Result<TemporaryFile> create(const std::filesystem::path& target);

  TemporaryFile(TemporaryFile&& other) noexcept;
  TemporaryFile& operator=(TemporaryFile&& other) noexcept;
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile();

  std::FILE* stream() const { return stream_; }
  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& target() const { return target_; }

  Status write(std::string_view bytes);
  // Flushes, fsyncs and closes the temporary, renames it onto the target and fsyncs the folder.
  Status publish();

 private:
  TemporaryFile(std::filesystem::path target, std::filesystem::path path, std::FILE* stream);
  void discard();

  std::filesystem::path target_;
  std::filesystem::path path_;
  std::FILE* stream_ = nullptr;
};

// Removes TARGET.part-PID-* files whose process PID no longer runs (what a killed writer leaves); returns how
// many were removed.
int remove_stale_temporaries(const std::filesystem::path& target);

}  // namespace mw

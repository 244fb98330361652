// The one writer of every `--out FILE` (export, laban generate/export/render, compose --out/--score-out).
// An output is checked and opened before the command changes anything, and published last:
//   open    refuses the library and its -wal, -shm, -journal and pose-index files (by device and inode, and by
//           resolved path for files not yet there), anything that is not a regular file (a directory, a device,
//           a FIFO, a symbolic link), an existing file unless --force, a read-only one even then; creates the
//           temporary beside the target (motion/file_io.h); "-" is standard output.
//   write   puts the bytes in the temporary (or holds them for standard output).
//   commit  fsyncs and renames the temporary onto the target (or prints the bytes).
// A command that also saves to the library opens and writes its outputs first, saves, then commits them: a
// missing folder or a refused path fails before the library changes.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/file_io.h"
#include "motion/result.h"

namespace CLI {
class App;
}

namespace mw::cli {

struct Context;

class OutputFile {
 public:
  static Result<OutputFile> open(const Context& context, const std::filesystem::path& path, bool force);

  bool to_stdout() const { return !temporary_.has_value(); }
  // The path as given, or "standard output".
  std::string name() const;

  Status write(std::string_view bytes);
  Status commit();

 private:
  OutputFile(const Context& context, std::filesystem::path path, std::optional<TemporaryFile> temporary);

  const Context* context_ = nullptr;
  std::filesystem::path path_;
  std::optional<TemporaryFile> temporary_;
  std::string held_;  // the bytes for standard output
};

// Opens, writes and commits in one step (for a command with no library change between them).
Status write_output(const Context& context, const std::filesystem::path& path, bool force, std::string_view bytes);

// The files an output must never replace: the library, its -wal, -shm and -journal, and its pose index.
std::vector<std::filesystem::path> protected_library_files(const std::filesystem::path& library_path);

// Adds --force ("replace FILE if it exists") to a command with --out.
void add_force_flag(CLI::App* command, bool& force);

}  // namespace mw::cli

#include "workflow/staff_png.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "motion/file_io.h"

extern char** environ;

namespace mw::workflow {

std::optional<std::string> png_size_problem(double width_px, double height_px) {
  const double width = std::ceil(width_px), height = std::ceil(height_px);
  if (width <= kMaxPngSidePx && height <= kMaxPngSidePx && width * height <= kMaxPngPixels) return std::nullopt;
  char line[240];
  std::snprintf(line, sizeof line,
                "the staff would be a %.0f x %.0f px picture; a PNG is at most %d px a side and %.0f million pixels",
                width, height, kMaxPngSidePx, kMaxPngPixels / 1e6);
  return std::string(line);
}

namespace {

// The first line rsvg-convert wrote to its standard error, for the one-line message.
std::string first_line_of(const std::filesystem::path& path) {
  auto bytes = read_regular_file(path, 1 << 16);
  if (!bytes || bytes->empty()) return {};
  std::string line = bytes->substr(0, bytes->find('\n'));
  if (line.size() > 200) line = line.substr(0, 200) + "...";
  return line;
}

}  // namespace

Result<std::string> convert_svg_to_png(std::string_view svg) {
  std::error_code ignored;
  const std::filesystem::path folder = std::filesystem::temp_directory_path(ignored);
  auto svg_file = TemporaryFile::create(folder / "motionwave-staff.svg");
  if (!svg_file) return svg_file.error();
  if (Status written = svg_file->write(svg); !written) return written.error();
  std::fflush(svg_file->stream());
  auto png_file = TemporaryFile::create(folder / "motionwave-staff.png");
  if (!png_file) return png_file.error();
  auto log_file = TemporaryFile::create(folder / "motionwave-staff.log");
  if (!log_file) return log_file.error();
  const std::string svg_arg = svg_file->path().string(), out_arg = png_file->path().string();
  std::vector<char*> argv = {const_cast<char*>("rsvg-convert"),
                             const_cast<char*>("--format=png"),
                             const_cast<char*>("--background-color=white"),
                             const_cast<char*>("-o"),
                             const_cast<char*>(out_arg.c_str()),
                             const_cast<char*>(svg_arg.c_str()),
                             nullptr};
  // Its messages go to a temporary, not to the user's terminal: the error is one line.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fileno(log_file->stream()), 2);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "rsvg-convert", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int wait_status = 0;
  const bool ran = spawned == 0 && waitpid(pid, &wait_status, 0) == pid;
  if (spawned != 0) {
    return Error{"PNG output needs rsvg-convert (Debian package librsvg2-bin; scripts/install-deps.sh installs it)"};
  }
  if (!ran || !WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    const std::string said = first_line_of(log_file->path());
    return Error{"rsvg-convert could not convert the staff to PNG" + (said.empty() ? "" : " (it said: " + said + ")")};
  }
  // The temporaries are removed when they go out of scope (never published).
  return read_regular_file(png_file->path(), uint64_t{1} << 30);
}

}  // namespace mw::workflow

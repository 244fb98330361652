#include "workflow/staff_png.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "motion/file_io.h"

extern char** environ;

namespace mw::workflow {

Result<std::string> convert_svg_to_png(std::string_view svg) {
  std::error_code ignored;
  const std::filesystem::path folder = std::filesystem::temp_directory_path(ignored);
  auto svg_file = TemporaryFile::create(folder / "motionwave-staff.svg");
  if (!svg_file) return svg_file.error();
  if (Status written = svg_file->write(svg); !written) return written.error();
  std::fflush(svg_file->stream());
  auto png_file = TemporaryFile::create(folder / "motionwave-staff.png");
  if (!png_file) return png_file.error();
  const std::string svg_arg = svg_file->path().string(), out_arg = png_file->path().string();
  std::vector<char*> argv = {const_cast<char*>("rsvg-convert"),
                             const_cast<char*>("--format=png"),
                             const_cast<char*>("--background-color=white"),
                             const_cast<char*>("-o"),
                             const_cast<char*>(out_arg.c_str()),
                             const_cast<char*>(svg_arg.c_str()),
                             nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "rsvg-convert", nullptr, nullptr, argv.data(), environ);
  int wait_status = 0;
  const bool ran = spawned == 0 && waitpid(pid, &wait_status, 0) == pid;
  if (spawned != 0) {
    return Error{"PNG output needs rsvg-convert (Debian package librsvg2-bin; scripts/install-deps.sh installs it)"};
  }
  if (!ran || !WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    return Error{"rsvg-convert could not convert the staff to PNG"};
  }
  // The temporaries are removed when they go out of scope (never published).
  return read_regular_file(png_file->path(), uint64_t{1} << 30);
}

}  // namespace mw::workflow

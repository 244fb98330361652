#include "cli/output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <iostream>
#include <system_error>
#include <utility>
#include <vector>

#include "cli/context.h"
#include "index/pose_index_store.h"

namespace mw::cli {
namespace {

std::filesystem::path resolved(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path out = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? std::filesystem::absolute(path, ec).lexically_normal() : out;
}

// Why `path` may not be written, or nullopt. `existing` is its lstat when it exists.
std::optional<std::string> protected_file_problem(const Context& context, const std::filesystem::path& path,
                                                  const struct stat* existing) {
  const std::filesystem::path target = resolved(path);
  for (const std::filesystem::path& guarded : protected_library_files(context.library_path)) {
    struct stat info {};
    const bool same_inode = existing != nullptr && ::stat(guarded.c_str(), &info) == 0 &&
                            info.st_dev == existing->st_dev && info.st_ino == existing->st_ino;
    if (same_inode || resolved(guarded) == target) {
      const bool is_library = guarded == context.library_path;
      return path.string() + ": is " +
             (is_library ? "the library" : "a file of the library (" + guarded.string() + ")") +
             "; an output never replaces it";
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::filesystem::path> protected_library_files(const std::filesystem::path& library_path) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  std::vector<std::filesystem::path> names{library_path};
  // SQLite names the -wal and -shm after the file it opened, which may be reached through a link.
  const std::filesystem::path real = std::filesystem::canonical(library_path, ec);
  if (!ec && real != library_path) names.push_back(real);
  for (const std::filesystem::path& name : names) {
    files.push_back(name);
    for (const char* suffix : {"-wal", "-shm", "-journal"}) files.emplace_back(name.string() + suffix);
    files.push_back(pose_index_path_for(name));
  }
  return files;
}

OutputFile::OutputFile(const Context& context, std::filesystem::path path, std::optional<TemporaryFile> temporary)
    : context_(&context), path_(std::move(path)), temporary_(std::move(temporary)) {}

Result<OutputFile> OutputFile::open(const Context& context, const std::filesystem::path& path, bool force) {
  if (path.empty()) return Error{"an empty --out path"};
  if (path == "-") {
    if (context.json) return Error{"--out -: standard output carries the file; leave out --json"};
    return OutputFile(context, path, std::nullopt);
  }
  const std::string label = path.string();
  struct stat info {};
  const bool exists = ::lstat(path.c_str(), &info) == 0;
  if (!exists && errno != ENOENT) {
    return Error{label + ": cannot write there: " + std::generic_category().message(errno)};
  }
  if (auto problem = protected_file_problem(context, path, exists ? &info : nullptr)) return Error{*problem};
  if (exists) {
    if (S_ISLNK(info.st_mode)) {
      return Error{label + ": is a symbolic link; give the path of the file itself (an output never replaces a link)"};
    }
    if (!S_ISREG(info.st_mode)) {
      return Error{label + ": is " + std::string(file_type_name(info.st_mode)) + "; an output must be a regular file"};
    }
    if (!force) return Error{label + ": exists; give --force to replace it"};
    if (::access(path.c_str(), W_OK) != 0) return Error{label + ": is read-only; not replaced, even with --force"};
  }
  auto temporary = TemporaryFile::create(path);
  if (!temporary) return temporary.error();
  return OutputFile(context, path, std::move(*temporary));
}

std::string OutputFile::name() const { return to_stdout() ? std::string("standard output") : path_.string(); }

Status OutputFile::write(std::string_view bytes) {
  if (to_stdout()) {
    held_.append(bytes);
    return {};
  }
  return temporary_->write(bytes);
}

Status OutputFile::commit() {
  if (!to_stdout()) return temporary_->publish();
  std::ostream& out = *context_->out;
  out.write(held_.data(), static_cast<std::streamsize>(held_.size()));
  out.flush();
  if (!out) return Error{"standard output: write failed"};
  return {};
}

Status write_output(const Context& context, const std::filesystem::path& path, bool force, std::string_view bytes) {
  auto output = OutputFile::open(context, path, force);
  if (!output) return output.error();
  if (Status written = output->write(bytes); !written) return written;
  return output->commit();
}

void add_force_flag(CLI::App* command, bool& force) {
  command->add_flag("--force", force, "Replace the output file if it exists (never the library, a link or a device)");
}

}  // namespace mw::cli

#include "motion/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <random>
#include <system_error>
#include <utility>

namespace mw {
namespace {

std::string errno_text(int error) { return std::generic_category().message(error); }

std::string size_text(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 30)) return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (uint64_t{1} << 20)) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// Closes a file descriptor on every path out of a function.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::string random_suffix() {
  static constexpr char kLetters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  thread_local std::mt19937_64 generator{std::random_device{}() ^ (static_cast<uint64_t>(::getpid()) << 32)};
  std::string suffix(6, 'a');
  for (char& c : suffix) c = kLetters[generator() % (sizeof kLetters - 1)];
  return suffix;
}

std::filesystem::path folder_of(const std::filesystem::path& target) {
  return target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
}

}  // namespace

std::string_view file_type_name(unsigned mode) {
  switch (mode & S_IFMT) {
    case S_IFREG:
      return "a regular file";
    case S_IFDIR:
      return "a directory";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    case S_IFIFO:
      return "a FIFO";
    case S_IFSOCK:
      return "a socket";
    case S_IFLNK:
      return "a symbolic link";
    default:
      return "not a regular file";
  }
}

Result<std::string> read_regular_file(const std::filesystem::path& path, uint64_t max_bytes) {
  const std::string label = path.string();
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (file.fd < 0) return Error{label + ": cannot open for reading: " + errno_text(errno)};
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) return Error{label + ": cannot read it: " + errno_text(errno)};
  if (!S_ISREG(info.st_mode)) {
    return Error{label + ": is " + std::string(file_type_name(info.st_mode)) + ", expected a regular file"};
  }
  const uint64_t size = static_cast<uint64_t>(info.st_size);
  if (size > max_bytes) {
    return Error{label + ": is " + size_text(size) + ", over the " + size_text(max_bytes) + " limit for this input"};
  }
  std::string bytes;
  bytes.resize(static_cast<size_t>(size));
  size_t done = 0;
  // Read what fstat said; a file that grows meanwhile is read up to the limit, not past it.
  while (true) {
    if (done == bytes.size()) {
      if (bytes.size() >= max_bytes) break;
      bytes.resize(std::min<uint64_t>(max_bytes, bytes.size() + 65536));
    }
    const ssize_t n = ::read(file.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error{label + ": read error: " + errno_text(errno)};
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

TemporaryFile::TemporaryFile(std::filesystem::path target, std::filesystem::path path, std::FILE* stream)
    : target_(std::move(target)), path_(std::move(path)), stream_(stream) {}

TemporaryFile::TemporaryFile(TemporaryFile&& other) noexcept
    : target_(std::move(other.target_)), path_(std::move(other.path_)), stream_(std::exchange(other.stream_, nullptr)) {
  other.path_.clear();
}

TemporaryFile& TemporaryFile::operator=(TemporaryFile&& other) noexcept {
  if (this != &other) {
    discard();
    target_ = std::move(other.target_);
    path_ = std::move(other.path_);
    stream_ = std::exchange(other.stream_, nullptr);
    other.path_.clear();
  }
  return *this;
}

TemporaryFile::~TemporaryFile() { discard(); }

void TemporaryFile::discard() {
  if (stream_) std::fclose(stream_);
  stream_ = nullptr;
  if (!path_.empty()) ::unlink(path_.c_str());
  path_.clear();
}

Result<TemporaryFile> TemporaryFile::create(const std::filesystem::path& target) {
  remove_stale_temporaries(target);
  const std::string prefix = target.string() + ".part-" + std::to_string(::getpid()) + "-";
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::filesystem::path candidate = prefix + random_suffix();
    // 0666 less the umask, as the file it becomes would have been created.
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      return Error{target.string() + ": cannot create a file in " + folder_of(target).string() + ": " +
                   errno_text(errno)};
    }
    std::FILE* stream = ::fdopen(fd, "wb");
    if (!stream) {
      const int error = errno;
      ::close(fd);
      ::unlink(candidate.c_str());
      return Error{target.string() + ": cannot write: " + errno_text(error)};
    }
    return TemporaryFile(target, std::move(candidate), stream);
  }
  return Error{target.string() + ": cannot create a temporary beside it (100 names taken)"};
}

Status TemporaryFile::write(std::string_view bytes) {
  if (!stream_) return Error{target_.string() + ": write after the file was closed"};
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), stream_) != bytes.size()) {
    return Error{target_.string() + ": write failed: " + errno_text(errno)};
  }
  return {};
}

Status TemporaryFile::publish() {
  if (!stream_) return Error{target_.string() + ": publish after the file was closed"};
  const std::string label = target_.string();
  if (std::fflush(stream_) != 0 || std::ferror(stream_)) return Error{label + ": write failed: " + errno_text(errno)};
  // The bytes reach the disk before the name does: a crash leaves the old file or the new one, never half.
  if (::fsync(::fileno(stream_)) != 0) return Error{label + ": fsync failed: " + errno_text(errno)};
  std::FILE* stream = std::exchange(stream_, nullptr);
  if (std::fclose(stream) != 0) return Error{label + ": write failed: " + errno_text(errno)};
  if (::rename(path_.c_str(), target_.c_str()) != 0) {
    const int error = errno;
    return Error{label + ": cannot write it: " + errno_text(error)};
  }
  path_.clear();
  Descriptor folder{::open(folder_of(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (folder.fd >= 0) ::fsync(folder.fd);  // the rename itself; some file systems refuse, which is harmless
  return {};
}

int remove_stale_temporaries(const std::filesystem::path& target) {
  const std::string stem = target.filename().string() + ".part-";
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder_of(target), ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(stem)) continue;
    const std::string_view rest = std::string_view(name).substr(stem.size());
    const size_t dash = rest.find('-');
    int pid = 0;
    const auto [end, parse] = std::from_chars(rest.data(), rest.data() + rest.size(), pid);
    // TARGET.part-PID-XXXXXX, or the older TARGET.part-PID of the pose index.
    const bool well_formed =
        parse == std::errc() && pid > 0 &&
        (end == rest.data() + rest.size() || (dash != std::string_view::npos && end == rest.data() + dash));
    if (!well_formed || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // still running (or not ours to ask about)
    struct stat info {};
    if (::lstat(entry.path().c_str(), &info) != 0 || !(S_ISREG(info.st_mode) || S_ISLNK(info.st_mode))) continue;
    if (::unlink(entry.path().c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace mw

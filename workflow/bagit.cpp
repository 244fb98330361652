#include "workflow/bagit.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <map>
#include <random>
#include <set>
#include <system_error>

#include "db/sha256.h"
#include "motion/file_io.h"
#include "motion/text_scan.h"
#include "motion/utf8.h"

#ifndef MW_VERSION
#define MW_VERSION "unknown"
#endif

namespace mw {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kBagitTxt = "BagIt-Version: 1.0\nTag-File-Character-Encoding: UTF-8\n";
constexpr std::string_view kPayloadPrefix = "data/";

// ---------------------------------------------------------------------------------------------------------------
// Digests

struct DigestAlgorithm {
  std::string_view name;
  const EVP_MD* (*md)();
};

// The RFC's registered names for the algorithms OpenSSL computes; sha256 and sha512 are what write_bag writes.
const std::array<DigestAlgorithm, 6>& digest_algorithms() {
  static const std::array<DigestAlgorithm, 6> algorithms = {{{"sha256", EVP_sha256},
                                                             {"sha512", EVP_sha512},
                                                             {"sha384", EVP_sha384},
                                                             {"sha224", EVP_sha224},
                                                             {"sha1", EVP_sha1},
                                                             {"md5", EVP_md5}}};
  return algorithms;
}

const DigestAlgorithm* find_algorithm(std::string_view name) {
  for (const DigestAlgorithm& algorithm : digest_algorithms()) {
    if (algorithm.name == name) return &algorithm;
  }
  return nullptr;
}

std::string algorithm_names() {
  std::string names;
  for (const DigestAlgorithm& algorithm : digest_algorithms()) {
    names += (names.empty() ? "" : ", ") + std::string(algorithm.name);
  }
  return names;
}

// Lowercase hexadecimal, as the manifests hold it.
Result<std::string> digest_hex(const DigestAlgorithm& algorithm, std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int digest_size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &digest_size, algorithm.md(), nullptr) != 1) {
    return Error{std::string(algorithm.name) + ": OpenSSL could not compute the digest"};
  }
  return lowercase_hex(digest.data(), digest_size);
}

Result<size_t> digest_hex_size(const DigestAlgorithm& algorithm) {
  MW_ASSIGN_OR_RETURN(const std::string empty, digest_hex(algorithm, ""));
  return empty.size();
}

// ---------------------------------------------------------------------------------------------------------------
// Text

std::string errno_text(int error) { return std::generic_category().message(error); }

Error invalid(std::string message) { return Error{std::move(message), ErrorKind::Invalid}; }

// Lines ended by LF, CRLF or CR (RFC 8493 allows all three); a last line without an ending counts.
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n' && text[i] != '\r') continue;
    lines.push_back(text.substr(start, i - start));
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    start = i + 1;
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

bool is_linear_space(char c) { return c == ' ' || c == '\t'; }

std::string line_ref(std::string_view file, size_t index) {
  return std::string(file) + ":" + std::to_string(index + 1);
}

Status check_utf8(std::string_view file, std::string_view text) {
  if (auto bad = first_invalid_utf8(text)) {
    return invalid(std::string(file) + ": not UTF-8 at byte " + std::to_string(*bad) +
                   " (Tag-File-Character-Encoding is UTF-8)");
  }
  return {};
}

// A tag file's elements (RFC 8493 2.2.2): "Label: value", a value continued on lines that begin with white space.
// The continuation's leading white space and the line break become one space; blank lines are skipped.
Result<BagInfo> parse_tag_elements(std::string_view text, std::string_view file) {
  MW_TRY(check_utf8(file, text));
  BagInfo elements;
  const std::vector<std::string_view> lines = split_lines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string_view line = lines[i];
    if (trim(line).empty()) continue;
    if (is_linear_space(line.front())) {
      if (elements.empty()) return invalid(line_ref(file, i) + ": a continuation line before any label");
      while (!line.empty() && is_linear_space(line.front())) line.remove_prefix(1);
      elements.back().second += " " + std::string(line);
      continue;
    }
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos) return invalid(line_ref(file, i) + ": expected 'Label: value', no ':'");
    std::string_view label = line.substr(0, colon);
    if (label.empty() || is_linear_space(label.back())) {
      return invalid(line_ref(file, i) + ": a label must not be empty or end with white space");
    }
    std::string_view value = line.substr(colon + 1);
    if (!value.empty() && is_linear_space(value.front())) value.remove_prefix(1);  // the one separating space
    elements.emplace_back(std::string(label), std::string(value));
  }
  return elements;
}

// ---------------------------------------------------------------------------------------------------------------
// Paths

bool has_component(std::string_view path, std::string_view component) {
  size_t start = 0;
  while (start <= path.size()) {
    const size_t slash = path.find('/', start);
    const size_t end = slash == std::string_view::npos ? path.size() : slash;
    if (path.substr(start, end - start) == component) return true;
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return false;
}

std::optional<std::string> path_text_problem(std::string_view path) {
  if (path.empty()) return "is empty";
  if (path.front() == '/') return "is absolute (begins with '/')";
  if (path.find('\0') != std::string_view::npos) return "has a NUL byte";
  if (path.find('\\') != std::string_view::npos) return "has a backslash (a separator on Windows)";
  if (first_invalid_utf8(path)) return "is not UTF-8";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> unsafe_bag_path_reason(std::string_view path) {
  if (auto problem = path_text_problem(path)) return problem;
  if (path.back() == '/' || path.find("//") != std::string_view::npos) return std::string("has an empty component");
  if (has_component(path, "..")) return std::string("has a '..' component");
  if (has_component(path, ".")) return std::string("has a '.' component");
  return std::nullopt;
}

std::string encode_manifest_path(std::string_view path) {
  std::string encoded;
  encoded.reserve(path.size());
  for (char c : path) {
    if (c == '%') {
      encoded += "%25";
    } else if (c == '\r') {
      encoded += "%0D";
    } else if (c == '\n') {
      encoded += "%0A";
    } else {
      encoded += c;
    }
  }
  return encoded;
}

std::optional<std::string> decode_manifest_path(std::string_view encoded) {
  std::string path;
  path.reserve(encoded.size());
  for (size_t i = 0; i < encoded.size(); ++i) {
    if (encoded[i] != '%') {
      path += encoded[i];
      continue;
    }
    const std::string code = to_lower_ascii(encoded.substr(i + 1, 2));
    if (code == "25") {
      path += '%';
    } else if (code == "0d") {
      path += '\r';
    } else if (code == "0a") {
      path += '\n';
    } else {
      return std::nullopt;  // only these three are encoded, so a bare '%' is malformed
    }
    i += 2;
  }
  return path;
}

std::optional<std::string> find_bag_info(const BagInfo& info, std::string_view label) {
  for (const auto& [name, value] : info) {
    if (iequals(name, label)) return value;
  }
  return std::nullopt;
}

namespace {

// ---------------------------------------------------------------------------------------------------------------
// Files, without following symbolic links

class Descriptor {
 public:
  explicit Descriptor(int fd = -1) : fd_(fd) {}
  Descriptor(Descriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Descriptor& operator=(Descriptor&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string size_text(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 30) && bytes % (uint64_t{1} << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (uint64_t{1} << 20) && bytes % (uint64_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

std::string open_problem(int error) {
  if (error == ELOOP) return "is a symbolic link (refused)";
  if (error == ENOENT) return "is missing";
  if (error == ENOTDIR) return "is under something that is not a folder";
  return "cannot be opened: " + errno_text(error);
}

// Opens `relative` under the bag's folder one component at a time, none of them followed if a symbolic link.
Result<Descriptor> open_inside(int root, std::string_view relative) {
  Descriptor folder(::dup(root));
  if (folder.get() < 0) return Error{std::string(relative) + ": cannot be opened: " + errno_text(errno)};
  size_t start = 0;
  while (true) {
    const size_t slash = relative.find('/', start);
    const std::string name(relative.substr(start, slash == std::string_view::npos ? slash : slash - start));
    const bool last = slash == std::string_view::npos;
    const int flags = O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY | O_NONBLOCK | (last ? 0 : O_DIRECTORY);
    Descriptor next(::openat(folder.get(), name.c_str(), flags));
    if (next.get() < 0) {
      const int error = errno;
      return Error{encode_manifest_path(relative) + ": " + open_problem(error),
                   error == ELOOP || error == ENOENT || error == ENOTDIR ? ErrorKind::Invalid : ErrorKind::Failed};
    }
    if (last) return next;
    folder = std::move(next);
    start = slash + 1;
  }
}

// A regular file under the bag, whole, refused over `max_bytes` (`limit_name` says which limit).
Result<std::string> read_inside(int root, std::string_view relative, uint64_t max_bytes, std::string_view limit_name) {
  const std::string label = encode_manifest_path(relative);
  MW_ASSIGN_OR_RETURN(Descriptor file, open_inside(root, relative));
  struct stat info {};
  if (::fstat(file.get(), &info) != 0) return Error{label + ": cannot be read: " + errno_text(errno)};
  if (!S_ISREG(info.st_mode)) {
    return invalid(label + ": is " + std::string(file_type_name(info.st_mode)) + ", expected a regular file");
  }
  if (static_cast<uint64_t>(info.st_size) > max_bytes) {
    return invalid(label + ": is " + std::to_string(info.st_size) + " bytes, over the " + size_text(max_bytes) +
                   " limit for " + std::string(limit_name));
  }
  std::string bytes(static_cast<size_t>(info.st_size), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(file.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Error{label + ": read error: " + errno_text(errno)};
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  bytes.resize(done);  // a file that shrank meanwhile is read as it is now, and its digest will say so
  return bytes;
}

// ---------------------------------------------------------------------------------------------------------------
// Reading: the parts of a bag

struct PayloadEntry {
  std::string path;  // "data/..."
  uint64_t size = 0;
};

Status check_bagit_txt(int root) {
  MW_ASSIGN_OR_RETURN(const std::string text, read_inside(root, "bagit.txt", kMaxBagTagFileBytes, "a tag file"));
  if (text.starts_with("\xEF\xBB\xBF")) return invalid("bagit.txt: begins with a byte order mark (RFC 8493 2.1.1)");
  MW_ASSIGN_OR_RETURN(const BagInfo elements, parse_tag_elements(text, "bagit.txt"));
  if (split_lines(text).size() != 2 || elements.size() != 2 || elements[0].first != "BagIt-Version" ||
      elements[1].first != "Tag-File-Character-Encoding") {
    return invalid(
        "bagit.txt: expected exactly the two lines 'BagIt-Version: M.N' and 'Tag-File-Character-Encoding: "
        "ENCODING'");
  }
  if (elements[0].second != "1.0") {
    return invalid("bagit.txt: BagIt-Version is '" + elements[0].second + "', only 1.0 is read");
  }
  if (!iequals(elements[1].second, "UTF-8")) {
    return invalid("bagit.txt: Tag-File-Character-Encoding is '" + elements[1].second + "', only UTF-8 is read");
  }
  return {};
}

// "data/..." for a path found under root/data.
std::string payload_name(const fs::path& root, const fs::path& path) {
  return std::string(kPayloadPrefix) + path.lexically_relative(root / "data").string();
}

// Every regular file under data/, sorted by path; a symbolic link or a special file anywhere there is refused.
Result<std::vector<PayloadEntry>> list_payload(const fs::path& root) {
  std::vector<PayloadEntry> files;
  uint64_t total = 0;
  std::error_code ec;
  fs::recursive_directory_iterator it(root / "data", fs::directory_options::none, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = payload_name(root, it->path());
    const fs::file_status status = it->symlink_status(ec);
    if (ec) break;
    if (fs::is_symlink(status)) return invalid(encode_manifest_path(name) + ": is a symbolic link (refused)");
    if (fs::is_directory(status)) continue;
    if (!fs::is_regular_file(status)) return invalid(encode_manifest_path(name) + ": is not a regular file");
    const uint64_t size = it->file_size(ec);
    if (ec) break;
    if (size > kMaxBagPayloadFileBytes || (total += size) > kMaxBagPayloadBytes ||
        files.size() >= kMaxBagPayloadFiles) {
      return invalid(encode_manifest_path(name) + ": over the limits for a payload (" +
                     size_text(kMaxBagPayloadFileBytes) + " a file, " + size_text(kMaxBagPayloadBytes) + " and " +
                     std::to_string(kMaxBagPayloadFiles) + " files in all)");
    }
    files.push_back({name, size});
  }
  if (ec) return Error{"data/: cannot be listed: " + ec.message()};
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return files;
}

// The bag's top-level names: data/ must be a folder, and nothing there may be a symbolic link.
Result<std::vector<std::string>> list_top_level(const fs::path& root) {
  std::vector<std::string> names;
  std::error_code ec;
  bool has_data = false;
  for (fs::directory_iterator it(root, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const fs::file_status status = it->symlink_status(ec);
    if (ec) break;
    if (fs::is_symlink(status)) return invalid(encode_manifest_path(name) + ": is a symbolic link (refused)");
    if (name == "data") {
      if (!fs::is_directory(status)) return invalid("data: is not a folder");
      has_data = true;
    }
    names.push_back(name);
  }
  if (ec) return Error{"cannot list the bag's folder: " + ec.message()};
  if (!has_data) return invalid("data/: is missing (the payload folder)");
  std::sort(names.begin(), names.end());
  return names;
}

struct ManifestLine {
  std::string digest;
  size_t line = 0;  // 0-based
};

struct Manifest {
  std::string file;  // "manifest-sha256.txt"
  const DigestAlgorithm* algorithm = nullptr;
  std::map<std::string, ManifestLine> entries;  // decoded path -> digest
};

bool is_hex(std::string_view text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); });
}

// Why a manifest's decoded path is not acceptable there, or nullopt: a payload manifest lists data/ only, a tag
// manifest anything else.
std::optional<std::string> manifest_path_problem(std::string_view path, bool payload) {
  if (auto unsafe = unsafe_bag_path_reason(path)) return "unsafe path: " + *unsafe;
  const bool in_data = path.starts_with(kPayloadPrefix);
  if (payload && !in_data) return std::string("path is not inside data/");
  if (!payload && (in_data || path == "data")) return std::string("a tag manifest lists a payload file");
  return std::nullopt;
}

// One line: the digest, one or more spaces or tabs, the percent-encoded path.
Status parse_manifest_line(std::string_view line, size_t index, size_t hex_size, bool payload, Manifest& manifest) {
  const std::string where = line_ref(manifest.file, index);
  const size_t space = line.find_first_of(" \t");
  const size_t path_start = space == std::string_view::npos ? space : line.find_first_not_of(" \t", space);
  if (space != hex_size || !is_hex(line.substr(0, space)) || path_start == std::string_view::npos) {
    return invalid(where + ": expected '<" + std::to_string(hex_size) + " hexadecimal digits>  <path>'");
  }
  const std::optional<std::string> path = decode_manifest_path(line.substr(path_start));
  if (!path) return invalid(where + ": a '%' that is not %25, %0D or %0A in the path");
  if (auto problem = manifest_path_problem(*path, payload)) {
    return invalid(where + ": " + encode_manifest_path(*path) + ": " + *problem);
  }
  const auto [it, added] =
      manifest.entries.try_emplace(*path, ManifestLine{to_lower_ascii(line.substr(0, space)), index});
  if (!added) {
    return invalid(where + ": " + encode_manifest_path(*path) + ": listed again (first on line " +
                   std::to_string(it->second.line + 1) + ")");
  }
  return {};
}

Result<Manifest> read_manifest_file(int root, const std::string& file, bool payload) {
  const std::string_view prefix = payload ? "manifest-" : "tagmanifest-";
  const std::string name = file.substr(prefix.size(), file.size() - prefix.size() - 4);
  Manifest manifest{file, find_algorithm(name), {}};
  if (!manifest.algorithm) {
    return invalid(file + ": unsupported algorithm '" + name + "': expected one of " + algorithm_names());
  }
  MW_ASSIGN_OR_RETURN(const size_t hex_size, digest_hex_size(*manifest.algorithm));
  MW_ASSIGN_OR_RETURN(const std::string text, read_inside(root, file, kMaxBagManifestBytes, "a manifest"));
  MW_TRY(check_utf8(file, text));
  const std::vector<std::string_view> lines = split_lines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    MW_TRY(parse_manifest_line(lines[i], i, hex_size, payload, manifest));
  }
  return manifest;
}

bool is_manifest_name(std::string_view name, std::string_view prefix) {
  return name.starts_with(prefix) && name.ends_with(".txt") && name.size() > prefix.size() + 4;
}

// Every payload file in the manifest once (the map has no repeats), and nothing listed that is not there.
Status check_manifest_covers(const Manifest& manifest, const std::vector<PayloadEntry>& payload) {
  std::set<std::string_view> present;
  for (const PayloadEntry& entry : payload) {
    present.insert(entry.path);
    if (!manifest.entries.contains(entry.path)) {
      return invalid(encode_manifest_path(entry.path) + ": not listed in " + manifest.file);
    }
  }
  for (const auto& [path, line] : manifest.entries) {
    if (!present.contains(path)) {
      return invalid(line_ref(manifest.file, line.line) + ": " + encode_manifest_path(path) +
                     ": listed, but no such file in data/");
    }
  }
  return {};
}

Status check_digest(const Manifest& manifest, const std::string& path, std::string_view bytes) {
  MW_ASSIGN_OR_RETURN(const std::string actual, digest_hex(*manifest.algorithm, bytes));
  const std::string& expected = manifest.entries.at(path).digest;
  if (actual != expected) {
    return invalid(encode_manifest_path(path) + ": " + std::string(manifest.algorithm->name) + " is " + actual + ", " +
                   manifest.file + " says " + expected);
  }
  return {};
}

Result<uint64_t> parse_count(std::string_view text) {
  uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return Error{"not a count"};
  return value;
}

// Payload-Oxum (RFC 8493 2.2.2): "OCTETS.FILES" of the payload; every occurrence must agree with it.
Status check_payload_oxum(const BagInfo& info, const std::vector<PayloadEntry>& payload) {
  uint64_t octets = 0;
  for (const PayloadEntry& entry : payload) octets += entry.size;
  const std::string actual = std::to_string(octets) + "." + std::to_string(payload.size());
  for (const auto& [label, value] : info) {
    if (!iequals(label, "Payload-Oxum")) continue;
    const size_t dot = value.find('.');
    if (dot == std::string::npos) return invalid("bag-info.txt: Payload-Oxum '" + value + "' is not OCTETS.FILES");
    const auto said_octets = parse_count(std::string_view(value).substr(0, dot));
    const auto said_files = parse_count(std::string_view(value).substr(dot + 1));
    if (!said_octets || !said_files) {
      return invalid("bag-info.txt: Payload-Oxum '" + value + "' is not OCTETS.FILES");
    }
    if (*said_octets != octets || *said_files != payload.size()) {
      return invalid("bag-info.txt: Payload-Oxum says " + value + ", the payload is " + actual +
                     " (octets.files under data/)");
    }
  }
  return {};
}

// The payload manifests, every one complete; at least one.
Result<std::vector<Manifest>> read_payload_manifests(int root, const std::vector<std::string>& top,
                                                     const std::vector<PayloadEntry>& payload) {
  std::vector<Manifest> manifests;
  for (const std::string& name : top) {
    if (!is_manifest_name(name, "manifest-")) continue;
    MW_ASSIGN_OR_RETURN(Manifest manifest, read_manifest_file(root, name, true));
    MW_TRY(check_manifest_covers(manifest, payload));
    manifests.push_back(std::move(manifest));
  }
  if (manifests.empty()) return invalid("no payload manifest (manifest-ALGORITHM.txt)");
  return manifests;
}

// Reads every payload file once and checks it against every manifest.
Result<std::vector<BagFile>> read_payload(int root, const std::vector<PayloadEntry>& payload,
                                          const std::vector<Manifest>& manifests) {
  std::vector<BagFile> files;
  files.reserve(payload.size());
  for (const PayloadEntry& entry : payload) {
    MW_ASSIGN_OR_RETURN(std::string bytes, read_inside(root, entry.path, kMaxBagPayloadFileBytes, "a payload file"));
    for (const Manifest& manifest : manifests) MW_TRY(check_digest(manifest, entry.path, bytes));
    files.push_back({entry.path.substr(kPayloadPrefix.size()), std::move(bytes)});
  }
  return files;
}

Status check_tag_manifests(int root, const std::vector<std::string>& top) {
  for (const std::string& name : top) {
    if (!is_manifest_name(name, "tagmanifest-")) continue;
    MW_ASSIGN_OR_RETURN(const Manifest manifest, read_manifest_file(root, name, false));
    for (const auto& [path, line] : manifest.entries) {
      auto bytes = read_inside(root, path, kMaxBagManifestBytes, "a tag file");
      if (!bytes) return with_context(line_ref(name, line.line) + ": ", bytes.error());
      MW_TRY(check_digest(manifest, path, *bytes));
    }
  }
  return {};
}

Result<BagInfo> read_bag_info(int root, const std::vector<std::string>& top) {
  if (!std::binary_search(top.begin(), top.end(), "bag-info.txt")) return BagInfo{};
  MW_ASSIGN_OR_RETURN(const std::string text, read_inside(root, "bag-info.txt", kMaxBagTagFileBytes, "a tag file"));
  return parse_tag_elements(text, "bag-info.txt");
}

Result<Bag> read_bag_in(const fs::path& dir) {
  Descriptor root(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (root.get() < 0) return invalid("cannot open the bag's folder: " + errno_text(errno));
  MW_TRY(check_bagit_txt(root.get()));
  MW_ASSIGN_OR_RETURN(const std::vector<std::string> top, list_top_level(dir));
  MW_ASSIGN_OR_RETURN(const std::vector<PayloadEntry> payload, list_payload(dir));
  MW_ASSIGN_OR_RETURN(const std::vector<Manifest> manifests, read_payload_manifests(root.get(), top, payload));
  Bag bag;
  MW_ASSIGN_OR_RETURN(bag.payload, read_payload(root.get(), payload, manifests));
  MW_ASSIGN_OR_RETURN(bag.info, read_bag_info(root.get(), top));
  // After the digests, so a truncated file is named by its digest rather than only counted short here.
  MW_TRY(check_payload_oxum(bag.info, payload));
  MW_TRY(check_tag_manifests(root.get(), top));
  return bag;
}

// ---------------------------------------------------------------------------------------------------------------
// Writing

constexpr std::array<std::string_view, 3> kWrittenLabels = {"Bagging-Date", "Payload-Oxum", "Bag-Software-Agent"};

Status check_bag_date(std::string_view date) {
  const auto digits = [&](size_t at, size_t size) -> unsigned {
    const auto value = parse_count(date.substr(at, size));
    const bool all_digits =
        std::all_of(date.begin() + at, date.begin() + at + size, [](char c) { return c >= '0' && c <= '9'; });
    return value.ok() && all_digits ? static_cast<unsigned>(*value) : 0;  // 0 is no year, month or day here
  };
  const bool shaped = date.size() == 10 && date[4] == '-' && date[7] == '-';
  if (!shaped ||
      !std::chrono::year_month_day(std::chrono::year(static_cast<int>(digits(0, 4))), std::chrono::month(digits(5, 2)),
                                   std::chrono::day(digits(8, 2)))
           .ok() ||
      digits(0, 4) == 0) {
    return invalid("Bagging-Date '" + std::string(date) + "' is not a date YYYY-MM-DD");
  }
  return {};
}

Status check_info_element(const std::string& label, const std::string& value) {
  const std::string where = "bag-info.txt: label '" + encode_manifest_path(label) + "'";
  if (label.empty() || label.find_first_of(":\r\n") != std::string::npos || is_linear_space(label.front()) ||
      is_linear_space(label.back())) {
    return invalid(where + ": a label is not empty, has no ':', CR or LF, and does not begin or end with white space");
  }
  if (value.find_first_of("\r\n") != std::string::npos) {
    return invalid(where + ": the value has a line break (values are written on one line)");
  }
  if (first_invalid_utf8(label) || first_invalid_utf8(value)) return invalid(where + ": not UTF-8");
  for (std::string_view written : kWrittenLabels) {
    if (iequals(label, written)) return invalid(where + ": write_bag writes it itself");
  }
  return {};
}

// The payload sorted by path, every path safe, none repeated, none both a file and the folder of another.
Result<std::vector<const BagFile*>> sorted_payload(const std::vector<BagFile>& payload) {
  std::vector<const BagFile*> files;
  uint64_t total = 0;
  for (const BagFile& file : payload) {
    const std::string name = "data/" + encode_manifest_path(file.path);
    if (auto unsafe = unsafe_bag_path_reason(file.path)) return invalid(name + ": unsafe path: " + *unsafe);
    if (file.bytes.size() > kMaxBagPayloadFileBytes || (total += file.bytes.size()) > kMaxBagPayloadBytes) {
      return invalid(name + ": over the limits for a payload (" + size_text(kMaxBagPayloadFileBytes) + " a file, " +
                     size_text(kMaxBagPayloadBytes) + " in all)");
    }
    files.push_back(&file);
  }
  if (files.size() > kMaxBagPayloadFiles) return invalid("more than " + std::to_string(kMaxBagPayloadFiles) + " files");
  std::sort(files.begin(), files.end(), [](const BagFile* a, const BagFile* b) { return a->path < b->path; });
  std::set<std::string_view> paths;
  for (const BagFile* file : files) {
    if (!paths.insert(file->path).second) return invalid("data/" + encode_manifest_path(file->path) + ": given twice");
  }
  for (const BagFile* file : files) {
    for (size_t slash = file->path.find('/'); slash != std::string::npos; slash = file->path.find('/', slash + 1)) {
      if (paths.contains(std::string_view(file->path).substr(0, slash))) {
        return invalid("data/" + encode_manifest_path(file->path.substr(0, slash)) +
                       ": both a file and the folder of data/" + encode_manifest_path(file->path));
      }
    }
  }
  return files;
}

struct TagFile {
  std::string name;
  std::string text;
};

Result<std::string> manifest_text(const DigestAlgorithm& algorithm, const std::vector<const BagFile*>& files) {
  std::string text;
  for (const BagFile* file : files) {
    MW_ASSIGN_OR_RETURN(const std::string digest, digest_hex(algorithm, file->bytes));
    text += digest + "  data/" + encode_manifest_path(file->path) + "\n";
  }
  return text;
}

std::string bag_info_text(const BagInfo& info, const std::vector<const BagFile*>& files, std::string_view date) {
  uint64_t octets = 0;
  for (const BagFile* file : files) octets += file->bytes.size();
  std::string text;
  for (const auto& [label, value] : info) text += label + ": " + value + "\n";
  text += "Bagging-Date: " + std::string(date) + "\n";
  text += "Payload-Oxum: " + std::to_string(octets) + "." + std::to_string(files.size()) + "\n";
  text += "Bag-Software-Agent: MotionWave " MW_VERSION "\n";
  return text;
}

// bagit.txt, bag-info.txt, the two payload manifests and the tag manifest over the four, in the order written.
Result<std::vector<TagFile>> tag_files(const BagInfo& info, const std::vector<const BagFile*>& files,
                                       std::string_view date) {
  std::vector<TagFile> tags = {{"bag-info.txt", bag_info_text(info, files, date)},
                               {"bagit.txt", std::string(kBagitTxt)}};
  MW_ASSIGN_OR_RETURN(std::string sha256, manifest_text(*find_algorithm("sha256"), files));
  MW_ASSIGN_OR_RETURN(std::string sha512, manifest_text(*find_algorithm("sha512"), files));
  tags.push_back({"manifest-sha256.txt", std::move(sha256)});
  tags.push_back({"manifest-sha512.txt", std::move(sha512)});
  std::string tag_manifest;
  for (const TagFile& tag : tags) {  // already sorted by name
    MW_ASSIGN_OR_RETURN(const std::string digest, digest_hex(*find_algorithm("sha256"), tag.text));
    tag_manifest += digest + "  " + tag.name + "\n";
  }
  tags.push_back({"tagmanifest-sha256.txt", std::move(tag_manifest)});
  return tags;
}

// `dir` may be written: absent (with its parent a folder), or an empty folder that the rename replaces.
Status check_target(const fs::path& dir) {
  if (dir.filename() == "." || dir.filename() == "..") return invalid("not a name a bag can be given");
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (status.type() == fs::file_type::not_found) {
    const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec)) return invalid("the folder " + parent.string() + " does not exist");
    return {};
  }
  if (ec) return Error{"cannot look at it: " + ec.message()};
  if (fs::is_symlink(status) || !fs::is_directory(status)) {
    return Error{"exists and is not a folder", ErrorKind::Conflict};
  }
  if (!fs::is_empty(dir, ec) || ec) return Error{"exists and is not an empty folder", ErrorKind::Conflict};
  return {};
}

Status sync_folder(const fs::path& folder) {
  Descriptor fd(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0 || ::fsync(fd.get()) != 0) return Error{folder.string() + ": fsync failed: " + errno_text(errno)};
  return {};
}

Status write_new_file(const fs::path& path, std::string_view bytes, const std::string& label) {
  Descriptor fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666));
  if (fd.get() < 0) return Error{label + ": cannot create it: " + errno_text(errno)};
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      return Error{label + ": write failed: " + errno_text(errno),
                   errno == ENOSPC ? ErrorKind::NoSpace : ErrorKind::Failed};
    done += static_cast<size_t>(n);
  }
  // The bytes reach the disk before the bag's name does: a crash leaves no bag or a whole one.
  if (::fsync(fd.get()) != 0) return Error{label + ": fsync failed: " + errno_text(errno)};
  return {};
}

std::string random_suffix() {
  static constexpr char kLetters[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  thread_local std::mt19937_64 generator{std::random_device{}()};
  std::string suffix(8, 'a');
  for (char& c : suffix) c = kLetters[generator() % (sizeof kLetters - 1)];
  return suffix;
}

// The folder a bag is written in, beside its target as .NAME.part-PID-XXXXXXXX; removed unless published.
class StagingFolder {
 public:
  static Result<StagingFolder> create(const fs::path& target) {
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const std::string stem = "." + target.filename().string() + ".part-" + std::to_string(::getpid()) + "-";
    for (int attempt = 0; attempt < 100; ++attempt) {
      fs::path candidate = parent / (stem + random_suffix());
      if (::mkdir(candidate.c_str(), 0777) == 0) return StagingFolder(std::move(candidate));
      if (errno != EEXIST) return Error{"cannot create a folder in " + parent.string() + ": " + errno_text(errno)};
    }
    return Error{"cannot create a temporary folder beside it (100 names taken)"};
  }
  StagingFolder(StagingFolder&& other) noexcept
      : path_(std::exchange(other.path_, {})), folders_(std::move(other.folders_)) {}
  StagingFolder& operator=(StagingFolder&&) = delete;
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  ~StagingFolder() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }

  Status make_folder(const std::string& relative) {
    folders_.insert(path_ / relative);
    if (::mkdir((path_ / relative).c_str(), 0777) != 0) {
      return Error{relative + ": cannot create the folder: " + errno_text(errno)};
    }
    return {};
  }

  // Writes `relative` ('/'-separated, already checked safe), making its folders.
  Status write(const std::string& relative, std::string_view bytes) {
    const fs::path file = path_ / relative;
    for (fs::path folder = file.parent_path(); folder != path_ && !folders_.contains(folder);
         folder = folder.parent_path()) {
      folders_.insert(folder);
    }
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) return Error{encode_manifest_path(relative) + ": cannot create its folder: " + ec.message()};
    return write_new_file(file, bytes, encode_manifest_path(relative));
  }

  // Syncs every folder written, renames the whole onto `target` and syncs the folder it is in.
  Status publish(const fs::path& target) {
    for (const fs::path& folder : folders_) MW_TRY(sync_folder(folder));
    MW_TRY(sync_folder(path_));
    if (::rename(path_.c_str(), target.c_str()) != 0) {
      return Error{"cannot rename " + path_.filename().string() + " onto it: " + errno_text(errno),
                   errno == ENOTEMPTY || errno == EEXIST ? ErrorKind::Conflict : ErrorKind::Failed};
    }
    path_.clear();
    return sync_folder(target.has_parent_path() ? target.parent_path() : fs::path("."));
  }

 private:
  explicit StagingFolder(fs::path path) : path_(std::move(path)) {}
  fs::path path_;
  std::set<fs::path> folders_;
};

Status write_bag_in(const fs::path& target, const Bag& bag, std::string_view date) {
  MW_TRY(check_bag_date(date));
  for (const auto& [label, value] : bag.info) MW_TRY(check_info_element(label, value));
  MW_ASSIGN_OR_RETURN(const std::vector<const BagFile*> files, sorted_payload(bag.payload));
  MW_TRY(check_target(target));
  MW_ASSIGN_OR_RETURN(const std::vector<TagFile> tags, tag_files(bag.info, files, date));
  MW_ASSIGN_OR_RETURN(StagingFolder staging, StagingFolder::create(target));
  MW_TRY(staging.make_folder("data"));  // there even when the payload is empty
  for (const BagFile* file : files) MW_TRY(staging.write("data/" + file->path, file->bytes));
  for (const TagFile& tag : tags) MW_TRY(staging.write(tag.name, tag.text));
  return staging.publish(target);
}

}  // namespace

Result<Bag> read_bag(const fs::path& dir) {
  auto bag = read_bag_in(dir);
  if (!bag) return with_context("bag " + dir.string() + ": ", bag.error());
  return bag;
}

Status write_bag(const fs::path& dir, const Bag& bag, std::string_view bagging_date) {
  // "out/bag/" names the folder out/bag.
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  auto written = write_bag_in(target, bag, bagging_date);
  if (!written) return with_context("bag " + dir.string() + ": ", written.error());
  return written;
}

}  // namespace mw

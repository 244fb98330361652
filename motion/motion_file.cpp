#include "motion/motion_file.h"

#include <algorithm>
#include <cctype>
#include <system_error>
#include <vector>

#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/file_io.h"
#include "motion/text_scan.h"

namespace mw {

Result<std::string> read_file_bytes(const std::filesystem::path& path, uint64_t max_bytes) {
  return read_regular_file(path, max_bytes);
}

Result<std::filesystem::path> find_asf_for(const std::filesystem::path& amc_path) {
  namespace fs = std::filesystem;
  const fs::path folder = amc_path.has_parent_path() ? amc_path.parent_path() : fs::path(".");
  std::vector<fs::path> candidates;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && lower_extension(entry.path()) == ".asf") candidates.push_back(entry.path());
  }
  if (ec) return Error{folder.string() + ": cannot list the folder to find the ASF: " + ec.message()};
  if (candidates.size() == 1) return candidates.front();
  // CMU names the skeleton after the subject: 86.asf for 86_01.amc. Take the longest stem that prefixes the AMC's.
  const std::string amc_stem = amc_path.stem().string();
  const fs::path* best = nullptr;
  for (const fs::path& candidate : candidates) {
    const std::string stem = candidate.stem().string();
    if (amc_stem.rfind(stem, 0) == 0 && (!best || stem.size() > best->stem().string().size())) best = &candidate;
  }
  if (best) return *best;
  return Error{amc_path.string() + ": no ASF skeleton found beside it (" + std::to_string(candidates.size()) +
                   " .asf files in " + folder.string() + "); name the ASF to read it with",
               ErrorKind::MissingInput};
}

Result<ParsedMotion> read_motion_file(const std::filesystem::path& path, const ReadOptions& options,
                                      const std::optional<std::filesystem::path>& asf_path) {
  const std::string ext = lower_extension(path);
  if (ext == ".bvh") {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    return read_bvh(*bytes, path.string(), options);
  }
  if (ext == ".amc") {
    std::filesystem::path asf;
    if (asf_path) {
      asf = *asf_path;
    } else {
      auto found = find_asf_for(path);
      if (!found) return found.error();
      asf = *found;
    }
    auto asf_bytes = read_file_bytes(asf);
    if (!asf_bytes) return asf_bytes.error();
    auto amc_bytes = read_file_bytes(path);
    if (!amc_bytes) return amc_bytes.error();
    return read_asf_amc(*asf_bytes, asf.string(), *amc_bytes, path.string(), options);
  }
  return Error{path.string() + ": unsupported file type '" + ext + "': expected .bvh or .amc"};
}

}  // namespace mw

#include "motion/motion_file.h"

#include <algorithm>
#include <cctype>
#include <system_error>
#include <vector>

#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/c3d.h"
#include "motion/file_io.h"
#include "motion/kinect_csv.h"
#include "motion/qualisys_tsv.h"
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

namespace {

Result<MotionFile> read_bvh_source(const std::filesystem::path& path, std::string bytes, const ReadOptions& options,
                                   const std::optional<std::filesystem::path>&) {
  MotionFile out;
  MW_ASSIGN_OR_RETURN(out.motion, read_bvh(bytes, path.string(), options));
  out.files.push_back({path.filename().string(), std::move(bytes)});
  return out;
}

// The AMC with its ASF (the companion given, else found beside it), both kept as read.
Result<MotionFile> read_amc_source(const std::filesystem::path& path, std::string bytes, const ReadOptions& options,
                                   const std::optional<std::filesystem::path>& companion) {
  std::filesystem::path asf;
  if (companion) {
    asf = *companion;
  } else {
    MW_ASSIGN_OR_RETURN(asf, find_asf_for(path));
  }
  MW_ASSIGN_OR_RETURN(std::string asf_bytes, read_file_bytes(asf));
  MotionFile out;
  MW_ASSIGN_OR_RETURN(out.motion, read_asf_amc(asf_bytes, asf.string(), bytes, path.string(), options));
  out.files.push_back({path.filename().string(), std::move(bytes)});
  out.files.push_back({asf.filename().string(), std::move(asf_bytes)});
  return out;
}

Result<MotionFile> read_kinect_source(const std::filesystem::path& path, std::string bytes, const ReadOptions&,
                                      const std::optional<std::filesystem::path>&) {
  MotionFile out;
  MW_ASSIGN_OR_RETURN(out.positions, read_kinect_csv(bytes, path.string()));
  out.files.push_back({path.filename().string(), std::move(bytes)});
  return out;
}

Result<MotionFile> read_c3d_source(const std::filesystem::path& path, std::string bytes, const ReadOptions&,
                                   const std::optional<std::filesystem::path>&) {
  MotionFile out;
  MW_ASSIGN_OR_RETURN(out.markers, read_c3d(bytes, path.string()));
  out.files.push_back({path.filename().string(), std::move(bytes)});
  return out;
}

Result<MotionFile> read_qualisys_source(const std::filesystem::path& path, std::string bytes, const ReadOptions&,
                                        const std::optional<std::filesystem::path>&) {
  MotionFile out;
  MW_ASSIGN_OR_RETURN(out.markers, read_qualisys_tsv(bytes, path.string()));
  out.files.push_back({path.filename().string(), std::move(bytes)});
  return out;
}

// The table: a new format is one row here and its reader.
constexpr MotionFormat kFormats[] = {
    {".bvh", "BVH", true, read_bvh_source},
    {".amc", "ASF/AMC", true, read_amc_source},
    {".csv", "Kinect CSV", false, read_kinect_source},
    {".c3d", "C3D", false, read_c3d_source},
    {".tsv", "Qualisys TSV", false, read_qualisys_source},
};

}  // namespace

std::span<const MotionFormat> motion_formats() { return kFormats; }

const MotionFormat* find_motion_format(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  for (const MotionFormat& format : kFormats) {
    if (format.extension == ext) return &format;
  }
  return nullptr;
}

std::string motion_format_list(bool skeleton_only) {
  std::vector<std::string> names;
  for (const MotionFormat& format : kFormats) {
    if (!skeleton_only || format.has_skeleton) {
      names.push_back(std::string(format.kind) + " (" + std::string(format.extension) + ")");
    }
  }
  std::string out;
  for (size_t k = 0; k < names.size(); ++k) out += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return out;
}

Result<MotionFile> read_motion_file(const std::filesystem::path& path, std::string bytes, const ReadOptions& options,
                                    const std::optional<std::filesystem::path>& companion) {
  const MotionFormat* format = find_motion_format(path);
  if (!format) {
    const std::string ext = lower_extension(path);
    return Error{path.string() + ": " + (ext.empty() ? std::string("a file without an extension") : "'" + ext + "'") +
                     " is no kind of motion file MotionWave reads; it reads " + motion_format_list(),
                 ErrorKind::Invalid};
  }
  MW_ASSIGN_OR_RETURN(MotionFile out, format->read(path, std::move(bytes), options, companion));
  out.kind = format->kind;
  return out;
}

Result<MotionFile> read_motion_file(const std::filesystem::path& path, const ReadOptions& options,
                                    const std::optional<std::filesystem::path>& companion) {
  if (!find_motion_format(path)) return read_motion_file(path, std::string(), options, companion);
  MW_ASSIGN_OR_RETURN(std::string bytes, read_file_bytes(path));
  return read_motion_file(path, std::move(bytes), options, companion);
}

Result<ParsedMotion> read_skeleton_motion(const std::filesystem::path& path, const ReadOptions& options,
                                          const std::optional<std::filesystem::path>& asf_path) {
  MW_ASSIGN_OR_RETURN(MotionFile file, read_motion_file(path, options, asf_path));
  if (!file.motion) {
    const char* holds = file.markers ? " file holds marker tracks only" : " file holds joint positions only";
    return Error{path.string() + ": a " + std::string(file.kind) + holds + ", no skeleton; a skeleton comes from " +
                     motion_format_list(true),
                 ErrorKind::Invalid};
  }
  return std::move(*file.motion);
}

}  // namespace mw

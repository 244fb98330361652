// The pose index file: its JSON header, its aligned sections and LZ4, saving and loading (docs/pose-index.md).
#include <flann/flann.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "index/impl/pose_index_impl.h"
#include "index/pose_index.h"
#include "motion/file_io.h"
#include "motion/text_scan.h"

namespace mw {

using namespace impl;  // the state and FLANN glue shared by the files of PoseIndex

namespace {

using nlohmann::json;

json info_to_json(const PoseIndexInfo& info) {
  json takes = json::array();
  for (const PoseTakeRows& take : info.takes) {
    takes.push_back({{"id", take.take_id},
                     {"name", take.name},
                     {"frame_rate", take.frame_rate},
                     {"first_row", take.first_row},
                     {"frames", take.frame_count}});
  }
  json skipped = json::array();
  for (const PoseSkippedTake& take : info.source.skipped_takes) {
    skipped.push_back(
        {{"id", take.take_id}, {"name", take.name}, {"frames", take.frame_count}, {"reason", take.reason}});
  }
  json clips = json::array();
  for (const PoseClipSpan& clip : info.source.clips) {
    clips.push_back({clip.clip_id, clip.take_id, clip.begin_frame, clip.end_frame});
  }
  const PoseFeatureOptions& f = info.features;
  const PoseIndexParams& p = info.params;
  return {
      {"format", "motionwave-pose-index"},
      {"version", kFormatVersion},
      {"library", {{"path", info.source.library_path}, {"generation", info.source.library_generation}}},
      {"built_at", info.built_at},
      {"build_s", info.build_s},
      {"features",
       {{"count", info.feature_count},
        {"velocities", f.velocities},
        {"velocity_window_s", f.velocity_window_s},
        {"weights",
         {{"positions", f.position_weight}, {"root_height", f.root_height_weight}, {"velocities", f.velocity_weight}}},
        {"names", pose_feature_names(f)}}},
      {"index",
       {{"algorithm", pose_index_algorithm_name(p.algorithm)},
        {"kdtree_trees", p.kdtree_trees},
        {"kmeans_branching", p.kmeans_branching},
        {"kmeans_iterations", p.kmeans_iterations},
        {"checks", p.checks},
        {"autotuned_target_precision", p.autotuned_target_precision},
        {"autotuned_sample_fraction", p.autotuned_sample_fraction},
        {"random_seed", p.random_seed},
        {"tuned", info.tuned},
        {"flann_memory_bytes", info.flann_memory_bytes}}},
      {"rows", info.row_count},
      {"takes", takes},
      {"skipped_takes", skipped},
      {"clips", clips}};
}

// A whole number that fits T: nlohmann's get<int>() would read 4294967297 as 1. Thrown as the header's damage.
template <class T>
T whole(const json& value, const char* what) {
  const bool fits = value.is_number_unsigned()  ? value.get<uint64_t>() <= uint64_t(std::numeric_limits<T>::max())
                    : value.is_number_integer() ? value.get<int64_t>() >= int64_t(std::numeric_limits<T>::min()) &&
                                                      value.get<int64_t>() <= int64_t(std::numeric_limits<T>::max())
                                                : false;
  if (!fits) throw std::out_of_range(std::string(what) + ": " + value.dump() + " is not a whole number in range");
  return static_cast<T>(value.get<int64_t>());
}

Result<PoseIndexInfo> info_from_json(const json& header) {
  try {
    if (header.at("format").get<std::string>() != "motionwave-pose-index") return Error{"not a pose index"};
    PoseIndexInfo info;
    info.format_version = whole<int>(header.at("version"), "version");
    if (info.format_version != static_cast<int>(kFormatVersion)) {
      return Error{"pose index format version " + std::to_string(info.format_version) + ", this build reads " +
                   std::to_string(kFormatVersion)};
    }
    info.source.library_path = header.at("library").at("path").get<std::string>();
    info.source.library_generation = header.at("library").at("generation").get<int64_t>();
    info.built_at = header.at("built_at").get<std::string>();
    info.build_s = header.at("build_s").get<double>();
    const json& f = header.at("features");
    info.feature_count = whole<int>(f.at("count"), "count");
    info.features.velocities = f.at("velocities").get<bool>();
    info.features.velocity_window_s = f.at("velocity_window_s").get<double>();
    info.features.position_weight = f.at("weights").at("positions").get<float>();
    info.features.root_height_weight = f.at("weights").at("root_height").get<float>();
    info.features.velocity_weight = f.at("weights").at("velocities").get<float>();
    const json& p = header.at("index");
    auto algorithm = parse_pose_index_algorithm(p.at("algorithm").get<std::string>());
    if (!algorithm) return algorithm.error();
    info.params.algorithm = *algorithm;
    info.params.kdtree_trees = whole<int>(p.at("kdtree_trees"), "kdtree_trees");
    info.params.kmeans_branching = whole<int>(p.at("kmeans_branching"), "kmeans_branching");
    info.params.kmeans_iterations = whole<int>(p.at("kmeans_iterations"), "kmeans_iterations");
    info.params.checks = whole<int>(p.at("checks"), "checks");
    info.params.autotuned_target_precision = p.at("autotuned_target_precision").get<float>();
    info.params.autotuned_sample_fraction = p.at("autotuned_sample_fraction").get<float>();
    info.params.random_seed = whole<unsigned>(p.at("random_seed"), "random_seed");
    info.tuned = p.at("tuned").get<std::string>();
    info.flann_memory_bytes = p.at("flann_memory_bytes").get<int64_t>();
    info.row_count = whole<int>(header.at("rows"), "rows");
    for (const json& take : header.at("takes")) {
      info.takes.push_back({take.at("id").get<int64_t>(), take.at("name").get<std::string>(),
                            take.at("frame_rate").get<double>(), whole<int>(take.at("first_row"), "first_row"),
                            whole<int>(take.at("frames"), "frames")});
    }
    for (const json& take : header.at("skipped_takes")) {
      info.source.skipped_takes.push_back({take.at("id").get<int64_t>(), take.at("name").get<std::string>(),
                                           whole<int>(take.at("frames"), "frames"),
                                           take.at("reason").get<std::string>()});
    }
    for (const json& clip : header.at("clips")) {
      info.source.clips.push_back({clip.at(0).get<int64_t>(), clip.at(1).get<int64_t>(),
                                   whole<int>(clip.at(2), "clip begin"), whole<int>(clip.at(3), "clip end")});
    }
    if (info.feature_count != pose_feature_count(info.features)) return Error{"feature count does not fit options"};
    int expected_row = 0;
    for (const PoseTakeRows& take : info.takes) {
      if (take.first_row != expected_row || take.frame_count < 0) return Error{"take rows are not contiguous"};
      expected_row += take.frame_count;
    }
    if (expected_row != info.row_count) return Error{"take rows do not add up to the row count"};
    return info;
  } catch (const std::exception& e) {
    return Error{std::string("damaged header: ") + e.what()};
  }
}

struct FileCloser {
  void operator()(FILE* file) const {
    if (file) std::fclose(file);
  }
};
using File = std::unique_ptr<FILE, FileCloser>;

// The bytes after the header: the sections in this order, each starting at a multiple of kAlignment.
struct SectionLayout {
  size_t features = 0, row_take_ids = 0, row_frames = 0, offsets = 0, scales = 0, flann = 0;
};

SectionLayout section_layout(size_t rows, size_t columns) {
  SectionLayout layout;
  size_t at = 0;
  auto place = [&](size_t bytes) {
    const size_t here = at;
    at = aligned(at + bytes);
    return here;
  };
  layout.features = place(rows * columns * sizeof(float));
  layout.row_take_ids = place(rows * sizeof(int64_t));
  layout.row_frames = place(rows * sizeof(int32_t));
  layout.offsets = place(columns * sizeof(float));
  layout.scales = place(columns * sizeof(float));
  layout.flann = at;
  return layout;
}

struct Header {
  PoseIndexInfo info;
  size_t data_start = 0;  // file offset of the sections
  bool has_flann = false;
};

Result<Header> read_header(FILE* file, const std::string& label) {
  char prefix[kPrefixBytes];
  if (std::fread(prefix, 1, kPrefixBytes, file) != kPrefixBytes || std::memcmp(prefix, kMagic, sizeof kMagic) != 0) {
    return Error{label + ": not a MotionWave pose index"};
  }
  uint32_t version = 0, marker = 0;
  uint64_t header_bytes = 0;
  std::memcpy(&version, prefix + 8, 4);
  std::memcpy(&marker, prefix + 12, 4);
  std::memcpy(&header_bytes, prefix + 16, 8);
  if (marker != kEndianMarker) return Error{label + ": written on a machine of other byte order"};
  if (version != kFormatVersion) {
    return Error{label + ": pose index format version " + std::to_string(version) + ", this build reads " +
                 std::to_string(kFormatVersion) + "; it must be rebuilt"};
  }
  if (header_bytes > (64u << 20)) return Error{label + ": damaged header"};
  std::string text(header_bytes, '\0');
  if (std::fread(text.data(), 1, text.size(), file) != text.size()) return Error{label + ": truncated header"};
  if (json_too_deep_at(text)) return Error{label + ": damaged header (JSON nested too deep)"};
  const json document = json::parse(text, nullptr, false);
  if (document.is_discarded()) return Error{label + ": damaged header"};
  auto info = info_from_json(document);
  if (!info) return Error{label + ": " + info.error().message};
  Header header{std::move(*info), aligned(kPrefixBytes + header_bytes), document.value("has_flann", false)};
  return header;
}

Status read_exactly(FILE* file, size_t offset, void* data, size_t bytes, const std::string& label) {
  if (bytes == 0) return {};
  if (fseeko(file, static_cast<off_t>(offset), SEEK_SET) != 0 || std::fread(data, 1, bytes, file) != bytes) {
    return Error{label + ": truncated"};
  }
  return {};
}

}  // namespace

Status PoseIndex::save(const std::filesystem::path& path) const {
  const std::string label = path.string();
  const Impl& d = *impl_;
  json header = info_to_json(d.info);
  header["has_flann"] = d.flann != nullptr;
  const std::string text = header.dump();
  const size_t data_start = aligned(kPrefixBytes + text.size());
  const size_t rows = static_cast<size_t>(d.features.row_count());
  const size_t columns = static_cast<size_t>(d.features.feature_count);
  const SectionLayout layout = section_layout(rows, columns);
  {
    // A fresh PATH.part-PID-XXXXXX (O_EXCL, O_NOFOLLOW): a planted link is never followed, two builds never share.
    auto temporary = TemporaryFile::create(path);
    if (!temporary) return temporary.error();
    std::FILE* const out = temporary->stream();
    char prefix[kPrefixBytes];
    const uint64_t header_bytes = text.size();
    std::memcpy(prefix, kMagic, sizeof kMagic);
    std::memcpy(prefix + 8, &kFormatVersion, 4);
    std::memcpy(prefix + 12, &kEndianMarker, 4);
    std::memcpy(prefix + 16, &header_bytes, 8);
    bool ok = std::fwrite(prefix, 1, kPrefixBytes, out) == kPrefixBytes &&
              std::fwrite(text.data(), 1, text.size(), out) == text.size();
    auto write_at = [&](size_t offset, const void* data, size_t bytes) {
      if (!ok) return;
      // Zero padding up to the section's aligned start.
      const long here = std::ftell(out);
      const size_t target = data_start + offset;
      if (here < 0 || static_cast<size_t>(here) > target) {
        ok = false;
        return;
      }
      static const char zeros[kAlignment] = {};
      ok = std::fwrite(zeros, 1, target - static_cast<size_t>(here), out) == target - static_cast<size_t>(here);
      if (ok && bytes > 0) ok = std::fwrite(data, 1, bytes, out) == bytes;
    };
    write_at(layout.features, d.features.values.data(), rows * columns * sizeof(float));
    write_at(layout.row_take_ids, d.features.row_take_ids.data(), rows * sizeof(int64_t));
    write_at(layout.row_frames, d.features.row_frames.data(), rows * sizeof(int32_t));
    write_at(layout.offsets, d.normalisation.offsets.data(), columns * sizeof(float));
    write_at(layout.scales, d.normalisation.scales.data(), columns * sizeof(float));
    write_at(layout.flann, nullptr, 0);
    if (ok && d.flann) {
      try {
        d.flann->saveIndex(out);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    ok = ok && std::fflush(out) == 0 && !std::ferror(out);
    if (!ok) return Error{label + ": write failed"};  // the temporary is removed with it
    return temporary->publish();
  }
}

Result<PoseIndexInfo> pose_index_read_info(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) return Error{path.string() + ": cannot open"};
  auto header = read_header(file.get(), path.string());
  if (!header) return header.error();
  return std::move(header->info);
}

Result<PoseIndex> PoseIndex::load(const std::filesystem::path& path) {
  const std::string label = path.string();
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) return Error{label + ": cannot open"};
  auto header = read_header(file.get(), label);
  if (!header) return header.error();
  auto impl = std::make_unique<Impl>();
  impl->info = std::move(header->info);
  const size_t rows = static_cast<size_t>(impl->info.row_count);
  const size_t columns = static_cast<size_t>(impl->info.feature_count);
  const SectionLayout layout = section_layout(rows, columns);
  PoseFeatureMatrix& features = impl->features;
  features.feature_count = static_cast<int>(columns);
  features.takes = impl->info.takes;
  try {
    features.values.resize(rows * columns);
    features.row_take_ids.resize(rows);
    features.row_frames.resize(rows);
    impl->normalisation.offsets.resize(columns);
    impl->normalisation.scales.resize(columns);
  } catch (const std::bad_alloc&) {
    return Error{label + ": not enough memory for " + std::to_string(rows) + " rows"};
  }
  const size_t base = header->data_start;
  struct Section {
    size_t offset;
    void* data;
    size_t bytes;
  };
  const Section sections[] = {{layout.features, features.values.data(), rows * columns * sizeof(float)},
                              {layout.row_take_ids, features.row_take_ids.data(), rows * sizeof(int64_t)},
                              {layout.row_frames, features.row_frames.data(), rows * sizeof(int32_t)},
                              {layout.offsets, impl->normalisation.offsets.data(), columns * sizeof(float)},
                              {layout.scales, impl->normalisation.scales.data(), columns * sizeof(float)}};
  for (const Section& section : sections) {
    if (auto status = read_exactly(file.get(), base + section.offset, section.data, section.bytes, label); !status) {
      return status.error();
    }
  }
  for (const PoseTakeRows& take : features.takes) {
    for (int f = 0; f < take.frame_count; ++f) {
      const size_t r = static_cast<size_t>(take.first_row + f);
      if (features.row_take_ids[r] != take.take_id || features.row_frames[r] != f) {
        return Error{label + ": damaged row table"};
      }
    }
  }
  if (header->has_flann) {
    auto created = flann_create(features, flann::IndexParams(), flann_algorithm(impl->info.params.algorithm));
    if (!created) return Error{label + ": " + created.error().message};
    impl->flann = std::move(*created);
    try {
      flann::log_verbosity(flann::FLANN_LOG_NONE);
      if (fseeko(file.get(), static_cast<off_t>(base + layout.flann), SEEK_SET) != 0) {
        return Error{label + ": truncated"};
      }
      impl->flann->loadIndex(file.get());
    } catch (const std::exception& e) {
      return Error{label + ": damaged FLANN index (" + e.what() + ")"};
    }
    if (impl->flann->size() != rows || impl->flann->veclen() != columns) {
      return Error{label + ": the FLANN index does not fit the feature matrix"};
    }
  }
  impl->index_clips();
  return PoseIndex(std::move(impl));
}

}  // namespace mw

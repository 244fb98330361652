#include "index/pose_index.h"

// FLANN's headers are included here only, so that nothing else is rebuilt with them (docs/pose-index.md).
#include <flann/flann.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>

#include "motion/file_io.h"

namespace mw {

using FlannIndex = flann::NNIndex<flann::L2<float>>;

struct PoseIndex::Impl {
  PoseIndexInfo info;
  PoseFeatureMatrix features;  // normalised
  PoseNormalisation normalisation;
  std::unique_ptr<FlannIndex> flann;  // null for linear or an empty index
  std::map<int64_t, std::vector<PoseClipSpan>> clips_by_take;

  void index_clips() {
    clips_by_take.clear();
    for (const PoseClipSpan& clip : info.source.clips) clips_by_take[clip.take_id].push_back(clip);
  }
};

namespace {

using nlohmann::json;

constexpr char kMagic[8] = {'M', 'W', 'P', 'O', 'S', 'E', 'I', 'X'};
constexpr uint32_t kFormatVersion = 1;
constexpr uint32_t kEndianMarker = 0x01020304u;
constexpr size_t kPrefixBytes = sizeof kMagic + 4 + 4 + 8;
constexpr size_t kAlignment = 16;

size_t aligned(size_t bytes) { return (bytes + kAlignment - 1) / kAlignment * kAlignment; }

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

flann::flann_algorithm_t flann_algorithm(PoseIndexAlgorithm algorithm) {
  switch (algorithm) {
    case PoseIndexAlgorithm::kdtree:
      return flann::FLANN_INDEX_KDTREE;
    case PoseIndexAlgorithm::kmeans:
      return flann::FLANN_INDEX_KMEANS;
    case PoseIndexAlgorithm::autotuned:
      return flann::FLANN_INDEX_AUTOTUNED;
    case PoseIndexAlgorithm::linear:
      return flann::FLANN_INDEX_LINEAR;
  }
  return flann::FLANN_INDEX_LINEAR;
}

flann::IndexParams flann_build_params(const PoseIndexParams& params) {
  switch (params.algorithm) {
    case PoseIndexAlgorithm::kdtree:
      return flann::KDTreeIndexParams(params.kdtree_trees);
    case PoseIndexAlgorithm::kmeans:
      return flann::KMeansIndexParams(params.kmeans_branching, params.kmeans_iterations, flann::FLANN_CENTERS_KMEANSPP);
    case PoseIndexAlgorithm::autotuned:
      return flann::AutotunedIndexParams(params.autotuned_target_precision, 0.01f, 0.0f,
                                         params.autotuned_sample_fraction);
    case PoseIndexAlgorithm::linear:
      return flann::LinearIndexParams();
  }
  return flann::LinearIndexParams();
}

std::string describe_flann_params(const flann::IndexParams& params) {
  std::string text;
  for (const auto& [name, value] : params) {
    if (name == "search_params" || name == "speedup") continue;
    std::string shown;
    if (name == "algorithm") {
      switch (value.cast<flann::flann_algorithm_t>()) {
        case flann::FLANN_INDEX_KDTREE:
          shown = "kdtree";
          break;
        case flann::FLANN_INDEX_KMEANS:
          shown = "kmeans";
          break;
        case flann::FLANN_INDEX_LINEAR:
          shown = "linear";
          break;
        case flann::FLANN_INDEX_KDTREE_SINGLE:
          shown = "kdtree_single";
          break;
        default:
          shown = std::to_string(static_cast<int>(value.cast<flann::flann_algorithm_t>()));
      }
    } else if (value.type() == typeid(int)) {
      shown = std::to_string(value.cast<int>());
    } else if (value.type() == typeid(float)) {
      shown = std::to_string(value.cast<float>());
    } else {
      continue;
    }
    text += (text.empty() ? "" : ", ") + name + "=" + shown;
  }
  return text;
}

// Makes FLANN's index over the matrix (not yet built or loaded). FLANN reports errors by throwing: every call
// into it goes through this file's try blocks.
Result<std::unique_ptr<FlannIndex>> flann_create(const PoseFeatureMatrix& features, const flann::IndexParams& params,
                                                 flann::flann_algorithm_t algorithm) {
  try {
    flann::Matrix<float> dataset(const_cast<float*>(features.values.data()), features.row_count(),
                                 features.feature_count);
    return std::unique_ptr<FlannIndex>(
        flann::create_index_by_type<flann::L2<float>>(algorithm, dataset, params, flann::L2<float>()));
  } catch (const std::exception& e) {
    return Error{std::string("FLANN: ") + e.what()};
  }
}

// ---- the file -----------------------------------------------------------------------------------------------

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

Result<PoseIndexInfo> info_from_json(const json& header) {
  try {
    if (header.at("format").get<std::string>() != "motionwave-pose-index") return Error{"not a pose index"};
    PoseIndexInfo info;
    info.format_version = header.at("version").get<int>();
    if (info.format_version != static_cast<int>(kFormatVersion)) {
      return Error{"pose index format version " + std::to_string(info.format_version) + ", this build reads " +
                   std::to_string(kFormatVersion)};
    }
    info.source.library_path = header.at("library").at("path").get<std::string>();
    info.source.library_generation = header.at("library").at("generation").get<int64_t>();
    info.built_at = header.at("built_at").get<std::string>();
    info.build_s = header.at("build_s").get<double>();
    const json& f = header.at("features");
    info.feature_count = f.at("count").get<int>();
    info.features.velocities = f.at("velocities").get<bool>();
    info.features.velocity_window_s = f.at("velocity_window_s").get<double>();
    info.features.position_weight = f.at("weights").at("positions").get<float>();
    info.features.root_height_weight = f.at("weights").at("root_height").get<float>();
    info.features.velocity_weight = f.at("weights").at("velocities").get<float>();
    const json& p = header.at("index");
    auto algorithm = pose_index_algorithm_parse(p.at("algorithm").get<std::string>());
    if (!algorithm) return algorithm.error();
    info.params.algorithm = *algorithm;
    info.params.kdtree_trees = p.at("kdtree_trees").get<int>();
    info.params.kmeans_branching = p.at("kmeans_branching").get<int>();
    info.params.kmeans_iterations = p.at("kmeans_iterations").get<int>();
    info.params.checks = p.at("checks").get<int>();
    info.params.autotuned_target_precision = p.at("autotuned_target_precision").get<float>();
    info.params.autotuned_sample_fraction = p.at("autotuned_sample_fraction").get<float>();
    info.params.random_seed = p.at("random_seed").get<unsigned>();
    info.tuned = p.at("tuned").get<std::string>();
    info.flann_memory_bytes = p.at("flann_memory_bytes").get<int64_t>();
    info.row_count = header.at("rows").get<int>();
    for (const json& take : header.at("takes")) {
      info.takes.push_back({take.at("id").get<int64_t>(), take.at("name").get<std::string>(),
                            take.at("frame_rate").get<double>(), take.at("first_row").get<int>(),
                            take.at("frames").get<int>()});
    }
    for (const json& take : header.at("skipped_takes")) {
      info.source.skipped_takes.push_back({take.at("id").get<int64_t>(), take.at("name").get<std::string>(),
                                           take.at("frames").get<int>(), take.at("reason").get<std::string>()});
    }
    for (const json& clip : header.at("clips")) {
      info.source.clips.push_back(
          {clip.at(0).get<int64_t>(), clip.at(1).get<int64_t>(), clip.at(2).get<int>(), clip.at(3).get<int>()});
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
                 std::to_string(kFormatVersion) + "; rebuild it with 'motionwave index build'"};
  }
  if (header_bytes > (64u << 20)) return Error{label + ": damaged header"};
  std::string text(header_bytes, '\0');
  if (std::fread(text.data(), 1, text.size(), file) != text.size()) return Error{label + ": truncated header"};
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

void sort_neighbours(std::vector<PoseNeighbour>& neighbours) {
  std::sort(neighbours.begin(), neighbours.end(), [](const PoseNeighbour& a, const PoseNeighbour& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.row < b.row;
  });
}

}  // namespace

std::string_view pose_index_algorithm_name(PoseIndexAlgorithm algorithm) {
  switch (algorithm) {
    case PoseIndexAlgorithm::kdtree:
      return "kdtree";
    case PoseIndexAlgorithm::kmeans:
      return "kmeans";
    case PoseIndexAlgorithm::autotuned:
      return "autotuned";
    case PoseIndexAlgorithm::linear:
      return "linear";
  }
  return "?";
}

Result<PoseIndexAlgorithm> pose_index_algorithm_parse(std::string_view name) {
  for (const PoseIndexAlgorithm algorithm : {PoseIndexAlgorithm::kdtree, PoseIndexAlgorithm::kmeans,
                                             PoseIndexAlgorithm::autotuned, PoseIndexAlgorithm::linear}) {
    if (pose_index_algorithm_name(algorithm) == name) return algorithm;
  }
  return Error{"unknown index algorithm '" + std::string(name) + "' (kdtree, kmeans, autotuned or linear)"};
}

Status pose_index_params_validate(const PoseIndexParams& params) {
  if (params.kdtree_trees < 1 || params.kdtree_trees > 64) return Error{"kdtree_trees must be in 1..64"};
  if (params.kmeans_branching < 2 || params.kmeans_branching > 1024) return Error{"kmeans_branching must be 2..1024"};
  if (params.kmeans_iterations < 1) return Error{"kmeans_iterations must be at least 1"};
  if (params.checks < 1) return Error{"checks must be at least 1"};
  if (!(params.autotuned_target_precision > 0.0f && params.autotuned_target_precision <= 1.0f)) {
    return Error{"autotuned_target_precision must be in (0, 1]"};
  }
  if (!(params.autotuned_sample_fraction > 0.0f && params.autotuned_sample_fraction <= 1.0f)) {
    return Error{"autotuned_sample_fraction must be in (0, 1]"};
  }
  return {};
}

PoseIndex::PoseIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseIndex::PoseIndex(PoseIndex&&) noexcept = default;
PoseIndex& PoseIndex::operator=(PoseIndex&&) noexcept = default;
PoseIndex::~PoseIndex() = default;

const PoseIndexInfo& PoseIndex::info() const { return impl_->info; }
const PoseFeatureMatrix& PoseIndex::features() const { return impl_->features; }
const PoseNormalisation& PoseIndex::normalisation() const { return impl_->normalisation; }

Result<PoseIndex> PoseIndex::build(PoseFeatureMatrix raw_features, PoseIndexSource source,
                                   const PoseFeatureOptions& features, const PoseIndexParams& params) {
  if (auto status = pose_index_params_validate(params); !status) return status.error();
  if (!(features.position_weight > 0.0f && features.root_height_weight > 0.0f && features.velocity_weight > 0.0f)) {
    return Error{"feature group weights must be positive"};
  }
  if (raw_features.feature_count != pose_feature_count(features)) {
    return Error{"the feature matrix has " + std::to_string(raw_features.feature_count) + " columns, the options " +
                 std::to_string(pose_feature_count(features))};
  }
  const auto start = std::chrono::steady_clock::now();
  auto impl = std::make_unique<Impl>();
  impl->normalisation = pose_normalisation_fit(raw_features, features);
  pose_normalisation_apply(impl->normalisation, raw_features.values);
  impl->features = std::move(raw_features);
  PoseIndexInfo& info = impl->info;
  info.format_version = static_cast<int>(kFormatVersion);
  info.source = std::move(source);
  info.features = features;
  info.params = params;
  info.row_count = impl->features.row_count();
  info.feature_count = impl->features.feature_count;
  info.takes = impl->features.takes;
  info.built_at = utc_now();
  if (info.row_count > 0 && params.algorithm != PoseIndexAlgorithm::linear) {
    auto created = flann_create(impl->features, flann_build_params(params), flann_algorithm(params.algorithm));
    if (!created) return created.error();
    impl->flann = std::move(*created);
    try {
      flann::log_verbosity(flann::FLANN_LOG_NONE);  // FLANN would print on standard output
      flann::seed_random(params.random_seed);
      impl->flann->buildIndex();
      info.flann_memory_bytes = impl->flann->usedMemory();
      if (params.algorithm == PoseIndexAlgorithm::autotuned) {
        const flann::IndexParams tuned = impl->flann->getParameters();
        info.tuned = describe_flann_params(tuned);
        if (const auto search = tuned.find("search_params"); search != tuned.end()) {
          info.tuned += ", checks=" + std::to_string(search->second.cast<flann::SearchParams>().checks);
        }
      }
    } catch (const std::exception& e) {
      return Error{std::string("FLANN could not build the index: ") + e.what()};
    }
  }
  info.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  impl->index_clips();
  return PoseIndex(std::move(impl));
}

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

Result<std::vector<float>> PoseIndex::normalise(std::span<const float> raw_features) const {
  const size_t columns = static_cast<size_t>(impl_->info.feature_count);
  if (columns == 0 || raw_features.size() % columns != 0) {
    return Error{"features are not [frames x " + std::to_string(columns) + "]"};
  }
  std::vector<float> rows(raw_features.begin(), raw_features.end());
  pose_normalisation_apply(impl_->normalisation, rows);
  return rows;
}

std::optional<int64_t> PoseIndex::clip_at(int64_t take_id, int frame) const {
  const auto found = impl_->clips_by_take.find(take_id);
  if (found == impl_->clips_by_take.end()) return std::nullopt;
  const PoseClipSpan* best = nullptr;
  for (const PoseClipSpan& clip : found->second) {
    if (frame < clip.begin_frame || frame >= clip.end_frame) continue;
    const int length = clip.end_frame - clip.begin_frame;
    const int best_length = best ? best->end_frame - best->begin_frame : 0;
    if (!best || length < best_length || (length == best_length && clip.clip_id < best->clip_id)) best = &clip;
  }
  return best ? std::optional<int64_t>(best->clip_id) : std::nullopt;
}

Result<std::vector<PoseNeighbour>> PoseIndex::nearest_rows(std::span<const float> query, int k, int checks,
                                                           bool exact) const {
  const Impl& d = *impl_;
  const int rows = d.features.row_count();
  const int columns = d.features.feature_count;
  if (static_cast<int>(query.size()) != columns) {
    return Error{"the query has " + std::to_string(query.size()) + " features, the index " + std::to_string(columns)};
  }
  if (k <= 0 || rows == 0) return std::vector<PoseNeighbour>{};
  k = std::min(k, rows);
  std::vector<PoseNeighbour> neighbours;
  const Eigen::Map<const Eigen::RowVectorXf> q(query.data(), columns);
  if (exact || !d.flann) {
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> matrix(
        d.features.values.data(), rows, columns);
    const Eigen::VectorXf squared = (matrix.rowwise() - q).rowwise().squaredNorm();
    std::vector<int> order(rows);
    for (int r = 0; r < rows; ++r) order[r] = r;
    auto closer = [&](int a, int b) { return squared[a] != squared[b] ? squared[a] < squared[b] : a < b; };
    std::nth_element(order.begin(), order.begin() + (k - 1), order.end(), closer);
    order.resize(k);
    neighbours.reserve(k);
    for (const int r : order) neighbours.push_back({r, std::sqrt(squared[r])});
    sort_neighbours(neighbours);
    return neighbours;
  }
  std::vector<size_t> indices(k);
  std::vector<float> distances(k);
  try {
    flann::Matrix<float> queries(const_cast<float*>(query.data()), 1, columns);
    flann::Matrix<size_t> index_matrix(indices.data(), 1, k);
    flann::Matrix<float> distance_matrix(distances.data(), 1, k);
    flann::SearchParams search(checks > 0 ? checks : d.info.params.checks);
    if (d.info.params.algorithm == PoseIndexAlgorithm::autotuned && checks <= 0) {
      search.checks = flann::FLANN_CHECKS_AUTOTUNED;
    }
    search.cores = 1;
    d.flann->knnSearch(queries, index_matrix, distance_matrix, k, search);
  } catch (const std::exception& e) {
    return Error{std::string("FLANN search failed: ") + e.what()};
  }
  // Re-rank by the exact distance, from the stored rows: FLANN's own may be approximate (autotuned) and its order
  // among equals is arbitrary.
  neighbours.reserve(k);
  for (const size_t index : indices) {
    if (index >= static_cast<size_t>(rows)) continue;  // FLANN leaves unfound slots out of range
    const int r = static_cast<int>(index);
    const Eigen::Map<const Eigen::RowVectorXf> row(d.features.row(r), columns);
    neighbours.push_back({r, (row - q).norm()});
  }
  sort_neighbours(neighbours);
  neighbours.erase(std::unique(neighbours.begin(), neighbours.end(),
                               [](const PoseNeighbour& a, const PoseNeighbour& b) { return a.row == b.row; }),
                   neighbours.end());
  return neighbours;
}

Result<std::vector<PoseMatch>> PoseIndex::query(std::span<const float> query, const PoseQueryOptions& options) const {
  const Impl& d = *impl_;
  if (options.k <= 0) return Error{"k must be at least 1"};
  if (!(options.suppression_window_s >= 0.0)) return Error{"the suppression window must be >= 0 seconds"};
  const int rows = d.features.row_count();
  const int columns = d.features.feature_count;
  if (static_cast<int>(query.size()) != columns) {
    return Error{"the query has " + std::to_string(query.size()) + " features, the index " + std::to_string(columns)};
  }
  std::vector<PoseMatch> matches;
  if (rows == 0) return matches;
  const Eigen::Map<const Eigen::RowVectorXf> q(query.data(), columns);
  auto window_frames = [&](const PoseTakeRows& take) {
    return static_cast<int>(std::ceil(options.suppression_window_s * take.frame_rate));
  };
  auto take_of_row = [&](int row) -> const PoseTakeRows& {
    const auto found = std::upper_bound(d.features.takes.begin(), d.features.takes.end(), row,
                                        [](int r, const PoseTakeRows& take) { return r < take.first_row; });
    return *(found - 1);
  };

  // Candidates come in pools of growing size until k distinct moments are found or every row has been seen: the
  // nearest rows are mostly the query's own moment (neighbouring frames), so a pool must be much larger than k.
  int pool = std::min(rows, std::max(64, 16 * options.k));
  while (true) {
    const bool scan_all = options.exact || pool * 4 >= rows;
    auto found = nearest_rows(query, pool,
                              std::max(options.checks > 0 ? options.checks : d.info.params.checks, 4 * pool), scan_all);
    if (!found) return found.error();
    std::vector<PoseNeighbour> candidates = std::move(*found);
    // Rows nearer than the pool's farthest are (nearly) all in it; beyond that FLANN has not looked, so a moment
    // found there by the widening below may hide a nearer one: it waits for a larger pool.
    const float covered = candidates.empty() ? 0.0f : candidates.back().distance;
    if (!scan_all) {
      // FLANN finds each moment but not always its best frame, nor every moment just outside a better one's
      // window: every frame within a window of a candidate is measured exactly too. (An exact pool is a prefix of
      // the rows sorted by distance, which suppression over it needs; it is used as it is.)
      std::vector<std::pair<int, int>> spans;  // rows [first, last] to measure
      for (const PoseNeighbour& candidate : candidates) {
        const PoseTakeRows& take = take_of_row(candidate.row);
        if (options.exclude_take_id && take.take_id == *options.exclude_take_id) continue;
        const int reach = std::max(1, window_frames(take));
        spans.push_back({std::max(take.first_row, candidate.row - reach),
                         std::min(take.first_row + take.frame_count - 1, candidate.row + reach)});
      }
      std::sort(spans.begin(), spans.end());
      candidates.clear();
      int measured_to = -1;
      for (const auto& [first, last] : spans) {
        for (int r = std::max(first, measured_to + 1); r <= last; ++r) {
          candidates.push_back({r, (Eigen::Map<const Eigen::RowVectorXf>(d.features.row(r), columns) - q).norm()});
        }
        measured_to = std::max(measured_to, last);
      }
      sort_neighbours(candidates);
    }
    matches.clear();
    for (const PoseNeighbour& candidate : candidates) {
      const PoseTakeRows& take = take_of_row(candidate.row);
      if (options.exclude_take_id && take.take_id == *options.exclude_take_id) continue;
      const int frame = candidate.row - take.first_row;
      const int window = window_frames(take);
      const std::optional<int64_t> clip =
          options.grouping == PoseGrouping::clip ? clip_at(take.take_id, frame) : std::nullopt;
      bool same_moment = false;
      for (const PoseMatch& kept : matches) {
        if (kept.take_id != take.take_id) continue;
        same_moment = options.grouping == PoseGrouping::take ||
                      (options.grouping == PoseGrouping::clip && clip && kept.clip_id == clip) ||
                      std::abs(kept.frame - frame) < window;
        if (same_moment) break;
      }
      if (same_moment) continue;
      if (!scan_all && candidate.distance > covered) break;
      matches.push_back({take.take_id, options.grouping == PoseGrouping::clip ? clip : clip_at(take.take_id, frame),
                         frame, frame / take.frame_rate, candidate.distance, candidate.row});
      if (static_cast<int>(matches.size()) == options.k) break;
    }
    if (static_cast<int>(matches.size()) == options.k || pool >= rows) break;
    pool = std::min(rows, pool * 4);
  }
  return matches;
}

}  // namespace mw

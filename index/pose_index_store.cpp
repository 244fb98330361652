#include "index/pose_index_store.h"

#include <algorithm>
#include <set>
#include <tuple>

namespace mw {
namespace {

std::string absolute_library_path(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::weakly_canonical(std::filesystem::absolute(path, error), error);
  if (error) absolute = std::filesystem::absolute(path, error);
  return absolute.string();
}

// Why an index built as `info` says does not answer for `library`; empty when it does.
std::string mismatch(const PoseIndexInfo& info, const PoseLibraryView& library) {
  const std::string path = absolute_library_path(library.library_path);
  if (info.source.library_path != path) return "built for the library " + info.source.library_path;
  if (info.source.library_generation != library.generation) {
    return "built for generation " + std::to_string(info.source.library_generation) + "; the library is at " +
           std::to_string(library.generation);
  }
  std::set<std::pair<int64_t, int>> indexed;
  for (const PoseTakeRows& take : info.takes) indexed.insert({take.take_id, take.frame_count});
  for (const PoseSkippedTake& take : info.source.skipped_takes) indexed.insert({take.take_id, take.frame_count});
  std::set<std::pair<int64_t, int>> present;
  for (const PoseLibraryTake& take : library.takes) present.insert({take.take_id, take.frame_count});
  if (indexed != present) return "built from other takes than the library holds";
  using ClipKey = std::tuple<int64_t, int64_t, int, int>;
  std::set<ClipKey> clips_then, clips_now;
  for (const PoseClipSpan& c : info.source.clips) clips_then.insert({c.clip_id, c.take_id, c.begin_frame, c.end_frame});
  for (const PoseClipSpan& c : library.clips) clips_now.insert({c.clip_id, c.take_id, c.begin_frame, c.end_frame});
  if (clips_then != clips_now) return "built from other clips than the library holds";
  return {};
}

}  // namespace

std::filesystem::path pose_index_path_for(const std::filesystem::path& library_path) {
  return std::filesystem::path(library_path.string() + ".poseindex");
}

std::string_view pose_index_state_name(PoseIndexState state) {
  switch (state) {
    case PoseIndexState::Missing:
      return "missing";
    case PoseIndexState::Current:
      return "current";
    case PoseIndexState::Stale:
      return "stale";
    case PoseIndexState::Unreadable:
      return "unreadable";
  }
  return "?";
}

PoseIndexStatus pose_index_status(const PoseLibraryView& library) {
  PoseIndexStatus status;
  status.path = pose_index_path_for(library.library_path);
  std::error_code error;
  if (!std::filesystem::exists(status.path, error)) {
    status.state = PoseIndexState::Missing;
    status.reason = "there is no pose index yet";
    return status;
  }
  // A FIFO or device planted at the index's path would block or never end a read: it is unreadable.
  if (!std::filesystem::is_regular_file(status.path, error)) {
    status.state = PoseIndexState::Unreadable;
    status.reason = status.path.string() + ": not a regular file";
    return status;
  }
  status.size_bytes = std::filesystem::file_size(status.path, error);
  auto info = pose_index_read_info(status.path);
  if (!info) {
    status.state = PoseIndexState::Unreadable;
    status.reason = info.error().message;
    return status;
  }
  status.reason = mismatch(*info, library);
  status.state = status.reason.empty() ? PoseIndexState::Current : PoseIndexState::Stale;
  status.info = std::move(*info);
  return status;
}

Result<PoseIndex> pose_index_build(const PoseLibraryView& library, const PoseIndexBuildOptions& options) {
  if (!library.load_motion) return Error{"no way to load the library's motions"};
  PoseFeatureMatrix matrix;
  matrix.feature_count = pose_feature_count(options.features);
  PoseIndexSource source;
  source.library_path = absolute_library_path(library.library_path);
  source.library_generation = library.generation;
  source.clips = library.clips;
  for (size_t t = 0; t < library.takes.size(); ++t) {
    const PoseLibraryTake& take = library.takes[t];
    if (options.progress) options.progress(t, library.takes.size(), take.name);
    auto skip = [&](const std::string& reason) {
      source.skipped_takes.push_back({take.take_id, take.name, take.frame_count, reason});
    };
    auto parsed = library.load_motion(take.take_id);
    if (!parsed) {
      skip("cannot load its motion: " + parsed.error().message);
      continue;
    }
    if (parsed->motion.frame_count != take.frame_count) {
      skip("its motion has " + std::to_string(parsed->motion.frame_count) + " frames, the catalogue says " +
           std::to_string(take.frame_count));
      continue;
    }
    auto features = pose_features_compute(parsed->skeleton, parsed->motion, options.features);
    if (!features) {
      skip(features.error().message);
      continue;
    }
    if (auto status = pose_feature_matrix_append(matrix, take.take_id, take.name, parsed->motion.frame_rate, *features);
        !status) {
      return status.error();
    }
  }
  if (options.progress) options.progress(library.takes.size(), library.takes.size(), "");
  return PoseIndex::build(std::move(matrix), std::move(source), options.features, options.params);
}

Result<PoseIndex> pose_index_open(const PoseLibraryView& library, const PoseIndexOpenOptions& options) {
  const PoseIndexStatus status = pose_index_status(library);
  if (status.state == PoseIndexState::Current) {
    auto index = PoseIndex::load(status.path);
    // Another process may have replaced the file since its header was read: check what was loaded.
    if (index && mismatch(index->info(), library).empty()) return index;
  }
  std::string why;
  switch (status.state) {
    case PoseIndexState::Missing:
      why = "there is no pose index for " + library.library_path.string() + " yet";
      break;
    case PoseIndexState::Stale:
      why = "the pose index is stale (" + status.reason + ")";
      break;
    case PoseIndexState::Unreadable:
      why = "the pose index cannot be read (" + status.reason + ")";
      break;
    case PoseIndexState::Current:
      why = "the pose index changed while it was read";
      break;
  }
  if (!options.rebuild) return Error{why + "; it must be rebuilt before it can answer"};
  if (options.notice) options.notice(why + "; building it");
  PoseIndexBuildOptions build = options.build;
  // A rebuild keeps the parameters the index was last built with ('motionwave index build --algorithm kmeans').
  if (status.info) {
    build.features = status.info->features;
    build.params = status.info->params;
  }
  auto index = pose_index_build(library, build);
  if (!index) return index.error();
  // An index that cannot be saved (a read-only folder) still answers this query: it was built just now.
  if (auto saved = index->save(status.path); !saved && options.notice) {
    options.notice("could not save the pose index: " + saved.error().message);
  }
  return index;
}

}  // namespace mw

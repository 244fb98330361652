// What a pose or phrase query (`query pose`, `query clip`) compares the library with: frames of a take the pose
// index holds, or of a motion file outside the library, as normalised pose features (index/pose_index.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "index/pose_index.h"
#include "motion/frame_range.h"
#include "motion/result.h"

namespace mw::workflow {

// A take of the pose index (take_id), or a motion file (BVH, AMC) that is not imported.
struct QuerySubject {
  std::optional<int64_t> take_id;
  std::filesystem::path file;
};

// Normalised pose features of every frame of a subject, [frame_count x feature_count].
struct QueryFeatures {
  std::vector<float> features;
  int feature_count = 0;
  int frame_count = 0;
  double frame_rate = 0.0;  // frames per second
  std::string name;         // "take 3" or the file's path, for messages
};

// The subject's features. A file's are computed over the whole file (so that the velocities at a range's ends are
// those an indexed take would have), with the index's feature set and normalisation. Fails for a take the index
// does not hold, saying why it was left out of the index, or for a file that cannot be read.
Result<QueryFeatures> load_query_features(const PoseIndex& index, const QuerySubject& subject);

// One frame's row; fails naming the subject's frames when `frame` is not one of them.
Result<std::vector<float>> query_pose_at(const QueryFeatures& subject, int frame);

// Frames `range` of the subject (half-open), which must lie within it and hold at least `min_frames` frames.
Result<QueryFeatures> cut_query_phrase(const QueryFeatures& subject, const FrameRange& range, int min_frames);

}  // namespace mw::workflow

// Internal to index/ (not installed): the state behind a PoseIndex and the FLANN glue shared by the files that
// implement it (pose_index.cpp: build and query; pose_index_file.cpp: the file; pose_index_flann.cpp: FLANN's
// parameters). FLANN's headers are included here and in those files only (docs/pose-index.md).
#pragma once

#include <flann/flann.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "index/pose_index.h"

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

namespace impl {

inline constexpr char kMagic[8] = {'M', 'W', 'P', 'O', 'S', 'E', 'I', 'X'};
inline constexpr uint32_t kFormatVersion = 1;
inline constexpr uint32_t kEndianMarker = 0x01020304u;
inline constexpr size_t kPrefixBytes = sizeof kMagic + 4 + 4 + 8;
inline constexpr size_t kAlignment = 16;

inline size_t aligned(size_t bytes) { return (bytes + kAlignment - 1) / kAlignment * kAlignment; }

// pose_index_flann.cpp
flann::flann_algorithm_t flann_algorithm(PoseIndexAlgorithm algorithm);
flann::IndexParams flann_build_params(const PoseIndexParams& params);
std::string describe_flann_params(const flann::IndexParams& params);
// Makes FLANN's index over the matrix (not yet built or loaded). FLANN reports errors by throwing: every call
// into it goes through try blocks.
Result<std::unique_ptr<FlannIndex>> flann_create(const PoseFeatureMatrix& features, const flann::IndexParams& params,
                                                 flann::flann_algorithm_t algorithm);

}  // namespace impl
}  // namespace mw

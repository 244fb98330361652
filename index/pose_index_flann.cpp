// FLANN's algorithms and parameters as the pose index uses them (index/impl/pose_index_impl.h).
#include <cstdio>
#include <string>

#include "index/impl/pose_index_impl.h"

namespace mw::impl {

flann::flann_algorithm_t flann_algorithm(PoseIndexAlgorithm algorithm) {
  switch (algorithm) {
    case PoseIndexAlgorithm::Kdtree:
      return flann::FLANN_INDEX_KDTREE;
    case PoseIndexAlgorithm::Kmeans:
      return flann::FLANN_INDEX_KMEANS;
    case PoseIndexAlgorithm::Autotuned:
      return flann::FLANN_INDEX_AUTOTUNED;
    case PoseIndexAlgorithm::Linear:
      return flann::FLANN_INDEX_LINEAR;
  }
  return flann::FLANN_INDEX_LINEAR;
}

flann::IndexParams flann_build_params(const PoseIndexParams& params) {
  switch (params.algorithm) {
    case PoseIndexAlgorithm::Kdtree:
      return flann::KDTreeIndexParams(params.kdtree_trees);
    case PoseIndexAlgorithm::Kmeans:
      return flann::KMeansIndexParams(params.kmeans_branching, params.kmeans_iterations, flann::FLANN_CENTERS_KMEANSPP);
    case PoseIndexAlgorithm::Autotuned:
      return flann::AutotunedIndexParams(params.autotuned_target_precision, 0.01f, 0.0f,
                                         params.autotuned_sample_fraction);
    case PoseIndexAlgorithm::Linear:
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

}  // namespace mw::impl

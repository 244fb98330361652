#include "index/pose_feature_matrix.h"

#include <cmath>

namespace mw {

const PoseTakeRows* PoseFeatureMatrix::find_take(int64_t take_id) const {
  for (const PoseTakeRows& take : takes) {
    if (take.take_id == take_id) return &take;
  }
  return nullptr;
}

int PoseFeatureMatrix::row_of(int64_t take_id, int frame) const {
  const PoseTakeRows* take = find_take(take_id);
  if (!take || frame < 0 || frame >= take->frame_count) return -1;
  return take->first_row + frame;
}

Status pose_feature_matrix_append(PoseFeatureMatrix& matrix, int64_t take_id, std::string name, double frame_rate,
                                  std::span<const float> features) {
  if (matrix.feature_count <= 0) return Error{"the feature matrix has no columns"};
  if (features.size() % matrix.feature_count != 0) {
    return Error{"take " + std::to_string(take_id) + ": features are not [frames x " +
                 std::to_string(matrix.feature_count) + "]"};
  }
  if (matrix.find_take(take_id)) return Error{"take " + std::to_string(take_id) + " is already in the matrix"};
  const int frames = static_cast<int>(features.size() / matrix.feature_count);
  PoseTakeRows rows{take_id, std::move(name), frame_rate, matrix.row_count(), frames};
  matrix.values.insert(matrix.values.end(), features.begin(), features.end());
  matrix.row_take_ids.insert(matrix.row_take_ids.end(), frames, take_id);
  for (int f = 0; f < frames; ++f) matrix.row_frames.push_back(f);
  matrix.takes.push_back(std::move(rows));
  return {};
}

PoseNormalisation pose_normalisation_fit(const PoseFeatureMatrix& matrix, const PoseFeatureOptions& options) {
  const int columns = matrix.feature_count;
  const size_t rows = static_cast<size_t>(matrix.row_count());
  // Sums in double: a million rows of floats lose digits otherwise.
  std::vector<double> sums(columns, 0.0);
  std::vector<double> squares(columns, 0.0);
  for (size_t r = 0; r < rows; ++r) {
    const float* row = matrix.values.data() + r * columns;
    for (int c = 0; c < columns; ++c) sums[c] += row[c];
  }
  PoseNormalisation normalisation;
  normalisation.offsets.resize(columns, 0.0f);
  normalisation.scales.resize(columns, 1.0f);
  if (rows == 0) return normalisation;
  for (int c = 0; c < columns; ++c) normalisation.offsets[c] = static_cast<float>(sums[c] / rows);
  for (size_t r = 0; r < rows; ++r) {
    const float* row = matrix.values.data() + r * columns;
    for (int c = 0; c < columns; ++c) {
      const double d = row[c] - static_cast<double>(normalisation.offsets[c]);
      squares[c] += d * d;
    }
  }
  const std::vector<PoseFeatureGroup> groups = pose_feature_groups(options);
  for (const PoseFeatureGroup group :
       {PoseFeatureGroup::Positions, PoseFeatureGroup::RootHeight, PoseFeatureGroup::Velocities}) {
    double variance = 0.0;
    int count = 0;
    for (int c = 0; c < columns && c < static_cast<int>(groups.size()); ++c) {
      if (groups[c] != group) continue;
      variance += squares[c] / rows;
      ++count;
    }
    if (count == 0) continue;
    double spread = std::sqrt(variance / count);
    // A group that never varies (one still frame) keeps unit scale rather than dividing by zero.
    if (!(spread > 1e-9)) spread = 1.0;
    const float weight = pose_feature_group_weight(group, options);
    const float scale = static_cast<float>(spread / (weight > 0.0f ? weight : 1.0f));
    for (int c = 0; c < columns && c < static_cast<int>(groups.size()); ++c) {
      if (groups[c] == group) normalisation.scales[c] = scale;
    }
  }
  return normalisation;
}

void pose_normalisation_apply(const PoseNormalisation& normalisation, std::span<float> rows) {
  const size_t columns = normalisation.offsets.size();
  if (columns == 0) return;
  std::vector<float> inverse(columns);
  for (size_t c = 0; c < columns; ++c) inverse[c] = 1.0f / normalisation.scales[c];
  for (size_t i = 0; i < rows.size(); ++i) {
    const size_t c = i % columns;
    rows[i] = (rows[i] - normalisation.offsets[c]) * inverse[c];
  }
}

}  // namespace mw

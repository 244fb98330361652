#include "motion/units.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "motion/kinematics.h"
#include "motion/text_scan.h"

namespace mw {
namespace {

constexpr std::array<LengthUnit, 5> kUnits = {LengthUnit::Metre, LengthUnit::Centimetre, LengthUnit::Millimetre,
                                              LengthUnit::Inch, LengthUnit::Cmu};
constexpr std::array<std::string_view, 5> kNames = {"m", "cm", "mm", "inch", "cmu"};
constexpr double kTypicalHeightM = 1.75;

}  // namespace

Result<LengthUnit> parse_length_unit(std::string_view text) {
  for (size_t i = 0; i < kUnits.size(); ++i) {
    if (text == kNames[i]) return kUnits[i];
  }
  if (text == "in") return LengthUnit::Inch;
  return unknown_name_error("length unit", text, kNames);
}

std::string_view length_unit_name(LengthUnit unit) { return kNames[static_cast<int>(unit)]; }

double metres_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Metre:
      return 1.0;
    case LengthUnit::Centimetre:
      return 0.01;
    case LengthUnit::Millimetre:
      return 0.001;
    case LengthUnit::Inch:
      return 0.0254;
    case LengthUnit::Cmu:
      return 0.0254 / 0.45;
  }
  return 1.0;
}

UnitGuess infer_length_unit(double height_in_source_units) {
  UnitGuess best;
  double best_score = INFINITY;
  for (LengthUnit unit : kUnits) {
    const double height_m = height_in_source_units * metres_per_unit(unit);
    const bool plausible = height_m >= kMinHumanHeightM && height_m <= kMaxHumanHeightM;
    // Prefer a plausible unit, then the one nearest a typical height on a log scale.
    const double score = std::abs(std::log(std::max(height_m, 1e-9) / kTypicalHeightM)) + (plausible ? 0.0 : 100.0);
    if (score < best_score) {
      best_score = score;
      best = UnitGuess{unit, height_m, plausible};
    }
  }
  return best;
}

// A high percentile over sampled frames of the vertical extent of the joints
// (rest offsets alone mislead on rigs whose rest pose is not standing, such as iClone's).
double estimate_standing_height(const Skeleton& skeleton, const Motion& motion) {
  if (motion.frame_count == 0) return skeleton.rest_height();
  const int samples = std::min(motion.frame_count, 31);
  std::vector<float> positions(static_cast<size_t>(skeleton.joint_count()) * 3);
  std::vector<float> rotations(static_cast<size_t>(skeleton.joint_count()) * 4);
  std::vector<double> extents;
  for (int s = 0; s < samples; ++s) {
    const int frame =
        samples == 1 ? 0 : static_cast<int>(static_cast<long>(s) * (motion.frame_count - 1) / (samples - 1));
    frame_global_pose(skeleton, motion, frame, positions.data(), rotations.data());
    float lo = positions[1];
    float hi = positions[1];
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      float y = positions[3 * j + 1];
      if (skeleton.joints[j].end_site) {
        const Eigen::Map<const Eigen::Quaternionf> rotation(&rotations[4 * j]);
        y = std::max(y, y + (rotation * *skeleton.joints[j].end_site).y());
        lo = std::min(lo, positions[3 * j + 1] + (rotation * *skeleton.joints[j].end_site).y());
      }
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    extents.push_back(hi - lo);
  }
  // The 80th percentile: most frames of a dance are upright, but knees bend and arms rise.
  const size_t rank = extents.size() * 4 / 5;
  std::nth_element(extents.begin(), extents.begin() + rank, extents.end());
  return extents[rank];
}

void scale_to_metres(Skeleton& skeleton, Motion& motion, double metres_per_source_unit) {
  const float factor = static_cast<float>(metres_per_source_unit);
  for (Joint& joint : skeleton.joints) {
    joint.offset *= factor;
    if (joint.end_site) *joint.end_site *= factor;
  }
  skeleton.unit_scale = metres_per_source_unit;
  for (float& value : motion.root_positions) value *= factor;
  for (float& value : motion.joint_translations) value *= factor;
}

}  // namespace mw

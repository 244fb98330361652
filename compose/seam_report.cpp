#include "compose/seam_report.h"

#include <cstdio>

namespace mw {

std::vector<SeamField> seam_report_fields(const SeamQuality& seam) {
  return {{"velocity_jump_m_s", seam.velocity_jump_m_s},
          {"source_velocity_jump_p95_m_s", seam.source_velocity_jump_m_s},
          {"velocity_jump_ratio", seam.velocity_jump_ratio},
          {"foot_sliding_m", seam.foot_sliding_m},
          {"source_foot_sliding_m", seam.source_foot_sliding_m},
          {"root_spin_rad", seam.root_spin_rad},
          {"joint_acceleration_peak_rad_s2", seam.joint_acceleration_peak_rad_s2},
          {"source_joint_acceleration_p95_rad_s2", seam.source_joint_acceleration_rad_s2}};
}

namespace {

std::string over(std::string_view field, double value, double limit) {
  char text[128];
  std::snprintf(text, sizeof text, " %.3g over %.3g", value, limit);
  return std::string(field) + text;
}

}  // namespace

std::vector<std::string> seam_target_misses(const SeamQuality& seam, const SeamTargets& targets) {
  std::vector<std::string> misses;
  if (seam.velocity_jump_ratio > targets.max_velocity_jump_ratio) {
    misses.push_back(over("velocity_jump_ratio", seam.velocity_jump_ratio, targets.max_velocity_jump_ratio));
  }
  const double sliding_limit = seam.source_foot_sliding_m + targets.foot_sliding_margin_m;
  if (seam.foot_sliding_m > sliding_limit) misses.push_back(over("foot_sliding_m", seam.foot_sliding_m, sliding_limit));
  if (seam.root_spin_rad >= targets.max_root_spin_rad) {
    misses.push_back(over("root_spin_rad", seam.root_spin_rad, targets.max_root_spin_rad));
  }
  return misses;
}

}  // namespace mw

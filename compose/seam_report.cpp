#include "compose/seam_report.h"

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

}  // namespace mw

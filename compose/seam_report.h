// The seam report's fields, named once: what `motionwave compose --report --json` prints per join and what
// bench/compose_bench tabulates, in that order.
#pragma once

#include <string_view>
#include <vector>

#include "compose/seam_quality.h"

namespace mw {

struct SeamField {
  std::string_view name;  // "velocity_jump_m_s", ...: the JSON key
  double value = 0.0;
};

// Velocity jump, the sources' p95 and their ratio; foot sliding and the sources'; root spin; joint-angle
// acceleration peak and the sources' p95.
std::vector<SeamField> seam_report_fields(const SeamQuality& seam);

}  // namespace mw

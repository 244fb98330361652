// The seam report's fields, named once: what `motionwave compose --report --json` prints per join and what
// bench/compose_bench tabulates, in that order.
#pragma once

#include <string>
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

// The seam targets docs/composition.md measures the defaults against (its seam table; tests/compose's SeamTargets):
// what a join is flagged against in `compose --report` and in the viewer's timeline.
struct SeamTargets {
  double max_velocity_jump_ratio = 1.5;  // the seams' jump at most this times the sources' p95
  double foot_sliding_margin_m = 0.05;   // the transition's foot sliding at most the sources' plus this
  double max_root_spin_rad = 0.01;       // the root's heading must not spin across the transition
};

// The targets `seam` misses, each as "FIELD VALUE over LIMIT" (e.g. "velocity_jump_ratio 2.31 over 1.5"); empty
// when it meets them all.
std::vector<std::string> seam_target_misses(const SeamQuality& seam, const SeamTargets& targets = {});

}  // namespace mw

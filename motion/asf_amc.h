// Acclaim ASF (skeleton) and AMC (motion) reading, as CMU and HDM05 write them.
#pragma once

#include <string_view>

#include "motion/parsed_motion.h"
#include "motion/result.h"

namespace mw {

// Converts to the motion model: one joint per ASF bone (plus the root) placed at the bone's start, its offset
// the parent bone's direction x length, the bone's own end an end site on leaf bones. Every joint frame at rest
// is world-aligned (identity rotations give the ASF rest pose), so the local rotation relative to the parent is
// local = C * M * C^-1, with C the bone's `axis` rotation (global) and M the AMC rotation from its `dof` values;
// both are sequences about fixed axes, first listed applied first (`rx ry rz` gives Rz * Ry * Rx). This equals
// Acclaim's bone frame W = W_parent * C_parent^-1 * C * M, taken as W * C^-1. The root: rotation = O * M from its
// `order` values (O the `orientation` preset), position = `position` + (TX, TY, TZ).
// Lengths: one file unit is 0.0254 / `units length` metres (1/0.45 inch for CMU, whose ASF says 0.45), or
// options.unit. unit_source is "ASF units" or "given", with a note appended when the rest height is outside
// kMinHumanHeightM..kMaxHumanHeightM. Frame rate: a `# Sampling rate: N` comment, else 120 fps.
Result<ParsedMotion> read_asf_amc(std::string_view asf_text, std::string_view asf_name, std::string_view amc_text,
                                  std::string_view amc_name, const ReadOptions& options = {});

}  // namespace mw

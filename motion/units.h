// Length units of capture files, converted to metres once at import.
#pragma once

#include <optional>
#include <string_view>

#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

// cmu: the CMU database's length unit, 1/0.45 inch (its ASF files say `length 0.45`).
enum class LengthUnit : unsigned char { Metre, Centimetre, Millimetre, Inch, Cmu };

Result<LengthUnit> parse_length_unit(std::string_view text);  // "m", "cm", "mm", "inch", "cmu"
std::string_view length_unit_name(LengthUnit unit);
double metres_per_unit(LengthUnit unit);

// A standing human is 1.4 to 2.1 m tall: the range a unit is chosen in.
inline constexpr double kMinHumanHeightM = 1.4;
inline constexpr double kMaxHumanHeightM = 2.1;
// Evidence that a unit is wrong: a height outside 0.9-2.8 m. Units differ by factors of 2.54 (inch, cm) or 10, so a
// wrong one moves a dancer's height out of this range, while raised arms, a crouching or elderly style, or a child
// move the estimate a little below 1.4 m and are no such evidence (14 of 24 held-out files warned with 1.4 m).
inline constexpr double kMinPlausibleHeightM = 0.9;
inline constexpr double kMaxPlausibleHeightM = 2.8;
// Whether a height in metres is evidence of a wrong length unit.
inline bool height_doubts_unit(double height_m) {
  return !(height_m >= kMinPlausibleHeightM && height_m <= kMaxPlausibleHeightM);
}

struct UnitGuess {
  LengthUnit unit = LengthUnit::Metre;
  double height_m = 0.0;   // the rest height in metres under that unit
  bool plausible = false;  // whether that height is a standing human's
};

// The unit under which a skeleton `height_in_source_units` tall is a standing human (the one closest to 1.75 m
// when several fit; the closest on a log scale when none does, with plausible = false).
UnitGuess infer_length_unit(double height_in_source_units);

// The standing height in the skeleton's length units: the vertical extent of the joints and end sites in the
// upright frames of the motion (rest offsets alone mislead on rigs whose rest pose is not standing, as iClone's).
double estimate_standing_height(const Skeleton& skeleton, const Motion& motion);

// Multiplies every length of the skeleton and motion by `metres_per_source_unit` and records the factor.
void scale_to_metres(Skeleton& skeleton, Motion& motion, double metres_per_source_unit);

}  // namespace mw

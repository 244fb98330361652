// A rendered staff (laban/svg_render.h) as a PNG picture, drawn by librsvg's rsvg-convert on a white background:
// what `motionwave laban render --out staff.png` writes.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw::workflow {

// The largest picture PNG output makes: cairo's image surfaces stop at 32,767 px a side, and rsvg-convert holds the
// whole picture in memory at 4 bytes a pixel (128 million pixels: 512 MiB).
inline constexpr int kMaxPngSidePx = 32767;
inline constexpr double kMaxPngPixels = 128e6;

// Why a picture of this size cannot be made as PNG ("the staff would be a 90412 x 1066 px picture; ..."), or nullopt.
std::optional<std::string> png_size_problem(double width_px, double height_px);

// The PNG bytes of `svg`. Fails, saying which package provides it, when rsvg-convert is not installed, and when it
// cannot convert the SVG (with the first line it wrote to standard error; nothing of it reaches the user's
// terminal). The temporary files it uses are removed whatever happens.
Result<std::string> convert_svg_to_png(std::string_view svg);

}  // namespace mw::workflow

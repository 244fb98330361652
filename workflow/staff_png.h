// A rendered staff (laban/svg_render.h) as a PNG picture, drawn by librsvg's rsvg-convert on a white background:
// what `motionwave laban render --out staff.png` writes.
#pragma once

#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw::workflow {

// The PNG bytes of `svg`. Fails, saying which package provides it, when rsvg-convert is not installed, and when it
// cannot convert the SVG. The temporary files it uses are removed whatever happens.
Result<std::string> convert_svg_to_png(std::string_view svg);

}  // namespace mw::workflow

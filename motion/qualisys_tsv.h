// Qualisys Track Manager's TSV export of 3-D trajectories: header lines of a key and its values (NO_OF_FRAMES,
// NO_OF_MARKERS, FREQUENCY, MARKER_NAMES, ...), an optional line of column names (Frame, Time, "L_IAS X", ...),
// then one line of tab-separated numbers per frame, in millimetres with Z up. Read into a MarkerCapture
// (motion/marker_capture.h): metres, +Y up. The rules are in docs/formats.md, "Qualisys TSV".
#pragma once

#include <string_view>

#include "motion/marker_capture.h"
#include "motion/result.h"

namespace mw {

// Reads QTM's 3-D TSV export. A sample is Missing where any of its three values is empty or NaN, or where all three
// are exactly 0 (as older QTM versions write a gap). DATA_INCLUDED 2D (or 6D) is refused: only 3-D markers are
// read. LF or CRLF line endings; CR alone is refused. Errors name the file, line and column:
// "walk.tsv:12:17: expected a number for L_FCC Y of frame 3, found 'abc'".
Result<MarkerCapture> read_qualisys_tsv(std::string_view text, std::string_view file_name);

}  // namespace mw

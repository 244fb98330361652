// C3D, the binary format optical capture systems (Vicon, Qualisys, Optotrak, Motion Analysis) export: a 512-byte
// header, a parameter section of groups and parameters, then one block per frame of 3-D points and analog samples.
// Read into a MarkerCapture (motion/marker_capture.h): metres, +Y up. The rules are in docs/formats.md, "C3D".
#pragma once

#include <cstdint>
#include <string_view>

#include "motion/marker_capture.h"
#include "motion/result.h"

namespace mw {

// The most markers a marker file (a C3D's POINT:USED, a Qualisys TSV's NO_OF_MARKERS) may have.
inline constexpr int kMaxMarkerCount = 10000;

// Reads a C3D file of processor type 84 (Intel: little-endian IEEE floats), 85 (DEC: little-endian integers, VAX
// F-floats) or 86 (MIPS: big-endian IEEE), with integer or float point data. `file_name` is used in error
// messages, which name the byte offset: "walk.c3d: offset 1: expected the C3D key 0x50, found 0x00". A sample is
// Missing where its residual word is negative, or where its three coordinates are exactly 0 and its residual word
// is 0 (no residual, no camera), as some exporters write a gap. residuals_m is -1 where a sample is Missing.
// Analog data is counted into analog_channel_count and skipped.
Result<MarkerCapture> read_c3d(std::string_view bytes, std::string_view file_name);

// A DEC (VAX F) float from its four bytes in file order: the two 16-bit words swapped give an IEEE float four
// times the value (the VAX exponent's bias is 128 to IEEE's 127, and its hidden bit is 0.5 to IEEE's 1).
float dec_float(const unsigned char bytes[4]);

}  // namespace mw

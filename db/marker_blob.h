// The marker blob: a marker take's tracks as the library file stores them (docs/library-file.md, "Marker blob").
//
// Little-endian, a 40-byte header then the arrays of mw::MarkerCapture in their in-memory order:
//   0  char[4] magic "MWMK"          20 u32 flags: bit 0 set when residuals follow the positions
//   4  u32 format version (1)        24 f64 frame rate (frames per second)
//   8  u32 header size (40)          32 u32 CRC-32 (IEEE) of the whole blob, this field read as 0
//   12 u32 frame count F             36 u32 reserved, 0
//   16 u32 marker count M
//   40 f32[F*M*3] positions (metres, +Y up), then f32[F*M] residuals (metres) when flagged, then u8[F*M] samples
//      (0 missing, 1 measured, 2 filled).
// Decoding checks every size against the header, the CRC against the payload and every sample's value, so a
// truncated, padded or altered blob is an error and never read out of bounds.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "motion/marker_capture.h"
#include "motion/result.h"

namespace mw {

inline constexpr uint32_t kMarkerBlobVersion = 1;
inline constexpr size_t kMarkerBlobHeaderSize = 40;
inline constexpr int kMaxBlobMarkers = 65535;  // keeps every size computation far from overflow

// The tracks of a capture, without its names, events or other metadata (those are columns of marker_track).
struct MarkerTracks {
  int frame_count = 0;
  int marker_count = 0;
  double frame_rate = 0.0;
  std::vector<float> positions;       // [F x M x 3]
  std::vector<float> residuals_m;     // [F x M], or empty
  std::vector<MarkerSample> samples;  // [F x M]
};

// Fails when the capture's arrays do not have the sizes its counts imply, a sample is not one of the three
// values, or the frame rate is not positive and finite.
Result<std::string> encode_marker_blob(const MarkerCapture& capture);

// Fails, naming the problem, on a wrong magic, an unknown version, inconsistent sizes, a CRC mismatch or a sample
// value that is none of the three.
Result<MarkerTracks> decode_marker_blob(std::string_view blob);

// The blob's size for these counts: 40 + F M (12 + 4 with residuals + 1).
uint64_t marker_blob_size(uint64_t frames, uint64_t markers, bool residuals);

}  // namespace mw

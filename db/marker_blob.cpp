#include "db/marker_blob.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "db/impl/little_endian.h"
#include "db/motion_blob.h"

namespace mw {
namespace {

using namespace impl;  // little-endian access (db/impl/little_endian.h)

constexpr char kMagic[4] = {'M', 'W', 'M', 'K'};
constexpr uint32_t kResidualsFlag = 1;

// The blob's CRC: every byte, with the CRC field (bytes 32..35) read as zero, so the header is covered too.
uint32_t blob_crc(std::string_view blob) {
  constexpr char kZero[4] = {0, 0, 0, 0};
  uint32_t crc = crc32(blob.substr(0, 32));
  crc = crc32_update(crc, std::string_view(kZero, 4));
  return crc32_update(crc, blob.substr(36));
}

bool valid_sample(unsigned char value) { return value <= static_cast<unsigned char>(MarkerSample::Filled); }

Status check_capture_sizes(const MarkerCapture& capture) {
  if (!(std::isfinite(capture.frame_rate) && capture.frame_rate > 0)) {
    return Error{"markers: frame rate " + std::to_string(capture.frame_rate) + " is not positive"};
  }
  if (capture.frame_count < 0 || capture.marker_count() > kMaxBlobMarkers) {
    return Error{"markers: frame count " + std::to_string(capture.frame_count) + " or marker count " +
                 std::to_string(capture.marker_count()) + " is out of range"};
  }
  const size_t samples = static_cast<size_t>(capture.frame_count) * capture.marker_names.size();
  if (capture.positions.size() != 3 * samples || capture.samples.size() != samples ||
      (!capture.residuals_m.empty() && capture.residuals_m.size() != samples)) {
    return Error{"markers: array sizes do not match " + std::to_string(capture.frame_count) + " frames x " +
                 std::to_string(capture.marker_count()) + " markers"};
  }
  for (const MarkerSample sample : capture.samples) {
    if (!valid_sample(static_cast<unsigned char>(sample))) return Error{"markers: a sample is not 0, 1 or 2"};
  }
  return {};
}

}  // namespace

uint64_t marker_blob_size(uint64_t frames, uint64_t markers, bool residuals) {
  return kMarkerBlobHeaderSize + frames * markers * (12 + (residuals ? 4 : 0) + 1);
}

Result<std::string> encode_marker_blob(const MarkerCapture& capture) {
  MW_TRY(check_capture_sizes(capture));
  const bool residuals = !capture.residuals_m.empty();
  std::string blob;
  blob.reserve(marker_blob_size(capture.frame_count, capture.marker_names.size(), residuals));
  blob.append(kMagic, 4);
  put_u32(blob, kMarkerBlobVersion);
  put_u32(blob, static_cast<uint32_t>(kMarkerBlobHeaderSize));
  put_u32(blob, static_cast<uint32_t>(capture.frame_count));
  put_u32(blob, static_cast<uint32_t>(capture.marker_names.size()));
  put_u32(blob, residuals ? kResidualsFlag : 0);
  put_u64(blob, std::bit_cast<uint64_t>(capture.frame_rate));
  put_u32(blob, 0);  // CRC, filled in below
  put_u32(blob, 0);  // reserved
  put_array(blob, capture.positions);
  if (residuals) put_array(blob, capture.residuals_m);
  for (const MarkerSample sample : capture.samples) blob += static_cast<char>(sample);
  const uint32_t crc = blob_crc(blob);
  for (int i = 0; i < 4; ++i) blob[32 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
  return blob;
}

namespace {

// The header's fields, checked against each other and against the blob's size, before anything is allocated.
Result<MarkerTracks> read_header(std::string_view blob, bool& residuals) {
  if (blob.size() < kMarkerBlobHeaderSize) {
    return Error{"marker blob: " + std::to_string(blob.size()) + " bytes, shorter than its " +
                 std::to_string(kMarkerBlobHeaderSize) + "-byte header"};
  }
  if (std::memcmp(blob.data(), kMagic, 4) != 0) return Error{"marker blob: wrong magic (not \"MWMK\")"};
  const char* p = blob.data();
  if (const uint32_t version = get_u32(p + 4); version != kMarkerBlobVersion) {
    return Error{"marker blob: format version " + std::to_string(version) +
                 " is not supported (this build reads version " + std::to_string(kMarkerBlobVersion) + ")"};
  }
  if (get_u32(p + 8) != kMarkerBlobHeaderSize) return Error{"marker blob: header size is not 40"};
  const uint32_t frames = get_u32(p + 12);
  const uint32_t markers = get_u32(p + 16);
  const uint32_t flags = get_u32(p + 20);
  if (frames > static_cast<uint32_t>(std::numeric_limits<int>::max()) ||
      markers > static_cast<uint32_t>(kMaxBlobMarkers)) {
    return Error{"marker blob: frame count " + std::to_string(frames) + " or marker count " + std::to_string(markers) +
                 " is out of range"};
  }
  if ((flags & ~kResidualsFlag) != 0 || get_u32(p + 36) != 0) {
    return Error{"marker blob: unknown flags or a reserved header field that is not zero"};
  }
  residuals = (flags & kResidualsFlag) != 0;
  MarkerTracks tracks;
  tracks.frame_count = static_cast<int>(frames);
  tracks.marker_count = static_cast<int>(markers);
  tracks.frame_rate = std::bit_cast<double>(get_u64(p + 24));
  if (!(std::isfinite(tracks.frame_rate) && tracks.frame_rate > 0)) {
    return Error{"marker blob: frame rate is not a positive number"};
  }
  if (const uint64_t expected = marker_blob_size(frames, markers, residuals); blob.size() != expected) {
    return Error{"marker blob: " + std::to_string(blob.size()) + " bytes, expected " + std::to_string(expected) +
                 " for " + std::to_string(frames) + " frames x " + std::to_string(markers) + " markers"};
  }
  return tracks;
}

}  // namespace

Result<MarkerTracks> decode_marker_blob(std::string_view blob) {
  bool residuals = false;
  MW_ASSIGN_OR_RETURN(MarkerTracks tracks, read_header(blob, residuals));
  if (blob_crc(blob) != get_u32(blob.data() + 32)) return Error{"marker blob: CRC mismatch (the blob was altered)"};
  const size_t samples = static_cast<size_t>(tracks.frame_count) * static_cast<size_t>(tracks.marker_count);
  const char* p = blob.data() + kMarkerBlobHeaderSize;
  get_array(p, 3 * samples, tracks.positions);
  p += 12 * samples;
  if (residuals) {
    get_array(p, samples, tracks.residuals_m);
    p += 4 * samples;
  }
  tracks.samples.resize(samples);
  for (size_t i = 0; i < samples; ++i) {
    const unsigned char value = static_cast<unsigned char>(p[i]);
    if (!valid_sample(value)) {
      return Error{"marker blob: sample " + std::to_string(i) + " is " + std::to_string(value) + ", not 0, 1 or 2"};
    }
    tracks.samples[i] = static_cast<MarkerSample>(value);
  }
  return tracks;
}

}  // namespace mw

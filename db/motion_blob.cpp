#include "db/motion_blob.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "db/impl/little_endian.h"

namespace mw {
namespace {

using namespace impl;  // little-endian access (db/impl/little_endian.h)

constexpr char kMagic[4] = {'M', 'W', 'M', 'O'};

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

// Bytes after the header for these counts; the bounds on the counts keep this far below 2^63.
uint64_t payload_size(uint64_t frames, uint64_t joints, uint64_t translated) {
  return 4 * translated + 4 * frames * (3 + 4 * joints + 3 * translated);
}

Status check_translated(const std::vector<int>& translated, int joint_count) {
  int previous = -1;
  for (int joint : translated) {
    if (joint <= previous || joint >= joint_count) {
      return Error{"translated joint " + std::to_string(joint) + " is out of order or not below the joint count " +
                   std::to_string(joint_count)};
    }
    previous = joint;
  }
  return {};
}

}  // namespace

uint32_t crc32_update(uint32_t crc, std::string_view bytes) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (char byte : bytes) c = table[(c ^ static_cast<unsigned char>(byte)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

uint32_t crc32(std::string_view bytes) { return crc32_update(0, bytes); }

namespace {

// The blob's CRC: every byte, with the CRC field (bytes 32..35) read as zero, so the header is covered too.
uint32_t blob_crc(std::string_view blob) {
  constexpr char kZero[4] = {0, 0, 0, 0};
  uint32_t crc = crc32(blob.substr(0, 32));
  crc = crc32_update(crc, std::string_view(kZero, 4));
  return crc32_update(crc, blob.substr(36));
}

}  // namespace

Result<std::string> encode_motion(const Motion& motion) {
  if (!(std::isfinite(motion.frame_rate) && motion.frame_rate > 0)) {
    return Error{"motion: frame rate " + std::to_string(motion.frame_rate) + " is not positive"};
  }
  if (motion.frame_count < 0 || motion.joint_count < 0 || motion.joint_count > kMaxBlobJoints) {
    return Error{"motion: frame count " + std::to_string(motion.frame_count) + " or joint count " +
                 std::to_string(motion.joint_count) + " is out of range"};
  }
  if (auto status = check_translated(motion.translated_joints, motion.joint_count); !status) {
    return Error{"motion: " + status.error().message};
  }
  const size_t frames = static_cast<size_t>(motion.frame_count);
  const size_t joints = static_cast<size_t>(motion.joint_count);
  const size_t translated = motion.translated_joints.size();
  if (motion.root_positions.size() != frames * 3 || motion.local_rotations.size() != frames * joints * 4 ||
      motion.joint_translations.size() != frames * translated * 3) {
    return Error{"motion: array sizes do not match " + std::to_string(frames) + " frames x " + std::to_string(joints) +
                 " joints"};
  }

  std::string blob;
  blob.reserve(kMotionBlobHeaderSize + payload_size(frames, joints, translated));
  blob.append(kMagic, 4);
  put_u32(blob, kMotionBlobVersion);
  put_u32(blob, static_cast<uint32_t>(kMotionBlobHeaderSize));
  put_u32(blob, static_cast<uint32_t>(frames));
  put_u32(blob, static_cast<uint32_t>(joints));
  put_u32(blob, static_cast<uint32_t>(translated));
  put_u64(blob, std::bit_cast<uint64_t>(motion.frame_rate));
  put_u32(blob, 0);  // CRC, filled in below
  put_u32(blob, 0);  // reserved
  put_array(blob, motion.translated_joints);
  put_array(blob, motion.root_positions);
  put_array(blob, motion.local_rotations);
  put_array(blob, motion.joint_translations);

  const uint32_t crc = blob_crc(blob);
  for (int i = 0; i < 4; ++i) blob[32 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
  return blob;
}

Result<MotionBlobHeader> read_motion_blob_header(std::string_view blob) {
  if (blob.size() < kMotionBlobHeaderSize) {
    return Error{"motion blob: " + std::to_string(blob.size()) + " bytes, shorter than its " +
                 std::to_string(kMotionBlobHeaderSize) + "-byte header"};
  }
  if (std::memcmp(blob.data(), kMagic, 4) != 0) return Error{"motion blob: wrong magic (not \"MWMO\")"};
  MotionBlobHeader header;
  const char* p = blob.data();
  header.format_version = get_u32(p + 4);
  if (header.format_version != kMotionBlobVersion) {
    return Error{"motion blob: format version " + std::to_string(header.format_version) +
                 " is not supported (this build reads version " + std::to_string(kMotionBlobVersion) + ")"};
  }
  const uint32_t header_size = get_u32(p + 8);
  if (header_size != kMotionBlobHeaderSize) {
    return Error{"motion blob: header size " + std::to_string(header_size) + ", expected " +
                 std::to_string(kMotionBlobHeaderSize)};
  }
  header.frame_count = get_u32(p + 12);
  header.joint_count = get_u32(p + 16);
  header.translated_count = get_u32(p + 20);
  header.frame_rate = std::bit_cast<double>(get_u64(p + 24));
  header.crc32 = get_u32(p + 32);
  if (get_u32(p + 36) != 0) return Error{"motion blob: reserved header field is not zero"};
  if (header.frame_count > static_cast<uint32_t>(std::numeric_limits<int>::max())) {
    return Error{"motion blob: frame count " + std::to_string(header.frame_count) + " is out of range"};
  }
  if (header.joint_count > static_cast<uint32_t>(kMaxBlobJoints) || header.translated_count > header.joint_count) {
    return Error{"motion blob: joint count " + std::to_string(header.joint_count) + " or translated count " +
                 std::to_string(header.translated_count) + " is out of range"};
  }
  if (!(std::isfinite(header.frame_rate) && header.frame_rate > 0)) {
    return Error{"motion blob: frame rate is not a positive number"};
  }
  const uint64_t expected =
      kMotionBlobHeaderSize + payload_size(header.frame_count, header.joint_count, header.translated_count);
  if (blob.size() != expected) {
    return Error{"motion blob: " + std::to_string(blob.size()) + " bytes, expected " + std::to_string(expected) +
                 " for " + std::to_string(header.frame_count) + " frames x " + std::to_string(header.joint_count) +
                 " joints"};
  }
  return header;
}

Result<Motion> decode_motion(std::string_view blob) {
  auto header = read_motion_blob_header(blob);
  if (!header) return header.error();
  if (blob_crc(blob) != header->crc32) return Error{"motion blob: CRC mismatch (the blob was altered)"};

  Motion motion;
  motion.frame_rate = header->frame_rate;
  motion.frame_count = static_cast<int>(header->frame_count);
  motion.joint_count = static_cast<int>(header->joint_count);
  const size_t frames = header->frame_count;
  const size_t joints = header->joint_count;
  const size_t translated = header->translated_count;
  const char* p = blob.data() + kMotionBlobHeaderSize;
  get_array(p, translated, motion.translated_joints);
  p += 4 * translated;
  if (auto status = check_translated(motion.translated_joints, motion.joint_count); !status) {
    return Error{"motion blob: " + status.error().message};
  }
  get_array(p, frames * 3, motion.root_positions);
  p += 4 * frames * 3;
  get_array(p, frames * joints * 4, motion.local_rotations);
  p += 4 * frames * joints * 4;
  get_array(p, frames * translated * 3, motion.joint_translations);
  return motion;
}

}  // namespace mw

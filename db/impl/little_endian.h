// Internal to db/: byte-wise little-endian access for the library's blobs (motion_blob.cpp, marker_blob.cpp):
// correct on any host and never an unaligned load.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace mw::impl {

inline void put_u32(std::string& out, uint32_t value) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((value >> (8 * i)) & 0xFF);
}
inline void put_u64(std::string& out, uint64_t value) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((value >> (8 * i)) & 0xFF);
}
inline uint32_t get_u32(const char* p) {
  uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return value;
}
inline uint64_t get_u64(const char* p) {
  uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= static_cast<uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return value;
}

// 4-byte values (float, int32) stored bit for bit.
template <class T>
void put_array(std::string& out, const std::vector<T>& values) {
  static_assert(sizeof(T) == 4);
  if constexpr (std::endian::native == std::endian::little) {
    out.append(reinterpret_cast<const char*>(values.data()), values.size() * 4);
  } else {
    for (T value : values) put_u32(out, std::bit_cast<uint32_t>(value));
  }
}

template <class T>
void get_array(const char* p, size_t count, std::vector<T>& values) {
  static_assert(sizeof(T) == 4);
  values.resize(count);
  if constexpr (std::endian::native == std::endian::little) {
    if (count) std::memcpy(values.data(), p, count * 4);
  } else {
    for (size_t i = 0; i < count; ++i) values[i] = std::bit_cast<T>(get_u32(p + 4 * i));
  }
}

}  // namespace mw::impl

// Test helpers for C3D files: a writer of small synthetic files (Intel, any parameters) and a rewriter of an Intel
// file into the DEC or MIPS byte order. Both walk the format on their own, apart from motion/c3d.cpp.
#pragma once

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace mw::testing {

inline std::string le16(int value) {
  const auto v = static_cast<uint16_t>(value);
  return {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)};
}

inline std::string le32f(float value) {
  const uint32_t bits = std::bit_cast<uint32_t>(value);
  std::string out(4, '\0');
  for (int k = 0; k < 4; ++k) out[k] = static_cast<char>(bits >> (8 * k));
  return out;
}

struct C3dParam {
  std::string group;
  std::string name;
  int type = 2;  // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::string data;
};

inline C3dParam int_param(std::string group, std::string name, std::vector<int> values, bool scalar = true) {
  C3dParam p{std::move(group), std::move(name), 2, {}, {}};
  if (!scalar || values.size() != 1) p.dims = {static_cast<int>(values.size())};
  for (int v : values) p.data += le16(v);
  return p;
}

inline C3dParam float_param(std::string group, std::string name, std::vector<float> values) {
  C3dParam p{std::move(group), std::move(name), 4, {}, {}};
  if (values.size() != 1) p.dims = {static_cast<int>(values.size())};
  for (float v : values) p.data += le32f(v);
  return p;
}

// Strings of `width` bytes each, padded with spaces: dimensions [width, n], or [width] for `single`.
inline C3dParam text_param(std::string group, std::string name, std::vector<std::string> items, int width,
                           bool single = false) {
  C3dParam p{std::move(group), std::move(name), -1, {width}, {}};
  if (!single) p.dims.push_back(static_cast<int>(items.size()));
  for (const std::string& item : items) p.data += (item + std::string(width, ' ')).substr(0, width);
  return p;
}

struct SyntheticC3d {
  int points = 1;
  int first_frame = 1;
  int last_frame = 1;
  float scale = -1.0f;  // negative: float data
  float rate = 100.0f;
  int analog_values_per_frame = 0;   // header word 3
  int analog_samples_per_frame = 0;  // header word 10
  std::vector<C3dParam> params;
  bool data_start_parameter = true;  // add POINT:DATA_START
  std::string data;                  // the frames as stored
};

// The parameter section: every group's record, then every parameter's, the last linking to nothing.
inline std::string c3d_parameter_records(const std::vector<C3dParam>& params) {
  std::vector<std::string> groups;
  for (const C3dParam& p : params) {
    bool known = false;
    for (const std::string& g : groups) known = known || g == p.group;
    if (!known) groups.push_back(p.group);
  }
  std::vector<std::string> records;
  for (size_t g = 0; g < groups.size(); ++g) {
    std::string r{static_cast<char>(groups[g].size()), static_cast<char>(-static_cast<int>(g + 1))};
    records.push_back(r + groups[g] + le16(3) + std::string(1, '\0'));
  }
  for (const C3dParam& p : params) {
    int id = 0;
    for (size_t g = 0; g < groups.size(); ++g) id = groups[g] == p.group ? static_cast<int>(g + 1) : id;
    std::string body{static_cast<char>(p.type), static_cast<char>(p.dims.size())};
    for (int d : p.dims) body += static_cast<char>(d);
    body += p.data + std::string(1, '\0');
    records.push_back(std::string{static_cast<char>(p.name.size()), static_cast<char>(id)} + p.name +
                      le16(static_cast<int>(body.size()) + 2) + body);
  }
  std::string out;
  for (size_t k = 0; k < records.size(); ++k) {
    std::string record = records[k];
    if (k + 1 == records.size()) {  // the last record links to nothing
      const size_t link = static_cast<size_t>(static_cast<unsigned char>(record[0])) + 2;
      record.replace(link, 2, le16(0));
    }
    out += record;
  }
  return out;
}

inline std::string build_c3d(SyntheticC3d c3d) {
  if (c3d.data_start_parameter) c3d.params.push_back(int_param("POINT", "DATA_START", {0}));
  std::string records = c3d_parameter_records(c3d.params);
  const size_t blocks = (4 + records.size() + 511) / 512;
  const int data_start = 2 + static_cast<int>(blocks);
  if (c3d.data_start_parameter) {
    c3d.params.back() = int_param("POINT", "DATA_START", {data_start});
    records = c3d_parameter_records(c3d.params);
  }
  std::string header(512, '\0');
  header[0] = 2;
  header[1] = 0x50;
  const std::pair<int, int> words[] = {{2, c3d.points},      {3, c3d.analog_values_per_frame},
                                       {4, c3d.first_frame}, {5, c3d.last_frame},
                                       {9, data_start},      {10, c3d.analog_samples_per_frame}};
  for (const auto& [word, value] : words) header.replace(2 * (word - 1), 2, le16(value));
  header.replace(12, 4, le32f(c3d.scale));
  header.replace(20, 4, le32f(c3d.rate));
  std::string parameters = std::string{1, 0x50, static_cast<char>(blocks), 84} + records;
  parameters.resize(512 * blocks, '\0');
  std::string out = header + parameters;
  out.resize(512 * static_cast<size_t>(data_start - 1), '\0');
  return out + c3d.data;
}

// One float in the byte order of `processor`: 84 little-endian IEEE, 85 DEC (VAX F: four times the value's IEEE
// bits, the two 16-bit words swapped), 86 big-endian IEEE.
inline void put_float(std::string& bytes, size_t at, float value, int processor) {
  uint32_t bits = std::bit_cast<uint32_t>(processor == 85 ? value * 4.0f : value);
  unsigned char b[4];
  if (processor == 86) {
    for (int k = 0; k < 4; ++k) b[k] = static_cast<unsigned char>(bits >> (24 - 8 * k));
  } else if (processor == 85) {
    const uint32_t high = bits >> 16, low = bits & 0xffff;
    b[0] = high & 0xff, b[1] = high >> 8, b[2] = low & 0xff, b[3] = static_cast<unsigned char>(low >> 8);
  } else {
    for (int k = 0; k < 4; ++k) b[k] = static_cast<unsigned char>(bits >> (8 * k));
  }
  std::memcpy(&bytes[at], b, 4);
}

// An Intel C3D with float data (analog too) rewritten for processor 85 (DEC) or 86 (MIPS): the header's words, every
// parameter's link, int16 and float data, and every 4-byte word of the data section.
inline std::string convert_c3d(std::string bytes, int processor) {
  auto u16 = [&](size_t at) {
    return static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 8;
  };
  auto int16 = [&](size_t at) {
    if (processor == 86) std::swap(bytes[at], bytes[at + 1]);
  };
  auto real = [&](size_t at) {
    float v;
    std::memcpy(&v, &bytes[at], 4);
    put_float(bytes, at, v, processor);
  };
  const size_t data_start = (u16(16) - 1) * 512;
  for (size_t at = 2; at < 512; at += 2) {
    if (at == 12 || at == 20) {
      real(at);
      at += 2;
    } else {
      int16(at);
    }
  }
  const size_t start = (static_cast<unsigned char>(bytes[0]) - 1) * 512;
  bytes[start + 3] = static_cast<char>(processor);
  for (size_t at = start + 4;;) {
    const int name_length = std::abs(static_cast<signed char>(bytes[at]));
    const int id = static_cast<signed char>(bytes[at + 1]);
    if (name_length == 0) break;
    const size_t link_at = at + 2 + static_cast<size_t>(name_length);
    const int link = static_cast<int16_t>(u16(link_at));
    int16(link_at);
    if (id > 0) {
      const int type = static_cast<signed char>(bytes[link_at + 2]);
      const size_t dims = static_cast<unsigned char>(bytes[link_at + 3]);
      size_t count = 1;
      for (size_t d = 0; d < dims; ++d) count *= static_cast<unsigned char>(bytes[link_at + 4 + d]);
      const size_t data = link_at + 4 + dims;
      for (size_t k = 0; k < count; ++k) {
        if (type == 2) int16(data + 2 * k);
        if (type == 4) real(data + 4 * k);
      }
    }
    if (link == 0) break;
    at = link_at + static_cast<size_t>(link);
  }
  for (size_t at = data_start; at + 4 <= bytes.size(); at += 4) real(at);
  return bytes;
}

}  // namespace mw::testing

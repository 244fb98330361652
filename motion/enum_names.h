// One table of names per enum, read both ways: the enum's name in files and on the command line, the value a name
// stands for (with an error listing the accepted names), and the list of names for a command's choices. Each
// enum keeps its table beside its parse_/_name functions, e.g.
//   constexpr EnumName<TransitionBlend> kBlends[] = {{TransitionBlend::Linear, "linear"}, ...};
//   Result<TransitionBlend> parse_blend(std::string_view name) { return parse_enum_name(kBlends, name, "blend"); }
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

// The table's name for `value` (its first row's name, for a value the table lacks).
template <class E, size_t N>
constexpr std::string_view enum_name(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& row : table) {
    if (row.value == value) return row.name;
  }
  return table[0].name;
}

// "add, front or back"
template <class E, size_t N>
std::string enum_name_list(const EnumName<E> (&table)[N]) {
  std::string out;
  for (size_t k = 0; k < N; ++k) {
    if (k > 0) out += k + 1 == N ? " or " : ", ";
    out += table[k].name;
  }
  return out;
}

template <class E, size_t N>
std::vector<std::string> enum_names(const EnumName<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const EnumName<E>& row : table) out.emplace_back(row.name);
  return out;
}

// The value `name` stands for, or Invalid: "unknown WHAT 'name' (expected add, front or back)".
template <class E, size_t N>
Result<E> parse_enum_name(const EnumName<E> (&table)[N], std::string_view name, std::string_view what) {
  for (const EnumName<E>& row : table) {
    if (row.name == name) return row.value;
  }
  const std::string shown(name.substr(0, 40));
  return Error{"unknown " + std::string(what) + " '" + shown + "' (expected " + enum_name_list(table) + ")",
               ErrorKind::Invalid};
}

}  // namespace mw

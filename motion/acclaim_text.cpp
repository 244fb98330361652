// The Acclaim reader's line tokeniser and token helpers (motion/impl/acclaim.h).
#include <fast_float/fast_float.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

#include "motion/impl/acclaim.h"
#include "motion/text_scan.h"

namespace mw::impl {

bool LineReader::next(Line& line) {
  if (!cursor_.next(line.text)) return false;
  line.number = cursor_.line_number();
  if (!line.text.empty() && line.text.back() == '\r') line.text.remove_suffix(1);  // CRLF, as CMU and HDM05 write
  line.comment = {};
  line.tokens.clear();
  size_t i = 0;
  const std::string_view s = line.text;
  while (i < s.size()) {
    if (s[i] == '#') {
      line.comment = s.substr(i + 1);
      break;
    }
    if (is_separator(s[i])) {
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < s.size() && !is_separator(s[i]) && s[i] != '#') ++i;
    line.tokens.push_back({s.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return true;
}

bool istarts_with(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && iequals(text.substr(0, prefix.size()), prefix);
}

std::string in_quotes(std::string_view text) {
  constexpr size_t kMaxShown = 40;
  std::string out = "'";
  out += text.substr(0, kMaxShown);
  if (text.size() > kMaxShown) out += "...";
  out += '\'';
  return out;
}

// A whole token as a finite number. fast_float rather than streams: an AMC file holds ~10^5 numbers.
bool parse_number(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = fast_float::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && first != last && std::isfinite(value);
}

bool parse_int(std::string_view token, long& value) {
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, value);
  return ec == std::errc() && ptr == last && !token.empty();
}

bool all_digits(std::string_view token) {
  return !token.empty() && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A text file must not hold NUL bytes; report the first one where an editor would show it.
std::optional<Error> check_text(std::string_view text, std::string_view file, std::string_view kind) {
  if (text.empty()) {
    return parse_error(file, 1, 1, "empty file; expected " + std::string(kind));
  }
  const size_t nul = text.find('\0');
  if (nul == std::string_view::npos) return std::nullopt;
  const TextPosition at = text_position(text, nul);
  return parse_error(file, at.line, at.column, "binary data (a NUL byte); expected " + std::string(kind) + " as text");
}

std::optional<Dof> parse_dof(std::string_view token) {
  static constexpr std::array<std::string_view, 7> kNames = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (iequals(token, kNames[i])) return Dof(i);
  }
  return std::nullopt;
}

std::string dof_list(const std::vector<Dof>& dofs) {
  static constexpr std::array<std::string_view, 7> kNames = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
  std::string out;
  for (const Dof dof : dofs) {
    if (!out.empty()) out += ' ';
    out += kNames[static_cast<int>(dof)];
  }
  return out;
}

}  // namespace mw::impl

#include "motion/text_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mw {
namespace {

char ascii_lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ascii_lower);
  return ext;
}

std::string trim(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t\r\n\v\f");
  if (first == std::string_view::npos) return std::string();
  const size_t last = text.find_last_not_of(" \t\r\n\v\f");
  return std::string(text.substr(first, last - first + 1));
}

Error unknown_name_error(std::string_view what, std::string_view given, std::span<const std::string_view> accepted) {
  std::string message = "unknown " + std::string(what) + " '" + std::string(given) + "': expected ";
  for (size_t i = 0; i < accepted.size(); ++i) {
    if (i > 0) message += i + 1 == accepted.size() ? " or " : ", ";
    message += accepted[i];
  }
  return Error{std::move(message)};
}

std::string to_lower_ascii(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), ascii_lower);
  return out;
}

std::string join_text(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

std::string format_fixed(double value, int digits) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

TextPosition text_position(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  TextPosition position;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      line_start = i + 1;
    }
  }
  position.column = static_cast<int>(offset - line_start) + 1;
  return position;
}

bool fits_float(double value) { return std::abs(value) <= double(std::numeric_limits<float>::max()); }

std::string outside_float_range(double value) {
  char text[96];
  std::snprintf(text, sizeof text, "%.6g is outside the range of a 32-bit float (+-%.2g)", value,
                double(std::numeric_limits<float>::max()));
  return text;
}

std::optional<size_t> json_too_deep_at(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character, a quote included
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

Status check_json_depth(std::string_view text, std::string_view file_name, int max_depth) {
  const std::optional<size_t> at = json_too_deep_at(text, max_depth);
  if (!at) return {};
  const TextPosition position = text_position(text, *at);
  return parse_error(file_name, position.line, position.column,
                     "JSON nested deeper than " + std::to_string(max_depth) + " levels of arrays and objects");
}

Status check_line_endings(std::string_view text, std::string_view file_name) {
  if (text.find('\r') == std::string_view::npos || text.find('\n') != std::string_view::npos) return {};
  Error error = parse_error(file_name, 1, 0,
                            "the lines end in CR only (classic Mac OS line endings); convert them to LF or CRLF");
  error.kind = ErrorKind::Invalid;
  return error;
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line_start_ = pos_;
  line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  ++number_;
  return true;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return ascii_lower(x) == ascii_lower(y); });
}

}  // namespace mw

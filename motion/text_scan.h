// Small text helpers shared by every reader of the library: one definition each.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

// The path's extension in ASCII lower case, with its dot: "walk.BVH" -> ".bvh"; "" when it has none.
std::string lower_extension(const std::filesystem::path& path);

// `text` without leading and trailing white space (std::isspace in the C locale).
std::string trim(std::string_view text);

// Equal when compared case-insensitively for ASCII.
bool iequals(std::string_view a, std::string_view b);

// The error of a parse_X given a name it does not know, listing the names it accepts:
// "unknown length unit 'furlong': expected m, cm, mm, inch or cmu".
Error unknown_name_error(std::string_view what, std::string_view given, std::span<const std::string_view> accepted);

// `text` in ASCII lower case ("DANCE" -> "dance"); other bytes unchanged.
std::string to_lower_ascii(std::string_view text);

// The items with `separator` between them: {"a", "b"}, ", " -> "a, b".
std::string join_text(const std::vector<std::string>& items, std::string_view separator);

// `value` with `digits` digits after the point ("%.*f", C locale): 1.23456, 2 -> "1.23".
std::string format_fixed(double value, int digits);

// Where a byte of a text is, as an editor shows it: line and column, both 1-based; the column counts bytes.
struct TextPosition {
  int line = 1;
  int column = 1;
};
// The position of byte `offset` (the end of the text when past it), counting the '\n's before it.
TextPosition text_position(std::string_view text, size_t offset);

// Whether a number read as a double can be kept in a motion's 32-bit floats: finite, and at most the largest
// float in magnitude (1e39 is a finite double but an infinite float; a rotation of 1e300 degrees would turn NaN).
bool fits_float(double value);
// What a reader says of a value that does not: "1e+39 is outside the range of a 32-bit float (+-3.4e+38)".
std::string outside_float_range(double value);

// How deep JSON may nest (arrays and objects) in any file the library reads: nlohmann's parser does not recurse,
// but dumping, copying or comparing a value does, and 100,000 levels overflow the stack.
inline constexpr int kMaxJsonDepth = 64;
// The byte offset of the first '[' or '{' outside strings that opens level max_depth + 1, or nullopt. A cheap scan
// before parsing: the tree of a file nested too deep is never built.
std::optional<size_t> json_too_deep_at(std::string_view text, int max_depth = kMaxJsonDepth);
// "file:line:column: JSON nested deeper than 64 levels ..." for such a text, else success.
Status check_json_depth(std::string_view text, std::string_view file_name, int max_depth = kMaxJsonDepth);

// "file:1: the lines end in CR only ..." for a text with a '\r' and no '\n' (classic Mac OS line endings), which
// every reader would take for one line: a name read to the end of its line would be the rest of the file.
Status check_line_endings(std::string_view text, std::string_view file_name);

// The lines of a text one at a time, each without its '\n'. A '\r' before the '\n' stays on the line: readers that
// accept CRLF strip it or take it for white space. A final '\n' starts no empty line.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}

  // The next line into `line`; false at the end of the text.
  bool next(std::string_view& line);
  // 1-based number of the line next() returned last; 0 before the first.
  int line_number() const { return number_; }
  // The byte offset of that line in the text.
  size_t line_offset() const { return line_start_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_start_ = 0;
  int number_ = 0;
};

}  // namespace mw

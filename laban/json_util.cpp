#include "laban/impl/json_util.h"

#include "motion/text_scan.h"
#include "motion/utf8.h"

namespace mw::impl {

namespace {

constexpr int kDescribedLevels = 2;

// JSON text of a flat value; a string cut inside a character shows U+FFFD there instead of throwing.
std::string flat_text(const nlohmann::ordered_json& value) {
  return value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

// Appends `value` to `out`, nested values below `levels` as "[...]" / "{...}", until `out` is over `max_chars`.
void describe_into(const nlohmann::ordered_json& value, int levels, size_t max_chars, std::string& out) {
  if (out.size() > max_chars) return;
  if (!value.is_structured()) {
    // A scalar's text is flat; a long string is cut by the caller.
    out += flat_text(
        value.is_string() ? nlohmann::ordered_json(value.get_ref<const std::string&>().substr(0, max_chars)) : value);
    return;
  }
  const bool array = value.is_array();
  if (value.empty()) {
    out += array ? "[]" : "{}";
    return;
  }
  if (levels <= 0) {
    out += array ? "[...]" : "{...}";
    return;
  }
  out += array ? '[' : '{';
  bool first = true;
  for (auto it = value.begin(); it != value.end() && out.size() <= max_chars; ++it) {
    if (!first) out += ", ";
    first = false;
    if (!array) out += flat_text(nlohmann::ordered_json(it.key().substr(0, max_chars))) + ": ";
    describe_into(*it, levels - 1, max_chars, out);
  }
  out += array ? ']' : '}';
}

}  // namespace

std::string describe_json(const nlohmann::ordered_json& value, size_t max_chars) {
  std::string out;
  describe_into(value, kDescribedLevels, max_chars, out);
  if (out.size() > max_chars) {
    out.resize(utf8_character_start(out, max_chars > 3 ? max_chars - 3 : 0));
    out += "...";
  }
  return out;
}

Result<nlohmann::ordered_json> parse_json(std::string_view text, std::string_view file_name) {
  if (Status shallow = check_json_depth(text, file_name); !shallow) return shallow.error();
  try {
    return nlohmann::ordered_json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    const size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, column] = text_position(text, offset);
    std::string what = e.what();
    // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
    const auto colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    return parse_error(file_name, line, column, what);
  } catch (const nlohmann::json::exception& e) {
    // A number past what a double holds (1e309) is out_of_range, which carries no position.
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    return parse_error(file_name, 0, 0, what);
  }
}

}  // namespace mw::impl

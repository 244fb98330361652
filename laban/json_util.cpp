#include "laban/impl/json_util.h"

#include "motion/text_scan.h"

namespace mw::impl {

Result<nlohmann::ordered_json> parse_json(std::string_view text, std::string_view file_name) {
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

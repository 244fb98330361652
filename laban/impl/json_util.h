// Helpers shared by the JSON score formats (internal to laban/).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw::impl {

// Parses JSON keeping object key order; a syntax error becomes "file:line:column: message". A text nested deeper
// than kMaxJsonDepth (motion/text_scan.h) is refused before any of it is parsed.
Result<nlohmann::ordered_json> parse_json(std::string_view text, std::string_view file_name);

// A value of an input file as an error message may quote it: JSON text of at most about `max_chars` characters,
// arrays and objects shown two levels deep ("[\"Left\", [1, [...]]]"), never the whole of an untrusted value.
std::string describe_json(const nlohmann::ordered_json& value, size_t max_chars = 60);

}  // namespace mw::impl

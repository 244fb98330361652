// Helpers shared by the JSON score formats (internal to laban/).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw::impl {

// Parses JSON keeping object key order; a syntax error becomes "file:line:column: message".
Result<nlohmann::ordered_json> parse_json(std::string_view text, std::string_view file_name);

}  // namespace mw::impl

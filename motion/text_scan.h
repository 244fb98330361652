// Small text helpers shared by every reader of the library: one definition each.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mw {

// The path's extension in ASCII lower case, with its dot: "walk.BVH" -> ".bvh"; "" when it has none.
std::string lower_extension(const std::filesystem::path& path);

// `text` without leading and trailing white space (std::isspace in the C locale).
std::string trim(std::string_view text);

// Equal when compared case-insensitively for ASCII.
bool iequals(std::string_view a, std::string_view b);

}  // namespace mw

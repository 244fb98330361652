// UTF-8 checks for text read from files, before it reaches JSON (which refuses invalid UTF-8) or the library.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace mw {

// The offset of the first byte that does not begin a valid UTF-8 sequence (a stray continuation byte, a truncated
// sequence, an overlong form, a surrogate or a value past U+10FFFF), or nullopt when all of `text` is UTF-8.
std::optional<size_t> first_invalid_utf8(std::string_view text);

// The largest cut <= `cut` that does not fall inside a UTF-8 character of `text` (for shortening text to quote).
size_t utf8_character_start(std::string_view text, size_t cut);

// Latin-1 (ISO 8859-1) bytes as UTF-8: every byte is the code point of its value.
std::string latin1_to_utf8(std::string_view text);

}  // namespace mw

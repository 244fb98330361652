// SHA-256 of byte strings (OpenSSL EVP), as the library file records for every original.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw {

// 64 lowercase hexadecimal digits. Fails only if OpenSSL cannot run the digest (out of memory, a FIPS provider
// that refuses SHA-256).
Result<std::string> sha256_hex(std::string_view bytes);

// Bytes as lowercase hexadecimal, two digits a byte: how digests are written everywhere (manifests, the library).
std::string lowercase_hex(const unsigned char* bytes, size_t size);

// Whether `text` looks like sha256_hex output: 64 characters from [0-9a-f].
bool is_sha256_hex(std::string_view text);

}  // namespace mw

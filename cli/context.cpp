#include "cli/context.h"

#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

namespace mw::cli {

std::optional<Library> Context::open_library(OpenMode mode) const {
  // Only `init` creates a library: a mistyped --library must not become a new, empty archive.
  std::error_code ignored;
  if (mode != OpenMode::CreateIfMissing && !std::filesystem::exists(library_path, ignored) &&
      !std::filesystem::is_symlink(library_path, ignored)) {
    error("no library at " + library_path.string() + "; create one with motionwave init");
    return std::nullopt;
  }
  auto library = Library::open(library_path, mode);
  if (!library) {
    error(library.error().message);
    return std::nullopt;
  }
  return std::move(*library);
}

void Context::error(const std::string& message) const { *err << "motionwave: " << message << '\n'; }

// Text from the library or a file is UTF-8 when sound; a damaged value (which check names) is written with U+FFFD
// for each bad byte rather than making dump() throw.
void Context::print_json(const nlohmann::ordered_json& document) const {
  *out << document.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n';
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

std::optional<int64_t> parse_id(const std::string& text) {
  int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value <= 0) return std::nullopt;
  return value;
}

std::optional<std::pair<int, int>> parse_frame_range(const std::string& text, int frame_count) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  auto number = [](std::string_view s, int fallback) -> std::optional<int> {
    if (s.empty()) return fallback;
    int value = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
    return value;
  };
  const auto begin = number(std::string_view(text).substr(0, colon), 0);
  const auto end = number(std::string_view(text).substr(colon + 1), frame_count);
  if (!begin || !end) return std::nullopt;
  return std::make_pair(*begin, *end);
}

}  // namespace mw::cli

// What every command shares: the global options, the output streams and the library it works on.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "db/library.h"

namespace mw::cli {

// Exit statuses: 0 success, 1 the work failed (bad input, a failed check), 2 the command line was wrong.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct Context {
  std::filesystem::path library_path;  // --library, else $MOTIONWAVE_LIBRARY, else ./motionwave.db
  bool json = false;                   // --json: one JSON document on stdout
  std::ostream* out = nullptr;
  std::ostream* err = nullptr;

  // Opens the library; prints the error and returns nullopt on failure.
  std::optional<Library> open_library(OpenMode mode) const;
  // One line on standard error, "motionwave: <message>".
  void error(const std::string& message) const;
  void print_json(const nlohmann::ordered_json& document) const;
};

// True when standard error is a terminal (progress is shown only then).
bool stderr_is_terminal();

// Parses "12", rejecting signs, spaces and overflow; the message names the option.
std::optional<int64_t> parse_id(const std::string& text);

// "BEGIN:END" in frames, half-open; either side may be left out ("100:" is frame 100 to frame_count).
std::optional<std::pair<int, int>> parse_frame_range(const std::string& text, int frame_count);

}  // namespace mw::cli

#include "laban/score_file.h"

#include <sstream>

#include "laban/labanotationsuite_json.h"
#include "laban/lbn.h"
#include "laban/native_json.h"
#include "motion/file_io.h"

namespace mw {

std::string_view score_format_name(ScoreFormat format) {
  switch (format) {
    case ScoreFormat::Native:
      return "native";
    case ScoreFormat::LabanotationSuite:
      return "labanotationsuite";
    case ScoreFormat::Lbn:
      return "lbn";
  }
  return "native";
}

std::optional<ScoreFormat> parse_score_format(std::string_view name) {
  for (ScoreFormat format : {ScoreFormat::Native, ScoreFormat::LabanotationSuite, ScoreFormat::Lbn}) {
    if (score_format_name(format) == name) return format;
  }
  return std::nullopt;
}

std::optional<ScoreFormat> detect_score_format(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first == std::string_view::npos) return std::nullopt;
  if (text[first] == '{') {
    // The native format names itself in its first member.
    const std::string_view head = text.substr(first, 200);
    if (head.find("\"format\"") != std::string_view::npos && head.find(kNativeScoreFormat) != std::string_view::npos) {
      return ScoreFormat::Native;
    }
    if (looks_like_labanotationsuite_json(text)) return ScoreFormat::LabanotationSuite;
    return std::nullopt;
  }
  if (looks_like_lbn(text.substr(first))) return ScoreFormat::Lbn;
  return std::nullopt;
}

Result<Score> read_score(std::string_view text, std::string_view file_name, std::vector<std::string>* warnings) {
  const std::optional<ScoreFormat> format = detect_score_format(text);
  if (!format) {
    return parse_error(file_name, 0, 0,
                       "not a score this build reads (native JSON, LabanotationSuite or MoRTE JSON, LED .lbn)");
  }
  switch (*format) {
    case ScoreFormat::Native:
      return read_native_json(text, file_name);
    case ScoreFormat::LabanotationSuite:
      return read_labanotationsuite_json(text, file_name, warnings);
    case ScoreFormat::Lbn:
      return read_lbn(text, file_name, {}, warnings);
  }
  return Error{"unreachable"};
}

Result<Score> read_score_file(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  auto text = read_regular_file(path, kMaxTextFileBytes);
  if (!text) return text.error();
  return read_score(*text, path.string(), warnings);
}

Result<std::string> write_score(const Score& score, ScoreFormat format) {
  switch (format) {
    case ScoreFormat::Native:
      return write_native_json(score);
    case ScoreFormat::LabanotationSuite:
      return write_labanotationsuite_json(score);
    case ScoreFormat::Lbn:
      return Error{"writing .lbn is not supported: write native or labanotationsuite"};
  }
  return Error{"unreachable"};
}

}  // namespace mw

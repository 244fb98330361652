#include "laban/score_file.h"

#include <map>
#include <sstream>

#include "laban/labanotationsuite_json.h"
#include "laban/lbn.h"
#include "laban/native_json.h"
#include "motion/file_io.h"
#include "motion/text_scan.h"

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

Result<ScoreFormat> parse_score_format(std::string_view name) {
  static constexpr std::string_view kNames[] = {"native", "labanotationsuite", "lbn"};
  for (ScoreFormat format : {ScoreFormat::Native, ScoreFormat::LabanotationSuite, ScoreFormat::Lbn}) {
    if (score_format_name(format) == name) return format;
  }
  return unknown_name_error("score format", name, kNames);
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

Score score_for_format(const Score& score, ScoreFormat format, std::vector<std::string>& dropped) {
  if (format != ScoreFormat::LabanotationSuite) return score;
  Score out = score;
  auto report = [&](size_t count, const std::string& what, const std::string& why) {
    if (count > 0) dropped.push_back(std::to_string(count) + " " + what + ": " + why);
  };
  const size_t before = out.symbols.size();
  size_t other_dancers = 0;
  std::map<std::string, size_t> columns;
  std::erase_if(out.symbols, [&](const Symbol& s) {
    if (s.dancer != 0) {
      ++other_dancers;
      return true;
    }
    if (is_arm(s.part) || s.part == BodyPart::Head) return false;
    ++columns[std::string(body_part_name(s.part))];
    return true;
  });
  (void)before;
  for (const auto& [name, count] : columns) {
    report(count, name + " symbols", "LabanotationSuite JSON has only the head and arm columns");
  }
  report(other_dancers, "symbols of dancers after the first", "LabanotationSuite JSON notates one dancer");
  const size_t turns = out.turns.size();
  std::erase_if(out.turns, [](const Turn& t) { return t.dancer != 0; });
  report(turns - out.turns.size(), "turns of dancers after the first", "LabanotationSuite JSON notates one dancer");
  size_t feet = 0;
  for (const Turn& t : out.turns) feet += t.support != TurnSupport::Both;
  report(feet, "turning feet", "LabanotationSuite writes a turn as the facing only");
  report(out.holds.size(), "holds", "LabanotationSuite JSON has no support column");
  report(out.marks.size(), "marks (pins, texts, limb, space and path signs)", "LabanotationSuite JSON has none");
  report(out.unsupported.size(), "unsupported items", "kept only by the native format");
  out.holds.clear();
  out.marks.clear();
  out.unsupported.clear();
  out.dancers.clear();
  return out;
}

}  // namespace mw

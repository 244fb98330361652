// Reading a score from any supported format, detected from the content; writing the writable ones.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "laban/score.h"
#include "motion/result.h"

namespace mw {

enum class ScoreFormat : unsigned char {
  Native,             // MotionWave's JSON (docs/laban_native_json.md)
  LabanotationSuite,  // LabanotationSuite keyframe JSON, and MoRTE-Laban's extension of it (read only for MoRTE)
  Lbn,                // LED/LINTEL .lbn (read only)
};

std::string_view score_format_name(ScoreFormat format);         // "native", "labanotationsuite", "lbn"
Result<ScoreFormat> parse_score_format(std::string_view name);  // the error lists the three names

// From the content, not the file name: a JSON object with "format": "motionwave-laban" is native, one of
// "Position<n>" keyframes LabanotationSuite, LED item lines .lbn.
std::optional<ScoreFormat> detect_score_format(std::string_view text);

// Detects and reads. Import notes (repaired times, unsupported items) go to `warnings`.
Result<Score> read_score(std::string_view text, std::string_view file_name,
                         std::vector<std::string>* warnings = nullptr);
Result<Score> read_score_file(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

// Native or LabanotationSuite text; .lbn is not written.
Result<std::string> write_score(const Score& score, ScoreFormat format);

// What the score keeps when written in `format`, and a line for each kind of thing dropped on the way ("12
// support symbols: LabanotationSuite JSON has no support column"). Native keeps everything; LabanotationSuite
// keeps the first dancer's head and arm columns and the turns (as its facing).
Score score_for_format(const Score& score, ScoreFormat format, std::vector<std::string>& dropped);

}  // namespace mw

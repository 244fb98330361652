#include "laban/labanotationsuite_json.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "laban/score_file.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
const fs::path kSuite = fs::path(MW_DATA_DIR) / "laban" / "labanotationsuite";

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<fs::path> suite_files() {
  std::vector<fs::path> files;
  for (const char* folder : {"library", "scores"}) {
    for (const auto& entry : fs::directory_iterator(kSuite / folder)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void expect_same_scores(const Score& a, const Score& b, const std::string& name) {
  ASSERT_EQ(a.symbols.size(), b.symbols.size()) << name;
  for (size_t i = 0; i < a.symbols.size(); ++i) {
    EXPECT_TRUE(a.symbols[i].same_sign(b.symbols[i]))
        << name << ": " << describe(a.symbols[i]) << " vs " << describe(b.symbols[i]);
    EXPECT_NEAR(a.symbols[i].start_s, b.symbols[i].start_s, 1e-9) << name;
    EXPECT_NEAR(a.symbols[i].duration_s, b.symbols[i].duration_s, 1e-9) << name;
  }
  ASSERT_EQ(a.turns.size(), b.turns.size()) << name;
  for (size_t i = 0; i < a.turns.size(); ++i) {
    EXPECT_EQ(a.turns[i].direction, b.turns[i].direction) << name;
    EXPECT_NEAR(a.turns[i].angle_rad, b.turns[i].angle_rad, 1e-9) << name;
    EXPECT_NEAR(a.turns[i].start_s, b.turns[i].start_s, 1e-9) << name;
  }
}

TEST(LabanotationSuiteJson, EveryFileImportsAndRoundTrips) {
  const std::vector<fs::path> files = suite_files();
  ASSERT_EQ(files.size(), 105u);
  for (const fs::path& path : files) {
    const std::string text = slurp(path);
    EXPECT_EQ(detect_score_format(text), ScoreFormat::LabanotationSuite) << path;
    const Result<Score> score = read_labanotationsuite_json(text, path.filename().string());
    ASSERT_TRUE(score.ok()) << score.error().message;
    EXPECT_FALSE(score->symbols.empty()) << path;
    EXPECT_TRUE(validate_score(*score).ok()) << path;
    const std::string exported = write_labanotationsuite_json(*score);
    const Result<Score> back = read_labanotationsuite_json(exported, "exported");
    ASSERT_TRUE(back.ok()) << path << ": " << back.error().message;
    expect_same_scores(*score, *back, path.filename().string());
  }
}

TEST(LabanotationSuiteJson, KeyframesBecomeSymbolsWithDurationsFromTheNextKeyframe) {
  const Result<Score> score = read_score_file(kSuite / "scores" / "Ges01_wavehand.total.json");
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_EQ(score->title, "Ges01_wavehand");
  // Position2 at 1387 ms: right elbow Right High, right wrist Right Forward High, until Position3 at 1915 ms.
  const Symbol* elbow = score->symbol_at(BodyPart::ArmUpperRight, 1.4);
  ASSERT_NE(elbow, nullptr);
  EXPECT_EQ(elbow->direction, Direction::Right);
  EXPECT_EQ(elbow->level, Level::High);
  EXPECT_NEAR(elbow->start_s, 1.387, 1e-9);
  EXPECT_NEAR(elbow->end_s(), 1.915, 1e-9);
  // Position0 and Position1 hold the same right elbow: one symbol from 67 ms to 1387 ms, "Place" "Low".
  const Symbol* first = score->symbol_at(BodyPart::ArmUpperRight, 0.1);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->direction, Direction::Place);
  EXPECT_EQ(first->level, Level::Low);
  EXPECT_NEAR(first->duration_s, 1.387 - 0.067, 1e-9);
  // "Normal" is the middle level; the head is LabanotationSuite's constant Forward Normal.
  EXPECT_EQ(score->symbol_at(BodyPart::Head, 1.0)->level, Level::Middle);
  EXPECT_EQ(score->symbols_of(BodyPart::Head).size(), 1u);
  // The last keyframe (5116 ms) lasts the nominal 33 ms.
  EXPECT_NEAR(score->duration_s(), 5.116 + kLabanotationSuiteLastKeyframe_s, 1e-9);
  EXPECT_TRUE(score->turns.empty());
}

TEST(LabanotationSuiteJson, RotationChangesBecomeTurns) {
  const Result<Score> score = read_score_file(kSuite / "library" / "beat rotate.json");
  ASSERT_TRUE(score.ok()) << score.error().message;
  // Facing 0 -> right 30 -> right -30 -> 0: a right turn of 30, a left of 60, a right of 30 degrees.
  ASSERT_EQ(score->turns.size(), 3u);
  EXPECT_EQ(score->turns[0].direction, TurnDirection::Right);
  EXPECT_NEAR(score->turns[0].angle_rad, 30 * std::numbers::pi / 180, 1e-9);
  EXPECT_EQ(score->turns[1].direction, TurnDirection::Left);
  EXPECT_NEAR(score->turns[1].angle_rad, 60 * std::numbers::pi / 180, 1e-9);
  EXPECT_NEAR(score->turns[1].start_s, 0.5, 1e-9);
  EXPECT_NEAR(score->turns[1].end_s(), 1.5, 1e-9);
}

TEST(LabanotationSuiteJson, TimesThatDoNotIncreaseAreRepairedAndReported) {
  std::vector<std::string> warnings;
  const Result<Score> score = read_score_file(kSuite / "library" / "open two arms.json", &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  // Start times 1, 500, -500, 1500: the third keyframe is placed half way, at 1000 ms.
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("Position2"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("1000.0 ms"), std::string::npos) << warnings[0];

  warnings.clear();
  ASSERT_TRUE(read_score_file(kSuite / "library" / "wave happily.json", &warnings).ok());
  EXPECT_EQ(warnings.size(), 2u);  // -1499 between 6500 and 8500, and a last keyframe without a start time
}

TEST(LabanotationSuiteJson, MoRteStyleScoreImportsLegsSupportAndBody) {
  std::vector<std::string> warnings;
  const Result<Score> score =
      read_score_file(fs::path(MW_DATA_DIR) / "laban" / "morte_style" / "jump_small.json", &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_EQ(score->title, "jump_small");
  // Stand (middle) 0-400 ms, squat (low) 400-700 ms, in the air 700-900 ms, land at 900 ms.
  const Symbol* stand = score->symbol_at(BodyPart::SupportLeft, 0.2);
  ASSERT_NE(stand, nullptr);
  EXPECT_EQ(stand->level, Level::Middle);
  EXPECT_EQ(score->symbol_at(BodyPart::SupportRight, 0.5)->level, Level::Low);
  EXPECT_EQ(score->symbol_at(BodyPart::SupportLeft, 0.8), nullptr);
  EXPECT_EQ(score->symbol_at(BodyPart::SupportRight, 0.8), nullptr);
  ASSERT_NE(score->symbol_at(BodyPart::SupportLeft, 0.91), nullptr);
  // Thigh ("knee") forward high while squatting, lower leg ("ankle") backward low, torso forward high.
  EXPECT_EQ(score->symbol_at(BodyPart::LegUpperLeft, 0.5)->direction, Direction::Forward);
  EXPECT_EQ(score->symbol_at(BodyPart::LegUpperLeft, 0.5)->level, Level::High);
  EXPECT_EQ(score->symbol_at(BodyPart::LegLowerRight, 0.5)->direction, Direction::Backward);
  EXPECT_EQ(score->symbol_at(BodyPart::BodyRight, 0.5)->direction, Direction::Forward);
  // The foot columns are kept as unsupported runs, one per foot (they never change).
  EXPECT_EQ(score->unsupported.size(), 2u);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("'High o'"), std::string::npos);
}

TEST(LabanotationSuiteJson, SharedMoRteScoreImportsWhenPresent) {
  const fs::path path =
      fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data/laban/morte/0005_2FeetJump001.json";
  if (!fs::exists(path)) GTEST_SKIP() << "shared MoRTE data not present";
  const Result<Score> score = read_score_file(path);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_FALSE(score->symbols_of(BodyPart::SupportLeft).empty());
  EXPECT_FALSE(score->symbols_of(BodyPart::LegUpperRight).empty());
  EXPECT_FALSE(score->symbols_of(BodyPart::BodyLeft).empty());
  // It jumps: somewhere both support columns are empty.
  bool airborne = false;
  for (double t = 0; t < score->duration_s(); t += 0.01) {
    airborne |=
        score->symbol_at(BodyPart::SupportLeft, t) == nullptr && score->symbol_at(BodyPart::SupportRight, t) == nullptr;
  }
  EXPECT_TRUE(airborne);
}

TEST(LabanotationSuiteJson, ErrorsNameTheKeyframeAndField) {
  const Result<Score> bad =
      read_labanotationsuite_json(R"({"x": {"Position0": {"start time": ["1"], "head": ["Up", "Normal"]}}})", "x.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "x.json: Position0: head: unknown direction 'Up'");
}

// The hardening issue: a value nested 100,000 arrays deep overflowed the stack when the error quoted it (dump()).
// Such a text is refused before it is parsed, at the bracket that goes past the limit.
TEST(LabanotationSuiteJson, DeepNestingIsRefusedBeforeParsing) {
  std::string text = slurp(kSuite / "library" / "hello.json");
  const std::string head = "\"head\": [";
  const size_t at = text.find(head);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + head.size(), std::string(100000, '[') + std::string(100000, ']') + ", ");
  const Result<Score> deep = read_labanotationsuite_json(text, "hello.json");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().message, "hello.json:10:82: JSON nested deeper than 64 levels of arrays and objects");

  // At the limit (the head's list is the fourth level) it parses, and the error quotes the value two levels deep, in at
  // most 60 characters.
  text = slurp(kSuite / "library" / "hello.json");
  text.insert(text.find(head) + head.size(), std::string(60, '[') + std::string(60, ']') + ", ");
  const Result<Score> nested = read_labanotationsuite_json(text, "hello.json");
  ASSERT_FALSE(nested.ok());
  EXPECT_EQ(nested.error().message,
            "hello.json: Position0: head: expected [direction, level], got [[[...]], \"Forward\", \"Normal\"]");
  const Result<Score> wide = read_labanotationsuite_json(
      R"({"x": {"Position0": {"head": [1, [2, [3]], "a long enough string to be cut at sixty characters"]}}})",
      "x.json");
  ASSERT_FALSE(wide.ok());
  const std::string quoted = R"([1, [2, [...]], "a long enough string to be cut at sixty ...)";
  EXPECT_EQ(wide.error().message, "x.json: Position0: head: expected [direction, level], got " + quoted);
  EXPECT_LE(quoted.size(), 60u);
}

}  // namespace
}  // namespace mw

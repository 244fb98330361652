#include "laban/native_json.h"

#include <gtest/gtest.h>

#include "laban/score_file.h"

namespace mw {
namespace {

Score sample_score() {
  Score score;
  score.title = "sample \"quoted\"";
  score.take_id = 7;
  score.source = "unit test";
  score.tempo_bpm = 96.5;
  score.beats_per_bar = 3;
  score.symbols = {{BodyPart::ArmUpperLeft, Direction::LeftForward, Level::High, 0.1, 0.7},
                   {BodyPart::ArmUpperLeft, Direction::Place, Level::Low, 0.8, 1.0 / 3.0},
                   {BodyPart::SupportRight, Direction::RightBackward, Level::Middle, 0.0, 2.25},
                   {BodyPart::Head, Direction::Backward, Level::Low, 1.0 / 7.0, 0.123456789012345}};
  score.turns = {{TurnDirection::Right, 1.2345678901234567, 0.5, 0.5}};
  score.unsupported = {{"Pins", "x.lbn:3", 0.25, 0.0, "Pins 1 130 107 1 18 18 L"}};
  score.normalize();
  return score;
}

TEST(NativeJson, RoundTripIsExact) {
  const Score score = sample_score();
  const std::string text = write_native_json(score);
  const Result<Score> back = read_native_json(text, "sample.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, score);
  EXPECT_EQ(detect_score_format(text), ScoreFormat::Native);
  EXPECT_EQ(write_native_json(*back), text);
}

TEST(NativeJson, SyntaxErrorsGiveLineAndColumn) {
  const Result<Score> bad = read_native_json("{\n  \"format\": \"motionwave-laban\",\n  \"version\" 1\n}", "bad.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind("bad.json:3:", 0), 0u) << bad.error().message;
}

TEST(NativeJson, ContentErrorsNameTheField) {
  std::string text = write_native_json(sample_score());
  const auto at = text.find("\"high\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 6, "\"hi\"");
  const Result<Score> bad = read_native_json(text, "x.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("symbols[1].level: unknown level 'hi'"), std::string::npos) << bad.error().message;
}

// The hardening issue: deep nesting is refused before parsing (dumping or copying such a tree overflows the stack).
TEST(NativeJson, DeepNestingIsRefusedBeforeParsing) {
  std::string text = write_native_json(sample_score());
  const size_t at = text.find("\"title\": ") + 9;
  text.replace(at, text.find(',', at) - at, std::string(100000, '[') + std::string(100000, ']'));
  const Result<Score> deep = read_native_json(text, "deep.json");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().message.rfind("deep.json:", 0), 0u) << deep.error().message;
  EXPECT_NE(deep.error().message.find("nested deeper than 64 levels"), std::string::npos) << deep.error().message;
  // Brackets inside strings are text, not nesting.
  Score score = sample_score();
  score.title = std::string(1000, '[') + "\"{";
  const Result<Score> back = read_native_json(write_native_json(score), "brackets.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->title, score.title);
}

TEST(NativeJson, RejectsOtherVersionsAndInvalidScores) {
  std::string text = write_native_json(sample_score());
  std::string newer = text;
  newer.replace(newer.find("\"version\": 1"), 12, "\"version\": 2");
  const Result<Score> v2 = read_native_json(newer, "v2.json");
  ASSERT_FALSE(v2.ok());
  EXPECT_NE(v2.error().message.find("unsupported version 2"), std::string::npos);

  Score overlapping = sample_score();
  overlapping.symbols.push_back({BodyPart::Head, Direction::Left, Level::Low, 0.2, 1.0});
  const Result<Score> invalid = read_native_json(write_native_json(overlapping), "o.json");
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.error().message.find("overlaps"), std::string::npos);
}

}  // namespace
}  // namespace mw

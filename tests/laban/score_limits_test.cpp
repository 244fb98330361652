// The bounds of a score and of the other laban inputs (issue 16): span, tempo and bar count in validation, numbers
// past a double in JSON, Kinect CSV rates, and score files that are not regular files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "common/test_data.h"
#include "motion/kinect_csv.h"
#include "laban/native_json.h"
#include "laban/score.h"
#include "laban/score_file.h"

namespace mw {
namespace {

Score one_symbol(double start_s, double duration_s) {
  Score score;
  score.symbols = {{BodyPart::ArmUpperLeft, Direction::Forward, Level::High, start_s, duration_s}};
  return score;
}

TEST(ScoreBounds, SpanOverADayIsRefused) {
  EXPECT_TRUE(validate_score(one_symbol(0.0, 2.0)).ok());
  EXPECT_TRUE(validate_score(one_symbol(kMaxScoreSpanS - 10, 10)).ok());
  const Status late = validate_score(one_symbol(200000000.0, 1.0));  // an LBN symbol at y = 200,000,000
  ASSERT_FALSE(late.ok());
  EXPECT_NE(late.error().message.find("ends after 24 hours"), std::string::npos) << late.error().message;
  EXPECT_FALSE(validate_score(one_symbol(0.0, 1e20)).ok());
  Score turn;
  turn.turns = {{TurnDirection::Left, 1.0, 0.0, 1e20}};
  EXPECT_FALSE(validate_score(turn).ok());
}

TEST(ScoreBounds, TempoMeterAndBarCountAreBounded) {
  Score score = one_symbol(0.0, 2.0);
  score.tempo_bpm = 2147483648.0;
  const Status fast = validate_score(score);
  ASSERT_FALSE(fast.ok());
  EXPECT_NE(fast.error().message.find("tempo_bpm 2.14748e+09 is outside 1-1000"), std::string::npos)
      << fast.error().message;
  score.tempo_bpm = 0.5;
  EXPECT_FALSE(validate_score(score).ok());
  score.tempo_bpm = 120;
  score.beats_per_bar = 1000;
  EXPECT_FALSE(validate_score(score).ok());
  // 23 hours at 1000 bpm, one beat a bar: 1,380,000 bars.
  Score long_fast = one_symbol(0.0, 23 * 3600.0);
  long_fast.tempo_bpm = 1000;
  long_fast.beats_per_bar = 1;
  const Status bars = validate_score(long_fast);
  ASSERT_FALSE(bars.ok());
  EXPECT_NE(bars.error().message.find("1380000 bars"), std::string::npos) << bars.error().message;
  long_fast.tempo_bpm = 60;
  long_fast.beats_per_bar = 4;  // 20,700 bars
  EXPECT_TRUE(validate_score(long_fast).ok());
}

TEST(ScoreBounds, ReadersApplyThemToo) {
  std::string text = write_native_json(one_symbol(0.0, 2.5));
  ASSERT_NE(text.find("\"duration_s\": 2.5"), std::string::npos) << text;
  text.replace(text.find("\"duration_s\": 2.5"), 17, "\"duration_s\": 1e20");
  const Result<Score> read = read_native_json(text, "huge.json");
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("huge.json"), std::string::npos);
  EXPECT_NE(read.error().message.find("24 hours"), std::string::npos) << read.error().message;
}

TEST(ScoreBounds, ANumberPastADoubleIsAParseErrorNotAnException) {
  std::string text = write_native_json(one_symbol(0.0, 2.5));
  ASSERT_NE(text.find("\"duration_s\": 2.5"), std::string::npos) << text;
  text.replace(text.find("\"duration_s\": 2.5"), 17, "\"duration_s\": 1e309");
  const Result<Score> read = read_native_json(text, "big.json");
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message.rfind("big.json: ", 0), 0u) << read.error().message;
  EXPECT_NE(read.error().message.find("1e309"), std::string::npos) << read.error().message;
  EXPECT_EQ(read.error().message.find('\n'), std::string::npos);
}

TEST(KinectCsvLimits, TimestampsMustGiveARateInRange) {
  std::string joints;
  for (int j = 0; j < 25; ++j) joints += ",0,0,0,2";
  // Two frames 10^18 ticks (about 3,000 years) apart.
  const Result<PositionCapture> slow =
      read_kinect_csv("0" + joints + ",\n1000000000000000000" + joints + ",\n", "slow.csv");
  ASSERT_FALSE(slow.ok());
  EXPECT_NE(slow.error().message.find("slow.csv: timestamps give a mean frame rate"), std::string::npos)
      << slow.error().message;
  // One tick apart: 10 MHz.
  EXPECT_FALSE(read_kinect_csv("0" + joints + ",\n1" + joints + ",\n", "fast.csv").ok());
  // 30 fps: 333,333 ticks.
  EXPECT_TRUE(read_kinect_csv("0" + joints + ",\n333333" + joints + ",\n", "kinect.csv").ok());
}

TEST(ScoreFileLimits, SpecialFilesAreRefusedAtOnce) {
  const std::filesystem::path dir = mw::testing::scratch_dir("special");
  const std::filesystem::path fifo = dir / "score.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO with no writer would block a plain open; it is refused instead.
  for (const std::filesystem::path& path : {fifo, std::filesystem::path("/dev/zero"), dir}) {
    const Result<Score> read = read_score_file(path);
    ASSERT_FALSE(read.ok()) << path;
    EXPECT_NE(read.error().message.find("expected a regular file"), std::string::npos) << read.error().message;
  }
  const Result<PositionCapture> csv = read_kinect_csv_file("/dev/urandom");
  ASSERT_FALSE(csv.ok());
  EXPECT_NE(csv.error().message.find("is a character device"), std::string::npos) << csv.error().message;
}

}  // namespace
}  // namespace mw

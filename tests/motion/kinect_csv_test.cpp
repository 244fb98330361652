#include "motion/kinect_csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "motion/motion_file.h"

namespace mw {
namespace {

const std::string kCapture = std::string(MW_DATA_DIR) + "/laban/labanotationsuite/kinect/Ges01_wavehand.csv";

TEST(KinectCsv, ReadsTheRealCapture) {
  const Result<PositionCapture> capture = read_kinect_csv_file(kCapture);
  ASSERT_TRUE(capture.ok()) << capture.error().message;
  EXPECT_EQ(capture->frame_count(), 154);
  EXPECT_EQ(capture->joint_count(), 25);
  EXPECT_EQ(capture->joint_names[4], "ShoulderLeft");
  EXPECT_DOUBLE_EQ(capture->frame_times_s.front(), 0.0);
  for (int f = 1; f < capture->frame_count(); ++f) EXPECT_GT(capture->frame_times_s[f], capture->frame_times_s[f - 1]);
  // 89810293609 .. 89861962952 in 100 ns units.
  EXPECT_NEAR(capture->frame_times_s.back(), (89861962952.0 - 89810293609.0) * 1e-7, 1e-9);
  // First joint of the first line: 0.0111604, -0.367822, 2.69467, tracked.
  EXPECT_FLOAT_EQ(capture->positions[0], 0.0111604f);
  EXPECT_FLOAT_EQ(capture->positions[2], 2.69467f);
  EXPECT_EQ(capture->tracking[0], 2);
  // The head is above the spine base.
  EXPECT_GT(capture->positions[3 * 3 + 1], capture->positions[1]);
}

TEST(KinectCsv, ResamplesToUniformFrames) {
  const Result<PositionCapture> capture = read_kinect_csv_file(kCapture);
  ASSERT_TRUE(capture.ok());
  int frames = 0;
  const std::vector<float> positions = resample_positions(*capture, 30.0, frames);
  EXPECT_EQ(frames, static_cast<int>(std::floor(capture->frame_times_s.back() * 30)) + 1);
  ASSERT_EQ(positions.size(), static_cast<size_t>(frames) * 25 * 3);
  EXPECT_FLOAT_EQ(positions[0], capture->positions[0]);
}

TEST(KinectCsv, MalformedLinesAreErrorsWithPositions) {
  const Result<PositionCapture> bad = read_kinect_csv("100,1,2,3,2\n", "short.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("short.csv:1"), std::string::npos);
  std::string line = "100";
  for (int j = 0; j < 25; ++j) line += ",0,0,0,2";
  const std::string text = line + ",\n" + "50" + line.substr(3) + ",\n";
  const Result<PositionCapture> backwards = read_kinect_csv(text, "time.csv");
  ASSERT_FALSE(backwards.ok());
  EXPECT_EQ(backwards.error().message, "time.csv:2:1: timestamp does not increase");
}

// The hardening issue: positions are kept as floats; from_chars reads "inf" and "nan", and 1e39 is finite only as a
// double. Each is refused where it is in the real capture.
TEST(KinectCsv, RefusesValuesNoFloatHolds) {
  std::string text;
  {
    auto bytes = read_file_bytes(kCapture);
    ASSERT_TRUE(bytes.ok()) << bytes.error().message;
    text = *bytes;
  }
  const std::string first = "89810293609,0.0111604,";
  ASSERT_EQ(text.rfind(first, 0), 0u);
  for (const char* value : {"1e39", "inf", "nan"}) {
    const std::string bad = "89810293609," + std::string(value) + "," + text.substr(first.size());
    const Result<PositionCapture> capture = read_kinect_csv(bad, "Ges01_wavehand.csv");
    ASSERT_FALSE(capture.ok()) << value;
    EXPECT_EQ(capture.error().message.rfind("Ges01_wavehand.csv:1:13: ", 0), 0u) << capture.error().message;
  }
  const Result<PositionCapture> huge =
      read_kinect_csv("89810293609,1e39," + text.substr(first.size()), "Ges01_wavehand.csv");
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().message, "Ges01_wavehand.csv:1:13: 1e+39 is outside the range of a 32-bit float (+-3.4e+38)");
}

}  // namespace
}  // namespace mw

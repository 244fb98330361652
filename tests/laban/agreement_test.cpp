// Agreement of generated arm symbols with LabanotationSuite's `total` output on the same Kinect captures.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "laban/generate.h"
#include "motion/kinect_csv.h"
#include "laban/labanotationsuite_json.h"

namespace mw {
namespace {

const std::string kSuite = std::string(MW_DATA_DIR) + "/laban/labanotationsuite";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct Agreement {
  int agreed = 0;
  int compared = 0;
  double ratio() const { return compared > 0 ? static_cast<double>(agreed) / compared : 0.0; }
};

// For each of their keyframes and each arm column: does our last symbol starting at or before the keyframe's time
// hold the same direction and level? Their times are milliseconds from the capture's first sample.
Agreement compare(const Score& ours, const std::string& theirs_path, bool verbose) {
  const Result<Score> theirs_score = read_labanotationsuite_json(slurp(theirs_path), theirs_path);
  EXPECT_TRUE(theirs_score.ok()) << (theirs_score.ok() ? "" : theirs_score.error().message);
  const nlohmann::ordered_json theirs = nlohmann::ordered_json::parse(slurp(theirs_path));
  const auto& keyframes = theirs.begin().value();
  struct Column {
    const char* name;
    BodyPart part;
  };
  const Column columns[] = {{"right elbow", BodyPart::ArmUpperRight},
                            {"left elbow", BodyPart::ArmUpperLeft},
                            {"right wrist", BodyPart::ArmLowerRight},
                            {"left wrist", BodyPart::ArmLowerLeft}};
  Agreement agreement;
  for (auto it = keyframes.begin(); it != keyframes.end(); ++it) {
    const double t_s = std::stod(it.value()["start time"][0].get<std::string>()) / 1000.0;
    for (const Column& column : columns) {
      // Their symbol, as imported (so "Normal" is already middle).
      const Symbol* their = theirs_score->last_symbol_starting_by(column.part, t_s + 1e-9);
      const Symbol* our = ours.last_symbol_starting_by(column.part, t_s + 1e-9);
      ++agreement.compared;
      const bool same =
          their != nullptr && our != nullptr && their->direction == our->direction && their->level == our->level;
      if (same) {
        ++agreement.agreed;
      } else if (verbose) {
        std::printf(
            "    %s at %.3f s: theirs %s, ours %s\n", column.name, t_s,
            their
                ? (std::string(direction_name(their->direction)) + " " + std::string(level_name(their->level))).c_str()
                : "-",
            our ? (std::string(direction_name(our->direction)) + " " + std::string(level_name(our->level))).c_str()
                : "-");
      }
    }
  }
  return agreement;
}

class AgreementTest : public ::testing::TestWithParam<const char*> {};

TEST_P(AgreementTest, ArmSymbolsAgreeWithTotalAtTheirKeyframes) {
  const std::string name = GetParam();
  const Result<PositionCapture> capture = read_kinect_csv_file(kSuite + "/kinect/" + name + ".csv");
  ASSERT_TRUE(capture.ok()) << capture.error().message;
  const Result<Score> ours = generate_score(*capture);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  const Agreement agreement = compare(*ours, kSuite + "/scores/" + name + ".total.json", true);
  std::printf("[agreement] %s: %d / %d = %.3f\n", name.c_str(), agreement.agreed, agreement.compared,
              agreement.ratio());
  EXPECT_GT(agreement.compared, 20);
  EXPECT_GE(agreement.ratio(), 0.90);
}

INSTANTIATE_TEST_SUITE_P(Captures, AgreementTest,
                         ::testing::Values("Ges01_wavehand", "Ges02_balancinghands", "Ges03_drawlines"));

}  // namespace
}  // namespace mw

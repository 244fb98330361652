// Gap filling as import does it, on data/c3d/Vicon.c3d (305 missing samples) and Qualisys.c3d: what is filled is
// marked filled and only missing samples change, --no-fill changes nothing, the set is detected or given, and a bad
// setting or a set matching no label is refused with the capture untouched.
#include "workflow/marker_import.h"

#include <gtest/gtest.h>

#include "common/test_data.h"
#include "motion/c3d.h"

namespace mw::workflow {
namespace {

MarkerCapture read_real(const std::string& name) {
  auto capture = read_c3d(testing::read_data_file("c3d/" + name), name);
  EXPECT_TRUE(capture) << capture.error().message;
  return capture ? std::move(*capture) : MarkerCapture{};
}

int count(const MarkerCapture& capture, MarkerSample kind) {
  int n = 0;
  for (const MarkerSample sample : capture.samples) n += sample == kind;
  return n;
}

TEST(MarkerImport, FillsOnlyMissingSamplesAndMarksThemFilled) {
  const MarkerCapture before = read_real("Vicon.c3d");
  MarkerCapture capture = before;
  auto fill = fill_gaps_for_import(capture, {});
  ASSERT_TRUE(fill) << fill.error().message;
  EXPECT_TRUE(fill->filled);
  EXPECT_EQ(fill->max_gap_s, 0.25);
  EXPECT_EQ(fill->marker_set_source, "none");  // Vicon's lab labels match no shipped set
  EXPECT_GT(fill->gaps_filled, 0);
  EXPECT_EQ(fill->gaps_filled + fill->gaps_left, fill->gaps);
  EXPECT_EQ(count(capture, MarkerSample::Filled), fill->spline_samples + fill->cluster_samples);
  EXPECT_EQ(count(capture, MarkerSample::Filled) + count(capture, MarkerSample::Missing), 305);
  EXPECT_EQ(fill->missing_samples, count(capture, MarkerSample::Missing));
  for (size_t i = 0; i < capture.samples.size(); ++i) {
    if (before.samples[i] == MarkerSample::Measured) {
      ASSERT_EQ(capture.samples[i], MarkerSample::Measured) << i;
      ASSERT_EQ(capture.positions[3 * i], before.positions[3 * i]) << i;
    }
  }
  const std::string record = fill->json();
  EXPECT_NE(record.find("\"marker_set_source\":\"none\""), std::string::npos) << record;
  EXPECT_NE(record.find("\"max_spline_gap_s\":0.25"), std::string::npos) << record;
}

TEST(MarkerImport, NoFillKeepsEveryGap) {
  const MarkerCapture before = read_real("Vicon.c3d");
  MarkerCapture capture = before;
  auto fill = fill_gaps_for_import(capture, {.fill = false});
  ASSERT_TRUE(fill) << fill.error().message;
  EXPECT_FALSE(fill->filled);
  EXPECT_EQ(fill->gaps_left, fill->gaps);
  EXPECT_EQ(fill->missing_samples, 305);
  EXPECT_EQ(capture.samples, before.samples);
  EXPECT_EQ(fill->json().find("max_spline_gap_s"), std::string::npos);
}

TEST(MarkerImport, TheSetIsDetectedOrGiven) {
  MarkerCapture qualisys = read_real("Qualisys.c3d");
  auto detected = fill_gaps_for_import(qualisys, {});
  ASSERT_TRUE(detected) << detected.error().message;
  EXPECT_EQ(detected->marker_set, "cast");
  EXPECT_EQ(detected->marker_set_source, "detected");
  EXPECT_EQ(detected->gaps, 0);
  auto given = fill_gaps_for_import(qualisys, {.marker_set = "cast"});
  ASSERT_TRUE(given) << given.error().message;
  EXPECT_EQ(given->marker_set_source, "given");
}

TEST(MarkerImport, ABadSettingOrASetMatchingNothingIsRefusedAndChangesNothing) {
  const MarkerCapture before = read_real("Vicon.c3d");
  MarkerCapture capture = before;
  auto negative = fill_gaps_for_import(capture, {.max_gap_s = -0.1});
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("--max-gap"), std::string::npos);
  auto unmatched = fill_gaps_for_import(capture, {.marker_set = "dance-27"});
  ASSERT_FALSE(unmatched);
  EXPECT_NE(unmatched.error().message.find("matches none of the file's 51 marker labels"), std::string::npos)
      << unmatched.error().message;
  auto unknown = fill_gaps_for_import(capture, {.marker_set = "no-such-set"});
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(capture.samples, before.samples);
}

}  // namespace
}  // namespace mw::workflow

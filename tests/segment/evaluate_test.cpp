// Boundary evaluation: the labels' CSV form, and precision, recall and F1 on hand-made cases.
#include <gtest/gtest.h>

#include "common/test_data.h"
#include "segment/evaluate.h"

namespace mw {
namespace {

constexpr const char* kHeader = "trial,segment,label,start_frame,end_frame,end_window_lo,end_window_hi\n";

BoundaryLabels parse(const std::string& text) {
  auto labels = parse_boundary_labels(text, "labels.csv");
  EXPECT_TRUE(labels.ok()) << (labels.ok() ? "" : labels.error().message);
  return labels.ok() ? *labels : BoundaryLabels{};
}

std::string error_of(const std::string& text) {
  auto labels = parse_boundary_labels(text, "labels.csv");
  return labels.ok() ? std::string("(parsed)") : labels.error().message;
}

// Labels without bands at the given end frames; the last one is the take's end.
BoundaryLabels plain(const std::vector<int>& ends) {
  std::string text = "end_frame\n";
  for (int e : ends) text += std::to_string(e) + "\n";
  return parse(text);
}

TEST(SegmentLabels, ReadsTheCmu86File) {
  auto labels = read_boundary_labels(mw::testing::data_path("amc/cmu86/86_01.segments.csv"));
  ASSERT_TRUE(labels.ok()) << labels.error().message;
  EXPECT_EQ(labels->frame_count, 4579);
  ASSERT_EQ(labels->boundaries.size(), 6u);  // seven segments: the last one ends with the take
  EXPECT_EQ(labels->boundaries[0].frame, 550);
  EXPECT_EQ(labels->boundaries[0].window_lo, 500);
  EXPECT_EQ(labels->boundaries[0].window_hi, 600);
  EXPECT_EQ(labels->boundaries[0].label, "walk");
  EXPECT_EQ(labels->boundaries[5].frame, 4065);
  EXPECT_EQ(labels->boundaries[5].label, "leg_kick");
  EXPECT_EQ(labels->boundaries[5].line, 7);
}

TEST(SegmentLabels, AcceptsCrlfBomQuotesAndMissingBands) {
  const BoundaryLabels labels = parse(
      "\xEF\xBB\xBFtrial,label,start_frame,end_frame,end_window_lo,end_window_hi\r\n"
      "t,\"walk, slow\",1,100,,\r\n"
      "\r\n"
      "t,\"a \"\"b\"\"\",101,250,240,260\r\n"
      "t,end,251,300,,\r\n");
  EXPECT_EQ(labels.frame_count, 300);
  ASSERT_EQ(labels.boundaries.size(), 2u);
  EXPECT_EQ(labels.boundaries[0].label, "walk, slow");
  EXPECT_FALSE(labels.boundaries[0].window_lo.has_value());
  EXPECT_EQ(labels.boundaries[1].label, "a \"b\"");
  EXPECT_EQ(labels.boundaries[1].window_hi, 260);
}

TEST(SegmentLabels, BadFilesNameTheLine) {
  EXPECT_EQ(error_of(""), "labels.csv: empty: no header and no labelled segment");
  EXPECT_EQ(error_of("start_frame,stop\n1,2\n").find("labels.csv:1:1: no end_frame column"), 0u);
  EXPECT_EQ(error_of(std::string(kHeader) + "t,1,a,1,100,90,110\nt,2,b,101,1x0,,\n"),
            "labels.csv:3:11: end_frame '1x0' is not a frame number (a whole number >= 1)");
  EXPECT_EQ(error_of(std::string(kHeader) + "t,1,a,1,100,90,110\nt,2,b,105,200,,\n").find("labels.csv:3:7: "), 0u);
  EXPECT_NE(error_of(std::string(kHeader) + "t,1,a,1,100,90,110\nt,2,b,101,90,,\n").find("does not follow"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHeader) + "t,1,a,1,100,110,120\n").find("outside its band"), std::string::npos);
  EXPECT_NE(error_of(std::string(kHeader) + "t,1,a,1,100,90,\n").find("given together"), std::string::npos);
  EXPECT_NE(error_of(std::string(kHeader) + "t,1,a,1,100,,\nu,1,b,1,200,,\n").find("labels.csv:3:1: trial 'u'"),
            std::string::npos);
  EXPECT_EQ(error_of(kHeader), "labels.csv:1: no labelled segment after the header");
  EXPECT_NE(error_of("end_frame\n0\n").find("labels.csv:2:1:"), std::string::npos);
  auto missing = read_boundary_labels("/nonexistent/labels.csv");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/labels.csv"), std::string::npos);
}

TEST(SegmentEvaluation, PerfectDetection) {
  auto labels = read_boundary_labels(mw::testing::data_path("amc/cmu86/86_01.segments.csv"));
  ASSERT_TRUE(labels.ok());
  auto score = evaluate_boundaries({550, 1150, 1980, 2500, 3200, 4065}, *labels, 4579, 120.0, 0.0);
  ASSERT_TRUE(score.ok());
  EXPECT_EQ(score->hits, 6);
  EXPECT_DOUBLE_EQ(score->precision, 1.0);
  EXPECT_DOUBLE_EQ(score->recall, 1.0);
  EXPECT_DOUBLE_EQ(score->f1, 1.0);
  EXPECT_TRUE(score->false_positives.empty());
}

TEST(SegmentEvaluation, BandsDecideWhereGiven) {
  auto labels = read_boundary_labels(mw::testing::data_path("amc/cmu86/86_01.segments.csv"));
  ASSERT_TRUE(labels.ok());
  // 500 and 600 are the first band's edges (inclusive); 1099 is one frame outside the second band, whatever the
  // tolerance; 3000 matches nothing.
  auto score = evaluate_boundaries({500, 1099, 1980, 2550, 3000, 3200, 4115}, *labels, 4579, 120.0, 5.0);
  ASSERT_TRUE(score.ok());
  EXPECT_EQ(score->detected, 7);
  EXPECT_EQ(score->hits, 5);
  EXPECT_EQ(score->false_positives, (std::vector<int>{1099, 3000}));
  EXPECT_FALSE(score->matches[1].detected_frame.has_value());
  EXPECT_DOUBLE_EQ(score->precision, 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(score->recall, 5.0 / 6.0);
  EXPECT_NEAR(score->f1, 2 * (5.0 / 7) * (5.0 / 6) / (5.0 / 7 + 5.0 / 6), 1e-12);
}

TEST(SegmentEvaluation, ToleranceInSecondsWithoutBands) {
  // 100 fps, 0.1 s: ten frames either side.
  const BoundaryLabels labels = plain({100, 200, 300, 400});
  auto score = evaluate_boundaries({95, 211, 300, 350}, labels, 400, 100.0, 0.1);
  ASSERT_TRUE(score.ok());
  EXPECT_EQ(score->hits, 2);  // 95 (5 early) and 300; 211 is 11 late
  EXPECT_EQ(score->matches[0].band_lo, 90);
  EXPECT_EQ(score->matches[0].band_hi, 110);
  EXPECT_DOUBLE_EQ(score->precision, 0.5);
  EXPECT_DOUBLE_EQ(score->recall, 2.0 / 3.0);
  EXPECT_NEAR(score->f1, 4.0 / 7.0, 1e-12);
}

TEST(SegmentEvaluation, EachLabelAndEachDetectionCountsOnce) {
  const BoundaryLabels one = plain({100, 400});
  auto twice = evaluate_boundaries({98, 102}, one, 400, 100.0, 0.1);
  ASSERT_TRUE(twice.ok());
  EXPECT_EQ(twice->hits, 1);
  EXPECT_DOUBLE_EQ(twice->precision, 0.5);
  EXPECT_DOUBLE_EQ(twice->recall, 1.0);
  EXPECT_NEAR(twice->f1, 2.0 / 3.0, 1e-12);

  const BoundaryLabels two = plain({100, 110, 400});
  auto shared = evaluate_boundaries({105}, two, 400, 100.0, 0.1);
  ASSERT_TRUE(shared.ok());
  EXPECT_EQ(shared->hits, 1);
  EXPECT_DOUBLE_EQ(shared->recall, 0.5);

  // A detection counted twice in the input is one boundary.
  auto duplicate = evaluate_boundaries({100, 100}, one, 400, 100.0, 0.0);
  ASSERT_TRUE(duplicate.ok());
  EXPECT_EQ(duplicate->detected, 1);
  EXPECT_DOUBLE_EQ(duplicate->f1, 1.0);
}

TEST(SegmentEvaluation, MatchingFindsTheLargestAssignment) {
  // Taking the nearest detection for the first label (116) would leave the second label none; giving 125 to the
  // first and 116 to the second matches both.
  const BoundaryLabels labels = parse("end_frame,end_window_lo,end_window_hi\n110,100,130\n120,115,121\n500,,\n");
  auto score = evaluate_boundaries({116, 125}, labels, 500, 100.0, 0.0);
  ASSERT_TRUE(score.ok());
  EXPECT_EQ(score->hits, 2);
  EXPECT_EQ(score->matches[0].detected_frame, 125);
  EXPECT_EQ(score->matches[1].detected_frame, 116);
}

TEST(SegmentEvaluation, EmptySides) {
  const BoundaryLabels labels = plain({100, 200});
  auto none = evaluate_boundaries({}, labels, 200, 100.0, 0.1);
  ASSERT_TRUE(none.ok());
  EXPECT_DOUBLE_EQ(none->precision, 1.0);  // nothing detected, nothing false
  EXPECT_DOUBLE_EQ(none->recall, 0.0);
  EXPECT_DOUBLE_EQ(none->f1, 0.0);

  const BoundaryLabels whole = plain({200});  // one segment: no boundary to find
  auto nothing = evaluate_boundaries({}, whole, 200, 100.0, 0.1);
  ASSERT_TRUE(nothing.ok());
  EXPECT_DOUBLE_EQ(nothing->f1, 1.0);
  auto extra = evaluate_boundaries({50}, whole, 200, 100.0, 0.1);
  ASSERT_TRUE(extra.ok());
  EXPECT_DOUBLE_EQ(extra->precision, 0.0);
  EXPECT_DOUBLE_EQ(extra->recall, 1.0);
  EXPECT_DOUBLE_EQ(extra->f1, 0.0);
}

TEST(SegmentEvaluation, RejectsLabelsForAnotherTake) {
  const BoundaryLabels labels = plain({100, 200});
  auto wrong = evaluate_boundaries({100}, labels, 562, 60.0, 0.5);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().message, "labels.csv: the labels are for a take of 200 frames, this take has 562");
  EXPECT_FALSE(evaluate_boundaries({100}, labels, 200, 60.0, -1.0).ok());
}

}  // namespace
}  // namespace mw

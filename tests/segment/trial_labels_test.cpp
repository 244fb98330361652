// Labels files of several trials (the CMU format with a trial column): reading them, and totals over trials.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/test_data.h"
#include "segment/evaluate.h"

namespace mw {
namespace {

constexpr const char* kHeader = "trial,segment,label,start_frame,end_frame,end_window_lo,end_window_hi\n";

std::string error_of(const std::string& text) {
  auto trials = parse_trial_labels(text, "labels.csv");
  return trials.ok() ? std::string("(parsed)") : trials.error().message;
}

TEST(SegmentTrialLabels, ReadsSeveralTrialsEachFromFrameOne) {
  auto trials = parse_trial_labels(std::string(kHeader) +
                                       "a,1,walk,1,100,90,110\na,2,jump,101,250,250,250\n"
                                       "b,1,bow,1,60,50,70\nb,2,wave,61,120,110,130\nb,3,call,121,300,300,300\n",
                                   "labels.csv");
  ASSERT_TRUE(trials.ok()) << trials.error().message;
  ASSERT_EQ(trials->size(), 2u);
  EXPECT_EQ((*trials)[0].trial, "a");
  EXPECT_EQ((*trials)[0].frame_count, 250);
  ASSERT_EQ((*trials)[0].boundaries.size(), 1u);
  EXPECT_EQ((*trials)[0].boundaries[0].frame, 100);
  EXPECT_EQ((*trials)[1].trial, "b");
  EXPECT_EQ((*trials)[1].line, 4);
  EXPECT_EQ((*trials)[1].frame_count, 300);
  ASSERT_EQ((*trials)[1].boundaries.size(), 2u);
  EXPECT_EQ((*trials)[1].boundaries[1].frame, 120);
  EXPECT_EQ((*trials)[1].boundaries[1].label, "wave");
}

TEST(SegmentTrialLabels, ATrialsRowsMustBeTogether) {
  EXPECT_EQ(error_of(std::string(kHeader) + "a,1,x,1,100,,\nb,1,y,1,50,,\na,2,z,101,200,,\n"),
            "labels.csv:4:1: trial 'a' was given before: keep each trial's rows together");
  // Each trial is checked as a take of its own: frames start again from 1.
  EXPECT_NE(error_of(std::string(kHeader) + "a,1,x,1,100,,\nb,1,y,101,200,,\n").find("labels.csv:3:7: start_frame"),
            std::string::npos);
  // One-trial readers still refuse a second trial.
  auto one = parse_boundary_labels(std::string(kHeader) + "a,1,x,1,100,,\nb,1,y,1,50,,\n", "labels.csv");
  ASSERT_FALSE(one.ok());
  EXPECT_EQ(one.error().message.find("labels.csv:3:1: trial 'b' differs from 'a'"), 0u);
}

TEST(SegmentTrialLabels, TheCmu86FileIsOneTrial) {
  auto trials = read_trial_labels(mw::testing::data_path("amc/cmu86/86_01.segments.csv"));
  ASSERT_TRUE(trials.ok()) << trials.error().message;
  ASSERT_EQ(trials->size(), 1u);
  EXPECT_EQ(trials->front().trial, "86_01");
  EXPECT_EQ(trials->front().boundaries.size(), 6u);
  EXPECT_EQ(trials->front().frame_count, 4579);
}

// The spliced set's labels in data/ (made by tools/segment_sessions): 24 sessions, each 3..5 boundaries with a
// band of 0.4 s (12 frames at Bandai's 30 fps) either side.
TEST(SegmentTrialLabels, TheSplicedSetsLabels) {
  auto trials = read_trial_labels(mw::testing::data_path("segment/spliced_sessions.segments.csv"));
  ASSERT_TRUE(trials.ok()) << trials.error().message;
  ASSERT_EQ(trials->size(), 24u);
  size_t boundaries = 0;
  for (const BoundaryLabels& trial : *trials) {
    EXPECT_GE(trial.boundaries.size(), 3u) << trial.trial;
    EXPECT_LE(trial.boundaries.size(), 5u) << trial.trial;
    for (const LabelledBoundary& b : trial.boundaries) {
      ASSERT_TRUE(b.window_lo && b.window_hi);
      EXPECT_EQ(*b.window_hi - b.frame, 12) << trial.trial << " " << b.frame;
      EXPECT_EQ(b.frame - *b.window_lo, 12) << trial.trial << " " << b.frame;
    }
    boundaries += trial.boundaries.size();
  }
  EXPECT_GE(boundaries, 80u);
}

TEST(SegmentTrialLabels, TotalsSumTheTrialsCounts) {
  auto trials = parse_trial_labels(std::string(kHeader) + "a,1,x,1,100,90,110\na,2,y,101,200,200,200\n" +
                                       "b,1,x,1,100,90,110\nb,2,y,101,200,190,210\nb,3,z,201,300,300,300\n",
                                   "labels.csv");
  ASSERT_TRUE(trials.ok()) << trials.error().message;
  auto a = evaluate_boundaries({95}, (*trials)[0], 200, 100.0, 0.1);        // 1 of 1, no false
  auto b = evaluate_boundaries({100, 150}, (*trials)[1], 300, 100.0, 0.1);  // 1 of 2, one false
  ASSERT_TRUE(a.ok() && b.ok());
  const EvaluationTotals totals = total_evaluations({*a, *b});
  EXPECT_EQ(totals.trials, 2);
  EXPECT_EQ(totals.detected, 3);
  EXPECT_EQ(totals.labelled, 3);
  EXPECT_EQ(totals.hits, 2);
  EXPECT_DOUBLE_EQ(totals.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(totals.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(totals.f1, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(total_evaluations({}).f1, 1.0);  // nothing labelled, nothing detected
}

}  // namespace
}  // namespace mw

// Evaluating a segmentation method against labelled takes: each trial is the take named after it, trials of takes
// the library lacks are listed, and the figures are those of segmenting and evaluating the take directly.
#include "workflow/segment_evaluation.h"

#include <gtest/gtest.h>

#include "db/db_test_support.h"
#include "motion/bvh.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

std::vector<BoundaryLabels> labels_of(const std::string& text, const std::string& source = "labels.csv") {
  auto trials = parse_trial_labels(text, source);
  EXPECT_TRUE(trials.ok()) << (trials.ok() ? "" : trials.error().message);
  return trials.ok() ? std::move(*trials) : std::vector<BoundaryLabels>{};
}

// Three segments of a take of 296 frames (005_11's length), boundaries at frames 100 and 200, as trial `trial`.
std::string three_segments(const std::string& trial, int frames = 296) {
  return trial + ",1,a,1,100\n" + trial + ",2,b,101,200\n" + trial + ",3,c,201," + std::to_string(frames) + "\n";
}
const std::string kHeader = "trial,segment,label,start_frame,end_frame\n";

// CMU 86_01 (the ASF/AMC with its human labels, 4,579 frames at 120 fps) and 005_11 (296 frames at 60 fps); and two
// synthetic takes both named dup.bvh, so that trial "dup" names more than one take.
class SegmentEvaluationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("segment_evaluation_suite");
    if (!library_) return;
    walk_ = mw::testing::import_data_file(*library_, "amc/cmu86/86_01.amc");
    dance_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_11.bvh");
    for (const uint32_t seed : {1u, 2u}) {
      const ParsedMotion chain = mw::test::synthetic_motion(30, 3, seed);
      auto imported = library_->import_take(TakeMetadata{}, "dup.bvh", write_bvh(chain.skeleton, chain.motion), chain);
      EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
      if (imported.ok()) dups_.push_back(imported->take_id);
    }
  }
  static void TearDownTestSuite() { mw::testing::close_suite_library(library_, "segment_evaluation_suite"); }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_GT(walk_, 0);
    ASSERT_GT(dance_, 0);
    ASSERT_EQ(dups_.size(), 2u);
  }
  static SegmentOptions energy() { return default_segment_options(SegmentMethod::Energy); }

  static std::unique_ptr<Library> library_;
  static int64_t walk_, dance_;
  static std::vector<int64_t> dups_;
};

std::unique_ptr<Library> SegmentEvaluationTest::library_;
int64_t SegmentEvaluationTest::walk_ = 0;
int64_t SegmentEvaluationTest::dance_ = 0;
std::vector<int64_t> SegmentEvaluationTest::dups_;

TEST_F(SegmentEvaluationTest, ATrialIsTheTakeWhoseFileStemIsItsName) {
  auto walk = find_trial_take(*library_, "86_01");
  ASSERT_TRUE(walk.ok()) << walk.error().message;
  EXPECT_EQ(walk->id, walk_);
  EXPECT_EQ(walk->source_name, "86_01.amc");
  auto dance = find_trial_take(*library_, "005_11");
  ASSERT_TRUE(dance.ok()) << dance.error().message;
  EXPECT_EQ(dance->id, dance_);

  for (const std::string& absent : {std::string("86_02"), std::string("86_01.amc"), std::string("")}) {
    auto missing = find_trial_take(*library_, absent);
    ASSERT_FALSE(missing.ok()) << absent;
    EXPECT_EQ(missing.error().kind, ErrorKind::NotFound) << absent;
    EXPECT_EQ(missing.error().message, "no take named '" + absent + "' (a file " + absent + ".*) for that trial");
  }
  auto twice = find_trial_take(*library_, "dup");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(twice.error().message, "trial 'dup' names more than one take (" + std::to_string(dups_[0]) + " and " +
                                       std::to_string(dups_[1]) + ")");
}

// The real labels of 86_01: the take is segmented by the method's rules and its boundaries evaluated against them.
TEST_F(SegmentEvaluationTest, TheLabelledWalkIsSegmentedAndEvaluatedAgainstItsLabels) {
  auto trials = read_trial_labels(mw::testing::data_path("amc/cmu86/86_01.segments.csv"));
  ASSERT_TRUE(trials.ok()) << trials.error().message;
  auto report = evaluate_segmentation(*library_, *trials, energy(), 0.25);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_TRUE(report->missing.empty());
  ASSERT_EQ(report->trials.size(), 1u);
  const TrialResult& trial = report->trials[0];
  EXPECT_EQ(trial.trial, "86_01");
  EXPECT_EQ(trial.take_id, walk_);
  EXPECT_EQ(trial.source_name, "86_01.amc");
  EXPECT_DOUBLE_EQ(trial.frame_rate, 120.0);

  // The boundaries are the energy method's under its default unit lengths: ascending interior frames, every unit
  // of 0.4 to 4 s (48 to 480 frames at 120 fps).
  ASSERT_FALSE(trial.boundaries.empty());
  int previous = 0;
  for (const int boundary : trial.boundaries) {
    EXPECT_GE(boundary - previous, 48) << boundary;
    EXPECT_LE(boundary - previous, 480) << boundary;
    previous = boundary;
  }
  EXPECT_GE(4579 - previous, 48);
  EXPECT_LE(4579 - previous, 480);
  // The figures are those of evaluating those boundaries against the file's labels.
  const BoundaryEvaluation expected = evaluate_boundaries(trial.boundaries, (*trials)[0], 4579, 120.0, 0.25).value();
  EXPECT_EQ(trial.evaluation.labelled, 6);  // seven segments: six boundaries
  EXPECT_EQ(trial.evaluation.detected, expected.detected);
  EXPECT_EQ(trial.evaluation.detected, static_cast<int>(trial.boundaries.size()));
  EXPECT_EQ(trial.evaluation.hits, expected.hits);
  EXPECT_DOUBLE_EQ(trial.evaluation.f1, expected.f1);
  EXPECT_EQ(trial.evaluation.false_positives, expected.false_positives);
  EXPECT_EQ(report->totals.trials, 1);
  EXPECT_EQ(report->totals.hits, expected.hits);
  EXPECT_EQ(report->totals.detected, expected.detected);
  EXPECT_DOUBLE_EQ(report->totals.precision, expected.precision);
  EXPECT_DOUBLE_EQ(report->totals.recall, expected.recall);
}

TEST_F(SegmentEvaluationTest, TrialsOfTakesNotImportedAreListedAndTheOthersTotalled) {
  const std::vector<BoundaryLabels> trials =
      labels_of(kHeader + three_segments("005_11") + three_segments("99_99") + three_segments("005_06", 443));
  ASSERT_EQ(trials.size(), 3u);
  auto report = evaluate_segmentation(*library_, trials, energy(), 0.25);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_EQ(report->missing, (std::vector<std::string>{"99_99", "005_06"}));
  ASSERT_EQ(report->trials.size(), 1u);
  EXPECT_EQ(report->trials[0].take_id, dance_);
  EXPECT_EQ(report->trials[0].evaluation.labelled, 2);
  ASSERT_EQ(report->trials[0].evaluation.matches.size(), 2u);
  EXPECT_EQ(report->trials[0].evaluation.matches[0].label_frame, 100);
  EXPECT_EQ(report->trials[0].evaluation.matches[1].label_frame, 200);
  EXPECT_EQ(report->totals.trials, 1);
  EXPECT_EQ(report->totals.labelled, 2);

  // Nothing labelled of the library at all: no trial evaluated, every one listed, and no failure.
  auto none = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("99_99")), energy(), 0.25);
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_TRUE(none->trials.empty());
  EXPECT_EQ(none->missing, (std::vector<std::string>{"99_99"}));
  EXPECT_EQ(none->totals.trials, 0);
  auto empty = evaluate_segmentation(*library_, {}, energy(), 0.25);
  ASSERT_TRUE(empty.ok()) << empty.error().message;
  EXPECT_TRUE(empty->trials.empty());
  EXPECT_TRUE(empty->missing.empty());
}

TEST_F(SegmentEvaluationTest, OneTakeIsEvaluatedWithItsTrialOrTheFilesOnlyOne) {
  // The file's only trial, whatever its name.
  auto only =
      evaluate_segmentation(*library_, labels_of(kHeader + three_segments("session_7")), energy(), 0.25, dance_);
  ASSERT_TRUE(only.ok()) << only.error().message;
  ASSERT_EQ(only->trials.size(), 1u);
  EXPECT_EQ(only->trials[0].trial, "session_7");
  EXPECT_EQ(only->trials[0].take_id, dance_);
  EXPECT_EQ(only->totals.trials, 1);

  // Of several, the one named after the take; the other trials are not looked at (99_99 is not imported).
  auto named = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("99_99") + three_segments("005_11")),
                                     energy(), 0.25, dance_);
  ASSERT_TRUE(named.ok()) << named.error().message;
  ASSERT_EQ(named->trials.size(), 1u);
  EXPECT_EQ(named->trials[0].trial, "005_11");
  EXPECT_TRUE(named->missing.empty());

  auto unnamed = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("a") + three_segments("b")),
                                       energy(), 0.25, dance_);
  ASSERT_FALSE(unnamed.ok());
  EXPECT_EQ(unnamed.error().message, "labels.csv: no trial named '005_11' for take " + std::to_string(dance_));

  auto absent = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("005_11")), energy(), 0.25, 999);
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(absent.error().message, library_->path().string() + ": no take with id 999");
}

TEST_F(SegmentEvaluationTest, LabelsForAnotherLengthOrAnAmbiguousTrialFailNamingThem) {
  auto shorter = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("005_11", 250)), energy(), 0.25);
  ASSERT_FALSE(shorter.ok());
  EXPECT_EQ(shorter.error().message, "labels.csv: the labels of trial '005_11' are for a take of 250 frames, take " +
                                         std::to_string(dance_) + " (005_11.bvh) has 296");

  auto ambiguous =
      evaluate_segmentation(*library_, labels_of(kHeader + "dup,1,a,1,15\ndup,2,b,16,30\n"), energy(), 0.25);
  ASSERT_FALSE(ambiguous.ok());
  EXPECT_EQ(ambiguous.error().message.rfind("labels.csv: trial 'dup' names more than one take", 0), 0u)
      << ambiguous.error().message;

  SegmentOptions impossible = energy();
  impossible.min_length_s = 2.0;
  impossible.max_length_s = 1.0;  // shorter than twice the minimum
  auto unsegmented = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("005_11")), impossible, 0.25);
  ASSERT_FALSE(unsegmented.ok());
  EXPECT_EQ(unsegmented.error().message.rfind("take " + std::to_string(dance_) + " (005_11.bvh): ", 0), 0u)
      << unsegmented.error().message;

  auto negative = evaluate_segmentation(*library_, labels_of(kHeader + three_segments("005_11")), energy(), -0.1);
  EXPECT_FALSE(negative.ok());
}

// One take and no trials is an error: it read trials.front() of the empty list to name the file (a segmentation
// fault), found by this suite. The command cannot reach it (read_trial_labels refuses a file without a labelled
// segment); a caller of the library could.
TEST_F(SegmentEvaluationTest, OneTakeWithNoTrialsIsAnErrorNotACrash) {
  auto none = evaluate_segmentation(*library_, {}, energy(), 0.25, dance_);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().kind, ErrorKind::Invalid);
  EXPECT_EQ(none.error().message, "no trials to evaluate take " + std::to_string(dance_) + " against");
}

}  // namespace
}  // namespace mw::workflow

// The spliced evaluation set (tools/segment_sessions): made again from the shared Bandai Namco, CMU and wspr takes
// (read from ../shared/data, skipped where absent), it gives the labels stored in data/; the default method's F1 on
// it is printed and held above a floor. Issue 13 asks for 0.85; the defaults measured 0.55 (bench/
// segment_accuracy.sh), so the target is not met yet and the floor only guards against a fall.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/test_data.h"
#include "segment/evaluate.h"
#include "segment/segment.h"
#include "tools/segment_sessions/spliced_sessions.h"

namespace mw {
namespace {

std::filesystem::path shared_data() {
  return sessions::shared_data_beside(std::filesystem::path(MW_DATA_DIR).parent_path());
}

class SplicedSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::is_directory(shared_data() / "bvh/bandai-dataset1")) return;
    auto made = sessions::splice_sessions(shared_data());
    ASSERT_TRUE(made.ok()) << made.error().message;
    sessions_ = new std::vector<sessions::SplicedSession>(std::move(*made));
  }
  static void TearDownTestSuite() {
    delete sessions_;
    sessions_ = nullptr;
  }
  void SetUp() override {
    if (!sessions_) GTEST_SKIP() << "the shared takes are not at " << shared_data();
  }
  static std::vector<sessions::SplicedSession>* sessions_;
};
std::vector<sessions::SplicedSession>* SplicedSet::sessions_ = nullptr;

TEST_F(SplicedSet, IsReproducibleAndMatchesTheStoredLabels) {
  EXPECT_EQ(sessions_->size(), 24u);
  const std::string stored = mw::testing::read_data_file("segment/spliced_sessions.segments.csv");
  EXPECT_EQ(sessions::write_session_labels(*sessions_), stored);
  int mixed = 0;
  for (const sessions::SplicedSession& session : *sessions_) {
    EXPECT_DOUBLE_EQ(session.motion.frame_rate, 30.0) << session.name;
    for (size_t k = 1; k < session.parts.size(); ++k) {
      EXPECT_NE(session.parts[k].content, session.parts[k - 1].content) << session.name;
    }
    for (const sessions::SessionPart& part : session.parts) {
      if (part.source.rfind("bvh/bandai-dataset1/", 0) != 0) {
        ++mixed;
        break;
      }
    }
  }
  EXPECT_EQ(mixed, 6);  // every fourth session also has CMU or wspr clips
}

TEST_F(SplicedSet, TheDefaultMethodFindsTheBoundaries) {
  const SegmentOptions options = default_segment_options(SegmentMethod::Ppca);
  std::vector<BoundaryEvaluation> evaluations;
  for (const sessions::SplicedSession& session : *sessions_) {
    auto segmentation = segment_motion(session.skeleton, session.motion, options);
    ASSERT_TRUE(segmentation.ok()) << session.name << ": " << segmentation.error().message;
    auto evaluation = evaluate_boundaries(segmentation->boundaries, session.labels, session.motion.frame_count,
                                          session.motion.frame_rate, 0.4);
    ASSERT_TRUE(evaluation.ok()) << evaluation.error().message;
    evaluations.push_back(*evaluation);
  }
  const EvaluationTotals totals = total_evaluations(evaluations);
  std::printf("spliced set, ppca defaults: %d trials, %d labelled, %d detected, %d hits: P %.3f R %.3f F1 %.3f\n",
              totals.trials, totals.labelled, totals.detected, totals.hits, totals.precision, totals.recall, totals.f1);
  EXPECT_GE(totals.f1,
            0.55);  // measured 0.573; the target is 0.85 (not reached: docs/segmentation.md, "The spliced set")
}

}  // namespace
}  // namespace mw

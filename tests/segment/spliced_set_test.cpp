// The spliced evaluation set (tools/segment_sessions): made again from the shared Bandai Namco, CMU and wspr takes
// (read from ../shared/data, skipped where absent), it gives the labels stored in data/; the behaviour-level
// methods' F1 on it with their defaults is printed and held above a floor (bench/segment_accuracy.sh prints the
// same figures).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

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

// A method's defaults over the 24 sessions, micro-averaged; prints the totals.
EvaluationTotals spliced_totals(const std::vector<sessions::SplicedSession>& sessions, SegmentMethod method) {
  const SegmentOptions options = default_segment_options(method);
  std::vector<BoundaryEvaluation> evaluations;
  for (const sessions::SplicedSession& session : sessions) {
    auto segmentation = segment_motion(session.skeleton, session.motion, options);
    EXPECT_TRUE(segmentation.ok()) << session.name << ": " << segmentation.error().message;
    if (!segmentation.ok()) return {};
    auto evaluation = evaluate_boundaries(segmentation->boundaries, session.labels, session.motion.frame_count,
                                          session.motion.frame_rate, 0.4);
    EXPECT_TRUE(evaluation.ok()) << evaluation.error().message;
    if (!evaluation.ok()) return {};
    evaluations.push_back(*evaluation);
  }
  const EvaluationTotals totals = total_evaluations(evaluations);
  std::printf("spliced set, %s defaults: %d trials, %d labelled, %d detected, %d hits: P %.3f R %.3f F1 %.3f\n",
              std::string(segment_method_name(method)).c_str(), totals.trials, totals.labelled, totals.detected,
              totals.hits, totals.precision, totals.recall, totals.f1);
  return totals;
}

// Issue 13's target on this set, F1 >= 0.85: met by partition (measured 0.885), not by ppca (0.573; its floor
// only guards against a fall).
TEST_F(SplicedSet, PartitionFindsTheBoundaries) {
  EXPECT_GE(spliced_totals(*sessions_, SegmentMethod::Partition).f1, 0.85);
}

TEST_F(SplicedSet, PpcaFindsSomeOfTheBoundaries) {
  EXPECT_GE(spliced_totals(*sessions_, SegmentMethod::Ppca).f1, 0.55);
}

}  // namespace
}  // namespace mw

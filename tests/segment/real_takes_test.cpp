// The methods on the real takes in data/: the CMU 86_01 figure against its labels, the fine level on the CMU
// subject 5 dance takes, and the unit lengths on every dance take with the default parameters.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/test_data.h"
#include "segment/evaluate.h"
#include "segment/segment.h"

namespace mw {
namespace {

using mw::testing::data_path;

ParsedMotion read(const std::string& relative) {
  auto parsed = read_skeleton_motion(data_path(relative));
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  return parsed.ok() ? std::move(*parsed) : ParsedMotion{};
}

// 86_01 against its label bands with a method's defaults; prints the matches and returns F1.
double cmu86_01_f1(SegmentMethod method) {
  const ParsedMotion take = read("amc/cmu86/86_01.amc");
  const SegmentOptions options = default_segment_options(method);
  auto segmentation = segment_motion(take.skeleton, take.motion, options);
  EXPECT_TRUE(segmentation.ok()) << segmentation.error().message;
  auto labels = read_boundary_labels(data_path("amc/cmu86/86_01.segments.csv"));
  EXPECT_TRUE(labels.ok()) << labels.error().message;
  if (!segmentation.ok() || !labels.ok()) return 0.0;
  auto score =
      evaluate_boundaries(segmentation->boundaries, *labels, take.motion.frame_count, take.motion.frame_rate, 0.5);
  EXPECT_TRUE(score.ok()) << score.error().message;
  if (!score.ok()) return 0.0;
  std::printf("CMU 86_01, %s\n", to_json(options).c_str());
  for (const BoundaryMatch& match : score->matches) {
    std::printf("  label %4d band %4d-%4d: %s\n", match.label_frame, match.band_lo, match.band_hi,
                match.detected_frame ? ("detected " + std::to_string(*match.detected_frame)).c_str() : "missed");
  }
  for (int frame : score->false_positives) std::printf("  false boundary %d\n", frame);
  std::printf("  precision %.3f recall %.3f F1 %.3f (%d hits, %d detected, %d labelled)\n", score->precision,
              score->recall, score->f1, score->hits, score->detected, score->labelled);
  return score->f1;
}

TEST(SegmentRealTakes, Cmu86_01PpcaAgainstTheLabelBands) {
  EXPECT_GE(cmu86_01_f1(SegmentMethod::Ppca), 0.90);  // issue 13: at least 0.90 with the defaults
}

// Issue 13: at least 0.90 with the defaults (measured 1.000: 6 of 6, docs/segmentation.md).
TEST(SegmentRealTakes, Cmu86_01PartitionAgainstTheLabelBands) {
  EXPECT_GE(cmu86_01_f1(SegmentMethod::Partition), 0.90);
}

TEST(SegmentRealTakes, FineLevelOnCmuSubject5Dances) {
  const SegmentOptions options = default_segment_options(SegmentMethod::Energy);
  for (const char* name : {"005_02", "005_06", "005_11"}) {
    const ParsedMotion take = read(std::string("bvh/cmu05/") + name + ".bvh");
    auto segmentation = segment_motion(take.skeleton, take.motion, options);
    ASSERT_TRUE(segmentation.ok()) << segmentation.error().message;
    const auto units = segmentation->units(take.motion.frame_count);
    std::printf("CMU %s (%.2f s): %zu units, mean %.2f s; boundaries at", name, take.motion.duration_s(), units.size(),
                take.motion.duration_s() / static_cast<double>(units.size()));
    for (int b : segmentation->boundaries) std::printf(" %.2f", b / take.motion.frame_rate);
    std::printf(" s\n");
    EXPECT_GE(units.size(), 2u) << name;
  }
}

// The defaults behave on every dance take: no fragment shorter than the minimum, no unit longer than the maximum.
TEST(SegmentRealTakes, DefaultsKeepUnitsWithinTheLengths) {
  const char* takes[] = {"bvh/cmu05/005_02.bvh",
                         "bvh/cmu05/005_06.bvh",
                         "bvh/cmu05/005_11.bvh",
                         "bvh/cmu131/131_03.bvh",
                         "amc/hdm05/HDM_bd_03-03_01_120.amc",
                         "amc/cmu86/86_01.amc"};
  for (const char* path : takes) {
    const ParsedMotion take = read(path);
    for (SegmentMethod method : {SegmentMethod::Energy, SegmentMethod::Ppca, SegmentMethod::Partition}) {
      const SegmentOptions options = default_segment_options(method);
      auto segmentation = segment_motion(take.skeleton, take.motion, options);
      ASSERT_TRUE(segmentation.ok()) << path << ": " << segmentation.error().message;
      const auto units = segmentation->units(take.motion.frame_count);
      const double rate = take.motion.frame_rate;
      for (const SegmentUnit& unit : units) {
        const double length_s = (unit.end_frame - unit.begin_frame) / rate;
        if (units.size() > 1) {
          EXPECT_GE(length_s, options.min_length_s - 1e-9) << path << " " << unit.begin_frame;
        }
        EXPECT_LE(length_s, options.max_length_s + 1e-9) << path << " " << unit.begin_frame;
      }
      // Segmenting again gives the same units.
      auto again = segment_motion(take.skeleton, take.motion, options);
      ASSERT_TRUE(again.ok());
      EXPECT_EQ(again->boundaries, segmentation->boundaries) << path;
    }
  }
}

}  // namespace
}  // namespace mw

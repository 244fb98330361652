// Retrieval across styles: the measures, the labelled folder reader, the target on the Bandai Namco takes (read
// from ../shared/data, never copied; skipped where absent) and the ranking on 86_01's labelled segments in data/.
#include "index/clip_retrieval.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "index/index_test_support.h"
#include "motion/motion_ops.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using mw::testing::read_data_motion;
using mw::testing::scratch_dir;

fs::path bandai_folder() {
  return fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data/bvh/bandai-dataset1";
}

// The clip-search options before retrieval across styles was measured.
ClipRetrievalConfig previous_defaults() {
  ClipRetrievalConfig config;
  config.clip.max_speed_ratio = 1.5;
  config.clip.seed_takes_per_anchor = 0;
  config.clip.still_end_fraction = 0.0;
  config.clip.active_limb_exponent = 0.0;
  return config;
}

TEST(RetrievalMeasures, PrecisionAtFiveAndAveragePrecision) {
  // Relevant at ranks 1, 3 and 6 of 3 relevant: P@5 = 2 / min(5, 3); AP = (1/1 + 2/3 + 3/6) / 3.
  const std::vector<bool> ranked = {true, false, true, false, false, true};
  EXPECT_DOUBLE_EQ(retrieval_precision_at(ranked, 3, 5), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(retrieval_average_precision(ranked, 3), (1.0 + 2.0 / 3.0 + 0.5) / 3.0);
  // One relevant item, found second: P@5 is 1 (it is within the first five), AP is 1/2.
  EXPECT_DOUBLE_EQ(retrieval_precision_at({false, true}, 1, 5), 1.0);
  EXPECT_DOUBLE_EQ(retrieval_average_precision({false, true}, 1), 0.5);
  // A relevant item never ranked counts as missed.
  EXPECT_DOUBLE_EQ(retrieval_average_precision({true}, 2), 0.5);
  EXPECT_DOUBLE_EQ(retrieval_precision_at({}, 2, 5), 0.0);
}

TEST(LabelledTakes, AFileWithoutItsLabelIsNamed) {
  const fs::path dir = scratch_dir("labelled");
  fs::copy_file(fs::path(MW_DATA_DIR) / "bvh/cmu131/131_03.bvh", dir / "a.bvh");
  auto missing = read_labelled_takes(dir);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("a.json"), std::string::npos) << missing.error().message;
  std::ofstream(dir / "a.json") << R"({"style": 1})";
  auto no_content = read_labelled_takes(dir);
  ASSERT_FALSE(no_content.ok());
  EXPECT_NE(no_content.error().message.find("\"content\""), std::string::npos) << no_content.error().message;
  std::ofstream(dir / "a.json") << R"({"content": 6, "style": 1})";
  auto read = read_labelled_takes(dir);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->size(), 1u);
  EXPECT_EQ(read->front().label, "6");
  EXPECT_FALSE(read_labelled_takes(dir / "absent").ok());
}

// The issue's target: precision@5 and mean average precision >= 0.85 over "same content, other take" on the
// Bandai Namco takes.
TEST(ClipRetrieval, FindsTheSameActionInOtherStylesOnTheBandaiTakes) {
  if (!fs::is_directory(bandai_folder()))
    GTEST_SKIP() << "shared Bandai Namco takes not present at " << bandai_folder();
  auto takes = read_labelled_takes(bandai_folder());
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  auto scores = evaluate_clip_retrieval(*takes, {});
  ASSERT_TRUE(scores.ok()) << scores.error().message;
  std::printf("Bandai: %zu queries, precision@5 %.3f, mAP %.3f\n", scores->queries.size(), scores->precision_at_5,
              scores->mean_average_precision);
  EXPECT_EQ(scores->queries.size(), 23u);
  EXPECT_GE(scores->precision_at_5, 0.85);
  EXPECT_GE(scores->mean_average_precision, 0.85);
  // Every bow finds every other bow somewhere in its ranking: none is left with no match at all (before the
  // verification's start rule, most bows' queries left one to eleven).
  for (const ClipRetrievalQuery& query : scores->queries) {
    if (query.relevant == 14) {
      EXPECT_TRUE(query.never_ranked.empty()) << query.name;
    }
  }
  auto previous = evaluate_clip_retrieval(*takes, previous_defaults());
  ASSERT_TRUE(previous.ok());
  EXPECT_GT(scores->mean_average_precision, previous->mean_average_precision + 0.2);
}

// 86_01's seven labelled segments (data/amc/cmu86/86_01.segments.csv) as takes: three walks, two punches, a jump and
// a leg kick. Each walk and punch is asked for the others of its label.
std::vector<LabelledTake> segments_of_86_01() {
  const ParsedMotion whole = read_data_motion("amc/cmu86/86_01.amc");
  const struct {
    const char* label;
    int begin, end;  // 0-based, half-open
  } kSegments[] = {{"walk", 0, 550},     {"jump", 550, 1150},      {"walk", 1150, 1980}, {"punch", 1980, 2500},
                   {"walk", 2500, 3200}, {"leg_kick", 3200, 4065}, {"punch", 4065, 4579}};
  std::vector<LabelledTake> takes;
  for (const auto& segment : kSegments) {
    ParsedMotion part = whole;
    auto frames = extract_frames(whole.motion, segment.begin, segment.end);
    EXPECT_TRUE(frames.ok());
    if (!frames.ok()) return {};
    part.motion = std::move(*frames);
    takes.push_back({std::string(segment.label) + "@" + std::to_string(segment.begin), segment.label, std::move(part)});
  }
  return takes;
}

TEST(ClipRetrieval, FindsTheOtherWalksAndPunchesOf86_01) {
  const std::vector<LabelledTake> takes = segments_of_86_01();
  ASSERT_EQ(takes.size(), 7u);
  auto scores = evaluate_clip_retrieval(takes, {});
  ASSERT_TRUE(scores.ok()) << scores.error().message;
  auto previous = evaluate_clip_retrieval(takes, previous_defaults());
  ASSERT_TRUE(previous.ok()) << previous.error().message;
  std::printf("86_01 segments: precision@5 %.3f, mAP %.3f (previous defaults %.3f, %.3f)\n", scores->precision_at_5,
              scores->mean_average_precision, previous->precision_at_5, previous->mean_average_precision);
  for (const ClipRetrievalQuery& query : scores->queries) {
    std::printf("  %s:", query.name.c_str());
    for (const std::string& name : query.top) std::printf(" %s", name.c_str());
    std::printf("\n");
  }
  ASSERT_EQ(scores->queries.size(), 5u);
  EXPECT_GE(scores->mean_average_precision, previous->mean_average_precision);
  // Every walk finds both other walks before anything else.
  for (const ClipRetrievalQuery& query : scores->queries) {
    if (query.label != "walk") continue;
    EXPECT_DOUBLE_EQ(query.average_precision, 1.0) << query.name;
  }
}

}  // namespace
}  // namespace mw

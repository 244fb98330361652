#include "laban/query.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "laban/generate.h"
#include "laban/score_file.h"

namespace mw {
namespace {

namespace fs = std::filesystem;

TEST(QueryParse, TermsStepsAndGroups) {
  const Result<Query> query = parse_query("arm.right:forward:high & support.left:place then head:*:low");
  ASSERT_TRUE(query.ok()) << query.error().message;
  ASSERT_EQ(query->steps.size(), 2u);
  ASSERT_EQ(query->steps[0].size(), 2u);
  EXPECT_EQ(query->steps[0][0].parts, (std::vector<BodyPart>{BodyPart::ArmUpperRight, BodyPart::ArmLowerRight}));
  EXPECT_EQ(query->steps[0][0].level, Level::High);
  EXPECT_EQ(query->steps[0][1].parts, (std::vector<BodyPart>{BodyPart::SupportLeft}));
  EXPECT_FALSE(query->steps[0][1].level.has_value());
  EXPECT_FALSE(query->steps[1][0].direction.has_value());
  EXPECT_EQ(query->steps[1][0].column, 50);
}

TEST(QueryParse, ErrorsPointAtTheOffendingToken) {
  struct Case {
    const char* text;
    const char* message_start;
  };
  const Case cases[] = {
      {"arm.right:fwd", "query:1:11: unknown direction 'fwd'"},
      {"arm.right:forward:hi", "query:1:19: unknown level 'hi'"},
      {"elbow:forward", "query:1:1: unknown body part 'elbow'"},
      {"head:place &", "query:1:13: expected a body part, got the end of the query"},
      {"head place", "query:1:6: expected ':' and a direction after 'head'"},
      {"head:place head:place", "query:1:12: expected '&', 'then' or the end of the query, got 'head'"},
      {"head:place | arm:left", "query:1:12: unexpected character '|'"},
      {"", "query:1:1: empty query"},
  };
  for (const Case& c : cases) {
    const Result<Query> query = parse_query(c.text);
    ASSERT_FALSE(query.ok()) << c.text;
    EXPECT_EQ(query.error().message.rfind(c.message_start, 0), 0u) << c.text << " -> " << query.error().message;
  }
}

Score scripted() {
  Score score;
  score.symbols = {{BodyPart::ArmUpperRight, Direction::Forward, Level::High, 1.0, 1.0},
                   {BodyPart::ArmUpperRight, Direction::Place, Level::Low, 2.0, 2.0},
                   {BodyPart::SupportLeft, Direction::Place, Level::Middle, 0.0, 1.5},
                   {BodyPart::Head, Direction::Left, Level::Middle, 3.5, 0.5}};
  return score;
}

TEST(QueryMatch, ConjunctionIsTheOverlap) {
  const Result<Query> query = parse_query("arm.right:forward:high & support.left:place");
  ASSERT_TRUE(query.ok());
  const std::vector<QueryMatch> matches = match_query(*query, scripted());
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_DOUBLE_EQ(matches[0].begin_s, 1.0);
  EXPECT_DOUBLE_EQ(matches[0].end_s, 1.5);
}

TEST(QueryMatch, ThenNeedsTheNextStepWithinTheGap) {
  const Result<Query> query = parse_query("arm.upper.right:forward:high then head:left");
  ASSERT_TRUE(query.ok());
  // Forward-high ends at 2 s, the head moves at 3.5 s: a gap of 1.5 s.
  EXPECT_TRUE(match_query(*query, scripted()).empty());
  const std::vector<QueryMatch> matches = match_query(*query, scripted(), LabanQueryOptions{2.0});
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_DOUBLE_EQ(matches[0].begin_s, 1.0);
  EXPECT_DOUBLE_EQ(matches[0].end_s, 4.0);
  EXPECT_DOUBLE_EQ(matches[0].gap_s, 1.5);
}

// A small library from data/: LabanotationSuite's gesture library and scores generated from the captures.
std::vector<Score> library() {
  std::vector<Score> scores;
  const fs::path suite = fs::path(MW_DATA_DIR) / "laban" / "labanotationsuite";
  for (const char* name : {"hello.json", "wave happily.json", "nod.json", "think d high l.json"}) {
    Result<Score> score = read_score_file(suite / "library" / name);
    EXPECT_TRUE(score.ok());
    if (score.ok()) scores.push_back(std::move(*score));
  }
  for (const char* name : {"Ges01_wavehand.csv", "Ges02_balancinghands.csv", "Ges03_drawlines.csv"}) {
    Result<PositionCapture> capture = read_kinect_csv_file(suite / "kinect" / name);
    EXPECT_TRUE(capture.ok());
    Result<Score> score = generate_score(*capture);
    EXPECT_TRUE(score.ok());
    if (score.ok()) scores.push_back(std::move(*score));
  }
  return scores;
}

TEST(QueryMatch, ResultsOnALibraryFromData) {
  const std::vector<Score> scores = library();
  ASSERT_EQ(scores.size(), 7u);
  // The wave: the right upper arm raised to the right, then lifted to place high.
  const Result<Query> wave = parse_query("arm.upper.right:right:high then arm.upper.right:place:high");
  ASSERT_TRUE(wave.ok());
  const std::vector<QueryMatch> matches = match_query(*wave, std::span<const Score>(scores));
  ASSERT_FALSE(matches.empty());
  bool in_wavehand = false;
  for (const QueryMatch& m : matches) {
    EXPECT_LT(m.begin_s, m.end_s);
    in_wavehand |= m.score == 4;
  }
  EXPECT_TRUE(in_wavehand);
  // Best first: no match ranks after one with a larger gap.
  for (size_t i = 1; i < matches.size(); ++i) EXPECT_LE(matches[i - 1].gap_s, matches[i].gap_s);
  // Nobody in this library stands on the left foot stepping backward.
  const Result<Query> none = parse_query("support.left:backward");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(match_query(*none, std::span<const Score>(scores)).empty());
  // Both arms hanging happens in every generated score (they start and end at rest).
  const Result<Query> rest = parse_query("arm.upper.left:place:low & arm.upper.right:place:low");
  ASSERT_TRUE(rest.ok());
  std::vector<bool> seen(scores.size(), false);
  for (const QueryMatch& m : match_query(*rest, std::span<const Score>(scores))) seen[m.score] = true;
  EXPECT_TRUE(seen[4] && seen[5] && seen[6]);
}

}  // namespace
}  // namespace mw

#include "laban/splice.h"

#include <gtest/gtest.h>

#include <numbers>

namespace mw {
namespace {

Score two_symbols() {
  Score score;
  score.title = "a";
  score.symbols = {{BodyPart::ArmUpperLeft, Direction::Forward, Level::High, 0.0, 2.0},
                   {BodyPart::ArmUpperLeft, Direction::Left, Level::Low, 2.0, 1.0}};
  score.turns = {{TurnDirection::Right, std::numbers::pi, 1.0, 2.0}};  // a half turn
  return score;
}

TEST(Splice, CutSplitsASymbolCrossingTheCut) {
  const auto [before, after] = cut_score(two_symbols(), 1.5);
  ASSERT_EQ(before.symbols.size(), 1u);
  EXPECT_DOUBLE_EQ(before.symbols[0].duration_s, 1.5);
  ASSERT_EQ(after.symbols.size(), 2u);
  EXPECT_DOUBLE_EQ(after.symbols[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(after.symbols[0].duration_s, 0.5);
  EXPECT_DOUBLE_EQ(after.symbols[1].start_s, 0.5);
  // The half turn from 1 to 3 s is shared by its time, as notated amounts: an eighth before, three eighths after.
  ASSERT_EQ(before.turns.size(), 1u);
  EXPECT_DOUBLE_EQ(before.turns[0].angle_rad, std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(after.turns[0].angle_rad, 3 * std::numbers::pi / 4);
  EXPECT_TRUE(validate_score(before).ok());
  EXPECT_TRUE(validate_score(after).ok());
}

TEST(Splice, ACutTurnKeepsANotatedAmountOrGoes) {
  Score score;
  score.turns = {{TurnDirection::Left, std::numbers::pi / 2, 0.0, 1.0}};  // a quarter turn over 1 s
  // 0.7 of it is 63 degrees: written as an eighth (45), never as "63.00 degrees"; 0.1 of it (9 degrees) is no turn.
  const Score most = trim_score(score, 0.0, 0.7);
  ASSERT_EQ(most.turns.size(), 1u);
  EXPECT_DOUBLE_EQ(most.turns[0].angle_rad, std::numbers::pi / 4);
  EXPECT_TRUE(trim_score(score, 0.9, 2.0).turns.empty());
}

TEST(Splice, JoinMergesTouchingIdenticalSymbols) {
  const auto [before, after] = cut_score(two_symbols(), 1.5);
  const Score joined = join_scores(before, after, 1.5);
  EXPECT_EQ(joined.symbols, two_symbols().symbols);  // cut and join give back the score
  ASSERT_EQ(joined.turns.size(), 2u);                // two turn signs stay two
  EXPECT_EQ(joined.title, "a");
}

TEST(Splice, ShiftMovesAndClipsAtZero) {
  const Score later = shift_score(two_symbols(), 1.0);
  EXPECT_DOUBLE_EQ(later.symbols[0].start_s, 1.0);
  EXPECT_DOUBLE_EQ(later.turns[0].start_s, 2.0);
  const Score earlier = shift_score(two_symbols(), -2.5);
  ASSERT_EQ(earlier.symbols.size(), 1u);
  EXPECT_DOUBLE_EQ(earlier.symbols[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(earlier.symbols[0].duration_s, 0.5);
  EXPECT_EQ(earlier.symbols[0].direction, Direction::Left);
}

TEST(Splice, MergeAdjacentLeavesDifferentOrSeparatedSymbols) {
  Score score;
  score.symbols = {{BodyPart::Head, Direction::Place, Level::High, 0.0, 1.0},
                   {BodyPart::Head, Direction::Place, Level::High, 1.0, 1.0},
                   {BodyPart::Head, Direction::Place, Level::High, 2.5, 1.0},
                   {BodyPart::Head, Direction::Place, Level::Low, 3.5, 1.0}};
  merge_adjacent_symbols(score);
  ASSERT_EQ(score.symbols.size(), 3u);
  EXPECT_DOUBLE_EQ(score.symbols[0].duration_s, 2.0);
}

}  // namespace
}  // namespace mw

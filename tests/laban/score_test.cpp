#include "laban/score.h"

#include <gtest/gtest.h>

namespace mw {
namespace {

TEST(Score, NamesRoundTripForEveryPartDirectionAndLevel) {
  for (BodyPart part : all_body_parts()) EXPECT_EQ(*parse_body_part(body_part_name(part)), part);
  for (int d = 0; d < kDirectionCount; ++d) {
    EXPECT_EQ(*parse_direction(direction_name(static_cast<Direction>(d))), static_cast<Direction>(d));
  }
  for (Level level : {Level::High, Level::Middle, Level::Low}) EXPECT_EQ(*parse_level(level_name(level)), level);
  for (TurnSupport support : {TurnSupport::Both, TurnSupport::Left, TurnSupport::Right, TurnSupport::Air}) {
    EXPECT_EQ(*parse_turn_support(turn_support_name(support)), support);
  }
  EXPECT_EQ(*parse_body_part("arm.left"), BodyPart::ArmUpperLeft);
  EXPECT_EQ(*parse_level("mid"), Level::Middle);
  EXPECT_EQ(staff_order().size(), static_cast<size_t>(kBodyPartCount));
}

TEST(Score, ParseErrorsListTheAcceptedNames) {
  EXPECT_EQ(parse_direction("up").error().message,
            "unknown direction 'up': expected place, forward, backward, left, right, left-forward, right-forward, "
            "left-backward or right-backward");
  EXPECT_EQ(parse_level("top").error().message, "unknown level 'top': expected high, middle or low");
  EXPECT_EQ(parse_turn_support("hands").error().message,
            "unknown turn support 'hands': expected both, left, right or air");
  const std::string part = parse_body_part("tail").error().message;
  EXPECT_EQ(part.rfind("unknown body part 'tail': expected support.left, support.right, ", 0), 0u) << part;
  EXPECT_NE(part.find(", arm.lower.right or head"), std::string::npos) << part;
}

TEST(Score, MirroredSwapsSidesAndKeepsTheHead) {
  EXPECT_EQ(mirrored(BodyPart::ArmUpperLeft), BodyPart::ArmUpperRight);
  EXPECT_EQ(mirrored(BodyPart::SupportRight), BodyPart::SupportLeft);
  EXPECT_EQ(mirrored(BodyPart::Head), BodyPart::Head);
  for (BodyPart part : all_body_parts()) {
    if (part != BodyPart::Head) {
      EXPECT_NE(is_left(part), is_left(mirrored(part)));
    }
  }
}

TEST(Score, ValidationNamesTheOverlappingSymbol) {
  Score score;
  score.symbols = {{BodyPart::ArmUpperLeft, Direction::Forward, Level::High, 0.0, 1.0},
                   {BodyPart::ArmUpperLeft, Direction::Left, Level::Low, 0.5, 1.0},
                   {BodyPart::ArmUpperRight, Direction::Left, Level::Low, 0.5, 1.0}};
  const Status status = validate_score(score);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("arm.upper.left left low at 0.500 s"), std::string::npos)
      << status.error().message;
  score.symbols[1].start_s = 1.0;  // touching is fine
  EXPECT_TRUE(validate_score(score).ok());
}

TEST(Score, ValidationRejectsNonPositiveDurationsAndBadMeter) {
  Score score;
  score.symbols = {{BodyPart::Head, Direction::Place, Level::High, 2.0, 0.0}};
  const Status zero = validate_score(score);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.error().message.find("head place high at 2.000 s"), std::string::npos);
  score.symbols[0].duration_s = 0.5;
  score.beats_per_bar = 0;
  EXPECT_FALSE(validate_score(score).ok());
  score.beats_per_bar = 3;
  score.turns = {{TurnDirection::Left, 0.0, 0.0, 1.0}};
  EXPECT_FALSE(validate_score(score).ok());
}

TEST(Score, SymbolAtAndLastSymbolStartingBy) {
  Score score;
  score.symbols = {{BodyPart::Head, Direction::Forward, Level::Middle, 0.0, 1.0},
                   {BodyPart::Head, Direction::Left, Level::Middle, 2.0, 1.0}};
  ASSERT_NE(score.symbol_at(BodyPart::Head, 0.5), nullptr);
  EXPECT_EQ(score.symbol_at(BodyPart::Head, 1.5), nullptr);  // a gap
  EXPECT_EQ(score.last_symbol_starting_by(BodyPart::Head, 1.5)->direction, Direction::Forward);
  EXPECT_EQ(score.last_symbol_starting_by(BodyPart::Head, 2.0)->direction, Direction::Left);
  EXPECT_EQ(score.last_symbol_starting_by(BodyPart::ArmUpperLeft, 2.0), nullptr);
  EXPECT_DOUBLE_EQ(score.duration_s(), 3.0);
}

}  // namespace
}  // namespace mw

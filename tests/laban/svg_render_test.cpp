#include "laban/svg_render.h"

#include <gtest/gtest.h>

#include <numbers>

#include "laban/score_file.h"

namespace mw {
namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Every opened element is closed, in order (the SVG we write has no text content with '<').
bool well_formed(const std::string& svg) {
  std::vector<std::string> open;
  size_t at = 0;
  while ((at = svg.find('<', at)) != std::string::npos) {
    const size_t end = svg.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = svg.substr(at + 1, end - at - 1);
    at = end;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag.back() == '/') continue;
    const std::string name = tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" \n", 0) - (tag[0] == '/' ? 1 : 0));
    if (tag[0] == '/') {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    } else {
      open.push_back(name);
    }
  }
  return open.empty();
}

TEST(SvgRender, OneShapePerSymbolAndTurn) {
  const Result<Score> score =
      read_score_file(std::string(MW_DATA_DIR) + "/laban/labanotationsuite/library/beat rotate.json");
  ASSERT_TRUE(score.ok());
  const std::string svg = render_svg(*score);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<g class=\"symbol\""), score->symbols.size());
  EXPECT_EQ(count(svg, "<g class=\"turn\""), score->turns.size());
  // Three staff lines and at least the opening bar line.
  const size_t staff = svg.find("<g class=\"staff\"");
  ASSERT_NE(staff, std::string::npos);
  EXPECT_GE(count(svg, "class=\"bar\""), 1u);
  EXPECT_NE(svg.find("class=\"title\""), std::string::npos);
  // Column labels are words, not abbreviations.
  EXPECT_NE(svg.find(">L upper arm</text>"), std::string::npos);
  EXPECT_NE(svg.find(">R forearm</text>"), std::string::npos);
  EXPECT_EQ(svg.find("farm<"), std::string::npos);
}

TEST(SvgRender, ALongTakeIsColumnsOfEightBarsWithBarNumbersLeftOfTheStaff) {
  Score score;  // 4/4 at 120 bpm: a bar is 2 s; 40 s is 20 bars, three columns of 8
  for (int i = 0; i < 40; ++i) score.symbols.push_back({BodyPart::Head, Direction::Forward, Level::Low, i * 1.0, 1.0});
  RenderSummary summary;
  const std::string svg = render_svg(score, {}, &summary);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_EQ(summary.columns, 3);
  EXPECT_EQ(count(svg, "<g class=\"staff\""), 3u);
  EXPECT_EQ(summary.symbols, 40);
  // Bar numbers 1 to 19 (bar 0 is the double line, 20 the end), each left of its staff's first column.
  EXPECT_EQ(count(svg, "class=\"bar-number\""), 19u);
  // The page is as tall as 8 bars, not as the take.
  const size_t h = svg.find("height=\"");
  EXPECT_LT(std::stod(svg.substr(h + 8)), 16 * 60.0 + 200);
  // A symbol across a column's end is drawn in both columns: one more piece than symbols.
  score.symbols = {{BodyPart::Head, Direction::Forward, Level::Low, 15.0, 2.0}};
  const std::string across = render_svg(score, {}, &summary);
  EXPECT_EQ(count(across, "<g class=\"symbol\""), 2u);
  EXPECT_EQ(summary.symbols, 1);
}

TEST(SvgRender, TurnSignsStandInTheTurningFootsColumnClearOfSteps) {
  Score score;
  score.symbols = {{BodyPart::SupportRight, Direction::Place, Level::High, 0.0, 0.5}};
  score.turns = {{TurnDirection::Right, std::numbers::pi * 2, 0.0, 1.5, TurnSupport::Right}};
  const std::string svg = render_svg(score);
  EXPECT_NE(svg.find("data-support=\"right\""), std::string::npos);
  EXPECT_NE(svg.find(">1</text>"), std::string::npos);  // a whole turn
  // The sign starts where the step ends (0.5 s at 60 px/s: 30 px above the step's bottom).
  const size_t step = svg.find("<g class=\"symbol\"");
  const size_t turn = svg.find("<g class=\"turn\"");
  ASSERT_NE(step, std::string::npos);
  ASSERT_NE(turn, std::string::npos);
  auto first_y = [&](size_t at) {
    const size_t p = svg.find("points=\"", at) + 8;
    const size_t comma = svg.find(',', p);
    return std::stod(svg.substr(comma + 1));
  };
  EXPECT_LT(first_y(turn), first_y(step));  // above, not on top of it
}

TEST(SvgRender, ShadingFollowsTheLevel) {
  Score score;
  score.symbols = {{BodyPart::ArmUpperRight, Direction::Forward, Level::High, 0.0, 1.0},
                   {BodyPart::ArmUpperRight, Direction::Left, Level::Middle, 1.0, 1.0},
                   {BodyPart::ArmUpperRight, Direction::Place, Level::Low, 2.0, 1.0}};
  const std::string svg = render_svg(score);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_EQ(count(svg, "fill=\"url(#hatch)\""), 1u);  // high: hatched
  EXPECT_EQ(count(svg, "<circle"), 1u);               // middle: a dot
  EXPECT_EQ(count(svg, "<polygon points=") - 0, 3u);
  EXPECT_NE(svg.find("data-level=\"low\" data-start-s=\"2\" data-duration-s=\"1\"><polygon points=\""),
            std::string::npos);
}

TEST(SvgRender, TimeRangeKeepsOnlyTheSymbolsInIt) {
  Score score;
  for (int i = 0; i < 10; ++i) score.symbols.push_back({BodyPart::Head, Direction::Forward, Level::Low, i * 1.0, 1.0});
  RenderOptions options;
  options.from_s = 2.5;
  options.to_s = 5.0;
  RenderSummary summary;
  const std::string svg = render_svg(score, options, &summary);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_EQ(count(svg, "<g class=\"symbol\""), 3u);  // [2,3) clipped, [3,4), [4,5)
  EXPECT_EQ(summary.symbols, 3);                     // counted as drawn, not the score's 10
  options.from_s = 100;
  options.to_s = 110;
  render_svg(score, options, &summary);
  EXPECT_EQ(summary.symbols, 0);
}

}  // namespace
}  // namespace mw

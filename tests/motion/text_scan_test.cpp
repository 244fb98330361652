#include "motion/text_scan.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mw {
namespace {

TEST(TextScan, ExtensionTrimAndCase) {
  EXPECT_EQ(lower_extension("takes/Walk.BVH"), ".bvh");
  EXPECT_EQ(lower_extension("notes"), "");
  EXPECT_EQ(trim(" \t path.bvh \r\n"), "path.bvh");
  EXPECT_EQ(trim(" \t\r\n"), "");
  EXPECT_TRUE(iequals("Dance", "dANCE"));
  EXPECT_FALSE(iequals("dance", "dances"));
  EXPECT_EQ(to_lower_ascii("Path,DANCE \xC3\x89"), "path,dance \xC3\x89");  // only ASCII letters change
}

TEST(TextScan, TextPositionCountsLinesAndBytes) {
  const std::string text = "HIERARCHY\nROOT Hips\r\n  OFFSET x\n";
  EXPECT_EQ(text_position(text, 0).line, 1);
  EXPECT_EQ(text_position(text, 0).column, 1);
  const size_t x = text.find('x');
  EXPECT_EQ(text_position(text, x).line, 3);
  EXPECT_EQ(text_position(text, x).column, 10);
  EXPECT_EQ(text_position(text, text.find('\r')).column, 10);  // the CR is a byte of line 2
  // Past the end: the end of the text, after its last '\n'.
  EXPECT_EQ(text_position(text, 1000).line, 4);
  EXPECT_EQ(text_position(text, 1000).column, 1);
}

TEST(LineCursor, SplitsLinesKeepingCarriageReturns) {
  std::vector<std::string> lines;
  std::vector<int> numbers;
  std::vector<size_t> offsets;
  LineCursor cursor("a,b\r\n\nlast");
  EXPECT_EQ(cursor.line_number(), 0);
  std::string_view line;
  while (cursor.next(line)) {
    lines.emplace_back(line);
    numbers.push_back(cursor.line_number());
    offsets.push_back(cursor.line_offset());
  }
  EXPECT_EQ(lines, (std::vector<std::string>{"a,b\r", "", "last"}));
  EXPECT_EQ(numbers, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(offsets, (std::vector<size_t>{0, 5, 6}));
  EXPECT_FALSE(cursor.next(line));
}

TEST(LineCursor, AFinalNewlineStartsNoLine) {
  int count = 0;
  std::string_view line;
  for (LineCursor cursor("one\ntwo\n"); cursor.next(line);) ++count;
  EXPECT_EQ(count, 2);
  LineCursor empty("");
  EXPECT_FALSE(empty.next(line));
}

TEST(TextScan, JoinTextPutsTheSeparatorBetweenItemsOnly) {
  EXPECT_EQ(join_text({}, ", "), "");
  EXPECT_EQ(join_text({"solo"}, ", "), "solo");
  EXPECT_EQ(join_text({"a", "", "b"}, " + "), "a +  + b");  // an empty item keeps its place
}

TEST(TextScan, FormatFixedRoundsToTheDigitsAsked) {
  EXPECT_EQ(format_fixed(1.23456, 2), "1.23");
  EXPECT_EQ(format_fixed(2.5, 0), "2");  // round half to even, as printf does
  EXPECT_EQ(format_fixed(-0.004, 2), "-0.00");
  EXPECT_EQ(format_fixed(1e300, 1).size(), 303u);  // the whole number, not cut at a buffer's end
}

}  // namespace
}  // namespace mw

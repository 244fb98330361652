// A rendered staff as PNG (what `laban render --out staff.png` writes): a real LED score drawn, converted by
// rsvg-convert, and the picture's header read back.
#include "workflow/staff_png.h"

#include <gtest/gtest.h>

#include "common/test_data.h"
#include "laban/score_file.h"
#include "laban/svg_render.h"

namespace mw {
namespace {

uint32_t big_endian(const std::string& bytes, size_t at) {
  uint32_t value = 0;
  for (size_t i = 0; i < 4; ++i) value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

TEST(StaffPng, AStaffBecomesAPngOfItsSize) {
  auto score = read_score_file(mw::testing::data_path("laban/lbn/mw_duet_turns.lbn"));
  ASSERT_TRUE(score) << score.error().message;
  const std::string svg = render_svg(*score);
  auto png = workflow::convert_svg_to_png(svg);
  ASSERT_TRUE(png) << png.error().message;
  ASSERT_GT(png->size(), 33u);
  EXPECT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png->substr(12, 4), "IHDR");
  // The picture is as wide as the SVG says (width="N" on the root element, in pixels).
  const size_t at = svg.find("width=\"");
  ASSERT_NE(at, std::string::npos);
  const double svg_width = std::stod(svg.substr(at + 7));
  EXPECT_NEAR(static_cast<double>(big_endian(*png, 16)), svg_width, 1.0);
  EXPECT_GT(big_endian(*png, 20), 0u);
}

TEST(StaffPng, SomethingThatIsNotAnSvgIsAnErrorNotAPicture) {
  auto png = workflow::convert_svg_to_png("this is not an svg");
  ASSERT_FALSE(png);
  // One line: rsvg-convert's own first line is quoted, its others never reach the terminal.
  EXPECT_EQ(png.error().message.rfind("rsvg-convert could not convert the staff to PNG (it said: Error reading SVG", 0),
            0u)
      << png.error().message;
  EXPECT_EQ(png.error().message.find('\n'), std::string::npos) << png.error().message;
}

// cairo stops at 32,767 px a side (rsvg-convert says so in three lines after minutes of work on a long score): the
// size is checked first, from the layout alone.
TEST(StaffPng, APictureTooLargeForPngIsNamedBeforeItIsDrawn) {
  EXPECT_FALSE(workflow::png_size_problem(32767, 1000).has_value());
  EXPECT_FALSE(workflow::png_size_problem(400.5, 960).has_value());
  const auto wide = workflow::png_size_problem(32768, 1000);
  ASSERT_TRUE(wide.has_value());
  EXPECT_EQ(*wide,
            "the staff would be a 32768 x 1000 px picture; a PNG is at most 32767 px a side and 128 million "
            "pixels");
  EXPECT_TRUE(workflow::png_size_problem(20000, 20000).has_value());  // 400 million pixels
  // A real score: its page size is what render_svg writes.
  auto score = read_score_file(mw::testing::data_path("laban/lbn/mw_duet_turns.lbn"));
  ASSERT_TRUE(score) << score.error().message;
  const std::string svg = render_svg(*score);
  const StaffSize size = staff_size(*score);
  EXPECT_NEAR(std::stod(svg.substr(svg.find("width=\"") + 7)), size.width_px, 0.01);
  EXPECT_NEAR(std::stod(svg.substr(svg.find("height=\"") + 8)), size.height_px, 0.01);
}

}  // namespace
}  // namespace mw

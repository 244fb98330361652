// motion/utf8.h, the one place text is checked for UTF-8: what is refused and where, Latin-1 conversion, and cuts
// that never fall inside a character.
#include "motion/utf8.h"

#include <gtest/gtest.h>

#include "common/test_data.h"

namespace mw {
namespace {

TEST(Utf8, FindsTheFirstByteThatIsNotUtf8) {
  EXPECT_EQ(first_invalid_utf8(""), std::nullopt);
  EXPECT_EQ(first_invalid_utf8("Pirouette en dehors"), std::nullopt);
  EXPECT_EQ(first_invalid_utf8("Tanzstück, 舞踊, 💃"), std::nullopt);
  EXPECT_EQ(first_invalid_utf8("ab\x80"), 2u);                // a stray continuation byte
  EXPECT_EQ(first_invalid_utf8("ab\xC3"), 2u);                // a sequence cut short
  EXPECT_EQ(first_invalid_utf8("a\xC0\xAF"), 1u);             // an overlong '/'
  EXPECT_EQ(first_invalid_utf8("a\xED\xA0\x80"), 1u);         // a surrogate, U+D800
  EXPECT_EQ(first_invalid_utf8("\xF4\x90\x80\x80"), 0u);      // past U+10FFFF
  EXPECT_EQ(first_invalid_utf8("ok \xE2\x82\xAC \xFF"), 7u);  // the euro sign is fine, 0xFF is not
}

TEST(Utf8, ReadsLatin1AsItsCodePoints) {
  EXPECT_EQ(latin1_to_utf8("Caf\xE9"), "Café");
  EXPECT_EQ(latin1_to_utf8("plain"), "plain");
  const std::string converted = latin1_to_utf8(std::string("\x80\xA0\xFF", 3));
  EXPECT_EQ(converted, "\xC2\x80\xC2\xA0\xC3\xBF");
  EXPECT_EQ(first_invalid_utf8(converted), std::nullopt);
}

TEST(Utf8, CutsFallBetweenCharacters) {
  const std::string text = "aé舞💃";  // 1, 2, 3 and 4 bytes
  EXPECT_EQ(utf8_character_start(text, 0), 0u);
  EXPECT_EQ(utf8_character_start(text, 1), 1u);
  EXPECT_EQ(utf8_character_start(text, 2), 1u);  // inside é
  EXPECT_EQ(utf8_character_start(text, 4), 3u);  // inside 舞
  EXPECT_EQ(utf8_character_start(text, 8), 6u);  // inside 💃
  EXPECT_EQ(utf8_character_start(text, 10), 10u);
  EXPECT_EQ(utf8_character_start(text, 99), 10u);
  for (size_t cut = 0; cut <= text.size(); ++cut) {
    EXPECT_EQ(first_invalid_utf8(text.substr(0, utf8_character_start(text, cut))), std::nullopt) << cut;
  }
}

// The real LBN files are Latin-1 (LED wrote its machine's code page); converted, they are UTF-8.
TEST(Utf8, RealLbnTextIsUtf8OnceConverted) {
  const std::string bytes = mw::testing::read_data_file("laban/lbn/mw_duet_turns.lbn");
  ASSERT_FALSE(bytes.empty());
  const std::string text = first_invalid_utf8(bytes) ? latin1_to_utf8(bytes) : bytes;
  EXPECT_EQ(first_invalid_utf8(text), std::nullopt);
}

}  // namespace
}  // namespace mw

#include "laban/lbn.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "common/test_data.h"
#include "laban/native_json.h"
#include "laban/score_file.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
const fs::path kOwn = fs::path(MW_DATA_DIR) / "laban" / "lbn" / "mw_arms_support.lbn";

const Symbol* find(const Score& score, BodyPart part, double t) { return score.symbol_at(part, t); }

TEST(Lbn, OwnScoreImportsWithTheRightSymbols) {
  std::vector<std::string> warnings;
  const Result<Score> score = read_score_file(kOwn, &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  // Bars 48 px apart, 24 px to a count: two beats a bar; time from the lowest bar line, a count 0.5 s at 120 bpm.
  EXPECT_EQ(score->beats_per_bar, 2);
  ASSERT_EQ(score->symbols.size(), 10u);
  const double count = 0.5;
  auto t = [&](int y) { return (y - 48) / 24.0 * count; };

  for (BodyPart support : {BodyPart::SupportLeft, BodyPart::SupportRight}) {
    const Symbol* s = find(*score, support, t(70) + 0.01);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->direction, Direction::Place);
    EXPECT_EQ(s->level, Level::Middle);
    EXPECT_NEAR(s->start_s, t(70), 1e-9);
    EXPECT_NEAR(s->duration_s, count, 1e-9);
  }
  // An arm symbol sets both segments of the arm.
  for (BodyPart part : {BodyPart::ArmUpperRight, BodyPart::ArmLowerRight}) {
    const Symbol* s = find(*score, part, t(97) + 0.01);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->direction, Direction::Forward);
    EXPECT_EQ(s->level, Level::High);
  }
  const Symbol* left_arm = find(*score, BodyPart::ArmUpperLeft, t(97) + 0.01);
  ASSERT_NE(left_arm, nullptr);
  EXPECT_EQ(left_arm->direction, Direction::Left);
  EXPECT_EQ(left_arm->level, Level::Low);
  EXPECT_NEAR(left_arm->duration_s, 2 * count, 1e-9);
  const Symbol* leg = find(*score, BodyPart::LegUpperRight, t(121) + 0.01);
  ASSERT_NE(leg, nullptr);
  EXPECT_EQ(leg->direction, Direction::Right);
  EXPECT_EQ(leg->level, Level::Middle);
  const Symbol* step = find(*score, BodyPart::SupportLeft, t(145) + 0.01);
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->direction, Direction::LeftForward);
  EXPECT_EQ(step->level, Level::Low);
  const Symbol* back = find(*score, BodyPart::ArmLowerRight, t(145) + 0.01);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->direction, Direction::Backward);
  EXPECT_NEAR(back->duration_s, count / 2, 1e-9);

  ASSERT_EQ(score->turns.size(), 1u);
  EXPECT_EQ(score->turns[0].direction, TurnDirection::Right);
  EXPECT_EQ(score->turns[0].support, TurnSupport::Right);
  // No pin inside the turn sign: a quarter, reported with the line.
  EXPECT_DOUBLE_EQ(score->turns[0].angle_rad, std::numbers::pi / 2);
  bool reported = false;
  for (const std::string& w : warnings)
    reported |= w.find("mw_arms_support.lbn:14: turn sign with no amount") != std::string::npos;
  EXPECT_TRUE(reported);
  // The pin beside it is a mark in the right support column, not dropped.
  EXPECT_TRUE(score->unsupported.empty());
  ASSERT_EQ(score->marks.size(), 1u);
  EXPECT_EQ(score->marks[0].kind, "pin");
  EXPECT_EQ(score->marks[0].part, BodyPart::SupportRight);
}

TEST(Lbn, DuetWithCommentsTitleTurnAmountsAndEveryItemKind) {
  std::vector<std::string> warnings;
  const Result<Score> score = read_score_file(fs::path(MW_DATA_DIR) / "laban/lbn/mw_duet_turns.lbn", &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_TRUE(score->unsupported.empty());
  EXPECT_EQ(score->title, "Duet with turns");
  ASSERT_EQ(score->dancers.size(), 2u);
  // Both dancers' starting positions and steps, each in their own staff.
  EXPECT_EQ(score->symbols_of(BodyPart::SupportLeft, 0).size(), 2u);
  EXPECT_EQ(score->symbols_of(BodyPart::SupportRight, 1).size(), 2u);
  const std::vector<Symbol> back = score->symbols_of(BodyPart::SupportRight, 1);
  EXPECT_EQ(back[1].direction, Direction::Backward);
  EXPECT_EQ(back[1].level, Level::Low);
  EXPECT_EQ(score->symbols_of(BodyPart::ArmUpperLeft, 1).front().direction, Direction::Left);
  EXPECT_EQ(score->symbols_of(BodyPart::ArmUpperRight, 0).front().level, Level::High);
  // Turns: amounts from the pins inside the signs, the foot from the column.
  ASSERT_EQ(score->turns.size(), 2u);
  EXPECT_EQ(score->turns[0].dancer, 0);
  EXPECT_EQ(score->turns[0].direction, TurnDirection::Right);
  EXPECT_EQ(score->turns[0].support, TurnSupport::Right);
  EXPECT_DOUBLE_EQ(score->turns[0].angle_rad, std::numbers::pi);
  EXPECT_EQ(score->turns[1].dancer, 1);
  EXPECT_EQ(score->turns[1].direction, TurnDirection::Left);
  EXPECT_EQ(score->turns[1].support, TurnSupport::Both);
  EXPECT_DOUBLE_EQ(score->turns[1].angle_rad, 3 * std::numbers::pi / 4);
  // Every other kind is a mark; bar numbers are not (they come from the bars).
  std::map<std::string, int> kinds;
  for (const Mark& mark : score->marks) ++kinds[mark.kind];
  EXPECT_EQ(kinds, (std::map<std::string, int>{
                       {"key", 1}, {"limb", 1}, {"misc", 1}, {"path", 1}, {"pin", 1}, {"text", 1}, {"volume", 1}}));
  for (const Mark& mark : score->marks) {
    if (mark.kind == "text") {
      EXPECT_EQ(mark.text, "slowly");
    }
    if (mark.kind == "volume") {
      EXPECT_EQ(mark.part, BodyPart::SupportLeft);
    }
  }
  // Round trip through the native format keeps dancers, marks and turn feet.
  const Result<Score> back_again = read_native_json(write_native_json(*score), "x.json");
  ASSERT_TRUE(back_again.ok()) << back_again.error().message;
  EXPECT_EQ(*back_again, *score);
}

TEST(Lbn, UnknownKindsAreReportedByLine) {
  std::vector<std::string> warnings;
  const Result<Score> score = read_lbn(
      "# a comment first\nStav 0 96 12 1 1 200 B\nStav 1 170 12 1 1 200 B\nStav 2 133 48 1 1 164 L\n"
      "Zzzz 3 120 60 1 10 10 B\n",
      "odd.lbn", {}, &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  ASSERT_EQ(score->unsupported.size(), 1u);
  EXPECT_EQ(score->unsupported[0].source, "odd.lbn:5");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("Zzzz (unknown item kind) at line 5"), std::string::npos) << warnings[0];
  EXPECT_TRUE(looks_like_lbn("# title\n\nStav 0 96 12 1 1 200 B\n"));
}

TEST(Lbn, MalformedLinesGiveLineAndColumn) {
  const Result<Score> bad = read_lbn("Stav 0 96 12 1 1 200 B\nDirn 1 x1 97 4 10 23 H\n", "bad.lbn");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "bad.lbn:2:8: expected an integer, got 'x1'");
  const Result<Score> short_line = read_lbn("Stav 0 96 12\n", "short.lbn");
  ASSERT_FALSE(short_line.ok());
  EXPECT_EQ(short_line.error().message.rfind("short.lbn:1:", 0), 0u);
  const Result<Score> no_staff = read_lbn("Dirn 1 186 97 4 10 23 H\n", "none.lbn");
  ASSERT_FALSE(no_staff.ok());
}

// The hardening issue: one Dirn line repeated 10,000 times took 5.1 s to read, 100,000 more than a minute (each
// overlap sorted every symbol again). The repeats start together and last as long: the first is kept, the others
// have nothing left once moved after it.
TEST(Lbn, CoincidingSymbolsResolveToTheFirst) {
  const std::string staff = "Stav 0 96 12 1 1 200 B\nStav 1 170 12 1 1 200 B\nStav 2 133 48 1 1 164 L\n";
  std::string text = staff + "Dirn 3 186 97 4 10 23 M\n";
  for (int k = 0; k < 100000; ++k) text += "Dirn 1 186 97 4 10 23 H\n";
  std::vector<std::string> warnings;
  const Result<Score> score = read_lbn(text, "repeated.lbn", {}, &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  ASSERT_EQ(score->symbols.size(), 2u);  // the right arm's upper and lower segments
  for (const Symbol& symbol : score->symbols) EXPECT_EQ(symbol.direction, Direction::Right);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("200000 direction symbol(s) overlapped"), std::string::npos) << warnings[0];

  // Starting together with different lengths, each follows the one before, to its own end.
  const Result<Score> chain =
      read_lbn(staff + "Dirn 1 186 97 12 10 71 H\nDirn 3 186 97 4 10 23 M\nDirn 5 186 97 8 10 47 L\n", "chain.lbn");
  ASSERT_TRUE(chain.ok()) << chain.error().message;
  const std::vector<Symbol> arm = chain->symbols_of(BodyPart::ArmUpperRight);
  ASSERT_EQ(arm.size(), 3u);
  EXPECT_EQ(arm[0].direction, Direction::Right);
  EXPECT_EQ(arm[1].direction, Direction::Backward);
  EXPECT_EQ(arm[2].direction, Direction::Forward);
  EXPECT_NEAR(arm[1].start_s, arm[0].end_s(), 1e-12);
  EXPECT_NEAR(arm[2].start_s, arm[1].end_s(), 1e-12);
  EXPECT_NEAR(arm[2].end_s(), arm[0].start_s + 3 * 0.5, 1e-12);  // 12 steps: three counts of 0.5 s
}

TEST(Lbn, SharedScoresImportWhenPresent) {
  // The shared data beside the checkout, when it is there.
  const fs::path folder = fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data/laban/lbn";
  if (!fs::exists(folder)) GTEST_SKIP() << "shared .lbn scores not present";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".lbn") continue;
    ++files;
    std::vector<std::string> warnings;
    const Result<Score> score = read_score_file(entry.path(), &warnings);
    ASSERT_TRUE(score.ok()) << score.error().message;
    // Read whole: every item kind is held (symbols, turns, marks), none left unsupported.
    std::printf("[lbn] %s: %zu symbols, %zu turns, %zu marks, %d dancer(s), %zu unsupported\n",
                entry.path().filename().c_str(), score->symbols.size(), score->turns.size(), score->marks.size(),
                score->dancer_count(), score->unsupported.size());
    for (const UnsupportedSymbol& u : score->unsupported) std::printf("    unsupported %s\n", u.text.c_str());
    EXPECT_TRUE(score->unsupported.empty()) << entry.path();
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace mw

namespace mw {
namespace {

// Found by fuzz_lbn: a title that is not UTF-8 (LED wrote its machine's 8-bit code page) made the native JSON
// writer throw. Such a file is read as Latin-1 and says so; its texts are then valid UTF-8 everywhere.
TEST(Lbn, TextThatIsNotUtf8IsReadAsLatin1AndSaysSo) {
  using mw::testing::read_data_file;
  std::string text = read_data_file("laban/lbn/mw_duet_turns.lbn");
  const size_t title = text.find("Duet with turns");
  ASSERT_NE(title, std::string::npos);
  text.replace(title, 4, "Du\xE9t");  // "Duét" in Latin-1
  std::vector<std::string> warnings;
  auto score = read_lbn(text, "latin1.lbn", {}, &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_EQ(score->title.rfind("Du\xC3\xA9t", 0), 0u) << score->title;
  ASSERT_FALSE(warnings.empty());
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + title, '\n'));
  EXPECT_NE(warnings.front().find("latin1.lbn:" + std::to_string(line) + ":"), std::string::npos) << warnings.front();
  EXPECT_NE(warnings.front().find("read as Latin-1"), std::string::npos) << warnings.front();
  const std::string json = write_native_json(*score);
  auto again = read_native_json(json, "again.json");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->title, score->title);
  // The fuzzer's own input, kept in the corpus, reads or is refused, and never throws.
  auto fuzzed =
      read_lbn(read_file_bytes(std::filesystem::path(MW_TESTS_DIR) / "corpus/lbn/fuzz_invalid_utf8_text.lbn").value(),
               "fuzz.lbn", {}, &warnings);
  if (fuzzed.ok()) {
    EXPECT_FALSE(write_native_json(*fuzzed).empty());
  }
}

}  // namespace
}  // namespace mw

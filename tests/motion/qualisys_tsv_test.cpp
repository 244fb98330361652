// The Qualisys TSV reader: QTM-style exports of the real C3D files (tests/corpus/qualisys_tsv, written by
// tools/c3d/c3d_to_qtm_tsv.py from data/c3d) read to the C3D reader's positions, the missing-value forms, and the
// refusals with their exact messages.
#include "motion/qualisys_tsv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/test_data.h"
#include "motion/c3d.h"
#include "motion/motion_file.h"

namespace mw::testing {
namespace {

std::string corpus_file(const std::string& name) {
  auto bytes = read_file_bytes(std::filesystem::path(MW_TESTS_DIR) / "corpus/qualisys_tsv" / name);
  EXPECT_TRUE(bytes.ok()) << (bytes.ok() ? "" : bytes.error().message);
  return bytes.ok() ? *bytes : std::string();
}

MarkerCapture read_c3d_file(const std::string& name) {
  auto capture = read_c3d(read_data_file("c3d/" + name), name);
  EXPECT_TRUE(capture.ok()) << (capture.ok() ? "" : capture.error().message);
  return capture.ok() ? std::move(*capture) : MarkerCapture();
}

// Frames `first` on of the C3D against every frame of the TSV: the same samples missing, positions within the
// TSV's three decimals of a millimetre.
void expect_same_positions(const MarkerCapture& tsv, const MarkerCapture& c3d, int first) {
  ASSERT_EQ(tsv.marker_names, c3d.marker_names);
  for (int f = 0; f < tsv.frame_count; ++f) {
    for (int m = 0; m < tsv.marker_count(); ++m) {
      ASSERT_EQ(tsv.sample(f, m), c3d.sample(first + f, m)) << "frame " << f << " marker " << m;
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(tsv.position(f, m)[c], c3d.position(first + f, m)[c], 1e-6) << f << " " << m << " " << c;
      }
    }
  }
}

TEST(QualisysTsv, ReadsAsTheC3dItWasExportedFrom) {
  const Result<MarkerCapture> tsv = read_qualisys_tsv(corpus_file("qualisys_first40.tsv"), "qualisys_first40.tsv");
  ASSERT_TRUE(tsv.ok()) << tsv.error().message;
  EXPECT_EQ(tsv->frame_count, 40);
  EXPECT_EQ(tsv->marker_count(), 55);
  EXPECT_EQ(tsv->first_frame, 705);  // the Frame column's first number
  EXPECT_DOUBLE_EQ(tsv->frame_rate, 200.0);
  EXPECT_EQ(tsv->analog_channel_count, 69);
  EXPECT_EQ(tsv->system, "Qualisys");
  EXPECT_EQ(tsv->source_up_axis, "Z");
  EXPECT_TRUE(tsv->residuals_m.empty());
  // L_FM1 in frame 0 is written 135.395 291.375 106.167 (mm, Z up).
  EXPECT_FLOAT_EQ(tsv->position(0, 23)[0], 0.135395f);
  EXPECT_FLOAT_EQ(tsv->position(0, 23)[1], 0.106167f);
  EXPECT_FLOAT_EQ(tsv->position(0, 23)[2], -0.291375f);
  expect_same_positions(*tsv, read_c3d_file("Qualisys.c3d"), 0);
}

// Older QTM: no Frame and Time columns, no column line, and a gap written as 0.000 0.000 0.000. Vicon's frames 100 to
// 139 hold 18 lines with such gaps (Daphnee:LASTC from frame 118 among them).
TEST(QualisysTsv, ReadsOlderExportsWithZeroGaps) {
  const Result<MarkerCapture> tsv =
      read_qualisys_tsv(corpus_file("vicon_100-139_old_qtm.tsv"), "vicon_100-139_old_qtm.tsv");
  ASSERT_TRUE(tsv.ok()) << tsv.error().message;
  EXPECT_EQ(tsv->frame_count, 40);
  EXPECT_EQ(tsv->first_frame, 1);
  EXPECT_EQ(tsv->sample(18, 48), MarkerSample::Missing);
  EXPECT_EQ(tsv->sample(17, 48), MarkerSample::Measured);
  expect_same_positions(*tsv, read_c3d_file("Vicon.c3d"), 100);
}

const std::string kHeader =
    "NO_OF_FRAMES\t3\nNO_OF_CAMERAS\t4\nNO_OF_MARKERS\t2\nFREQUENCY\t100\nNO_OF_ANALOG\t0\nANALOG_FREQUENCY\t0\n"
    "DESCRIPTION\t--\nTIME_STAMP\t2024-01-01, 10:00:00.000\t12.5\nDATA_INCLUDED\t3D\nMARKER_NAMES\tHEAD\tTOE\n";
const std::string kColumns = "Frame\tTime\tHEAD X\tHEAD Y\tHEAD Z\tTOE X\tTOE Y\tTOE Z\n";

// Line 12 is the first frame.
std::string tiny(const std::string& frames, const std::string& columns = kColumns) {
  return kHeader + columns + frames;
}

std::string message_of(const std::string& text) {
  const Result<MarkerCapture> read = read_qualisys_tsv(text, "s.tsv");
  if (read.ok()) return "(read)";
  EXPECT_EQ(read.error().kind, ErrorKind::Invalid);
  return read.error().message;
}

TEST(QualisysTsv, MissingValuesAreEmptyNanOrThreeZeros) {
  const std::string text = tiny(
      "1\t0.00\t10\t20\t1700\t\t\t\n"
      "2\t0.01\tNaN\tNaN\tNaN\t0\t0\t0\n"
      "3\t0.02\t10\t\t1700\t0\t0\t5\n");
  const Result<MarkerCapture> c = read_qualisys_tsv(text, "s.tsv");
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->frame_count, 3);
  EXPECT_EQ(c->sample(0, 0), MarkerSample::Measured);
  EXPECT_FLOAT_EQ(c->position(0, 0)[0], 0.010f);
  EXPECT_FLOAT_EQ(c->position(0, 0)[1], 1.700f);  // Z up becomes Y up
  EXPECT_FLOAT_EQ(c->position(0, 0)[2], -0.020f);
  EXPECT_EQ(c->sample(0, 1), MarkerSample::Missing);   // empty fields
  EXPECT_EQ(c->sample(1, 0), MarkerSample::Missing);   // NaN
  EXPECT_EQ(c->sample(1, 1), MarkerSample::Missing);   // 0 0 0
  EXPECT_EQ(c->sample(2, 0), MarkerSample::Missing);   // one value empty
  EXPECT_EQ(c->sample(2, 1), MarkerSample::Measured);  // 0 0 5 is a position
  EXPECT_FLOAT_EQ(c->position(2, 1)[1], 0.005f);
  EXPECT_FLOAT_EQ(c->position(1, 1)[1], 0.0f);
}

TEST(QualisysTsv, LineEndingsAndTrailingTabs) {
  const std::string lf = tiny("1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n3\t0.02\t1\t2\t3\t4\t5\t6\n");
  std::string crlf, cr, tabs;
  for (char ch : lf) {
    crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
    cr += ch == '\n' ? '\r' : ch;
    tabs += ch == '\n' ? std::string("\t\n") : std::string(1, ch);
  }
  EXPECT_EQ(message_of(lf), "(read)");
  EXPECT_EQ(message_of(crlf), "(read)");
  EXPECT_EQ(message_of(tabs), "(read)");
  EXPECT_EQ(message_of(cr),
            "s.tsv:1: the lines end in CR only (classic Mac OS line endings); convert them to LF or CRLF");
}

TEST(QualisysTsv, RefusesTwoDimensionalData) {
  std::string text = tiny("1\t0\t1\t2\t3\t4\t5\t6\n");
  text.replace(text.find("DATA_INCLUDED\t3D"), 16, "DATA_INCLUDED\t2D");
  EXPECT_EQ(message_of(text),
            "s.tsv:9: DATA_INCLUDED is '2D'; only 3D marker data is read (export the 3D data from QTM)");
}

TEST(QualisysTsv, MalformedFilesAreRefusedWithTheirPlace) {
  const std::string row2 = "2\t0.01\t1\t2\t3\t4\t5\t6\n", row3 = "3\t0.02\t1\t2\t3\t4\t5\t6\n";
  EXPECT_EQ(message_of(""), "s.tsv: empty file: expected a QTM TSV export starting with NO_OF_FRAMES");
  EXPECT_EQ(message_of("1\t2\t3\n"),
            "s.tsv:1: expected the header key NO_OF_FRAMES before the data (a QTM TSV export)");
  EXPECT_EQ(message_of(tiny("1\t0\t1\tabc\t3\t4\t5\t6\n" + row2 + row3)),
            "s.tsv:12:7: expected a number for HEAD Y of frame 1, found 'abc'");
  EXPECT_EQ(message_of(tiny("1\t0\t1\t2\t3\t4\t5\n" + row2 + row3)), "s.tsv:12: expected 8 fields, found 7");
  EXPECT_EQ(message_of(tiny("1\t0\t1\t2\t3\t4\t5\t6\n" + row2)),
            "s.tsv:1: NO_OF_FRAMES gives 3 frames; the file has 2");
  EXPECT_EQ(message_of(tiny("1\t0\t1\t2\t3\t4\t5\t6\n" + row2 + row3 + row3)),
            "s.tsv:15: more frames than NO_OF_FRAMES gives (3)");
  EXPECT_EQ(message_of(tiny("1\t0\t1\t2\t3\t4\t5\t6\n" + row3 + row3)),
            "s.tsv:13:1: expected the frame number 2, found '3'");
  EXPECT_EQ(message_of(tiny("1\t0\t1e39\t2\t3\t4\t5\t6\n" + row2 + row3)),
            "s.tsv:12:5: HEAD X of frame 1: 1e+39 is outside the range of a 32-bit float (+-3.4e+38)");
  EXPECT_EQ(message_of(tiny("", "Frame\tTime\tHEAD X\tHEAD Z\tHEAD Y\tTOE X\tTOE Y\tTOE Z\n")),
            "s.tsv:11:19: expected the column 'HEAD Y', found 'HEAD Z'");
  // A line of "Frame" alone (its second field once read past the end of the fields).
  EXPECT_EQ(message_of(tiny(row2 + row2 + row3, "Frame\n")),
            "s.tsv:11:1: expected the columns Frame and Time together, or neither");
  std::string names = tiny(row2);
  names.replace(names.find("\tTOE\n"), 5, "\n");
  EXPECT_EQ(message_of(names), "s.tsv:10: MARKER_NAMES gives 1 names for the 2 markers of NO_OF_MARKERS");
  std::string rate = tiny(row2);
  rate.replace(rate.find("FREQUENCY\t100"), 13, "FREQUENCY\t0");
  EXPECT_EQ(message_of(rate), "s.tsv:4: FREQUENCY: frame rate 0 fps is outside 1-10000 fps");
  std::string count = tiny(row2);
  count.replace(0, 14, "NO_OF_FRAMES\tx");
  EXPECT_EQ(message_of(count), "s.tsv:1:14: expected a whole number of 0 to 2147483647 after NO_OF_FRAMES, found 'x'");
}

// A header that claims more frames than the rest of the file can hold is refused before anything is allocated: the
// column line (50 bytes) and one frame (16) cannot hold 2e9 frames of 6 values.
TEST(QualisysTsv, RefusesAFrameCountTheFileCannotHold) {
  std::string text = tiny("1\t0\t1\t2\t3\t4\t5\t6\n");
  text.replace(0, 14, "NO_OF_FRAMES\t2000000000");
  EXPECT_EQ(message_of(text),
            "s.tsv:1: NO_OF_FRAMES gives 2000000000 frames of 2 markers, more than the 66 bytes after the header can "
            "hold");
}

TEST(QualisysTsv, TheFrontDoorReadsTsv) {
  const std::filesystem::path path = std::filesystem::path(MW_TESTS_DIR) / "corpus/qualisys_tsv/qualisys_first40.tsv";
  auto file = read_motion_file(path);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->kind, "Qualisys TSV");
  ASSERT_TRUE(file->markers);
  EXPECT_EQ(file->markers->frame_count, 40);
  ASSERT_EQ(file->files.size(), 1u);
  EXPECT_EQ(file->files[0].name, "qualisys_first40.tsv");
  EXPECT_TRUE(file->files[0].bytes == corpus_file("qualisys_first40.tsv"));
}

}  // namespace
}  // namespace mw::testing

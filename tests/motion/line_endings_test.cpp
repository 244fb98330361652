// Line endings: LF and CRLF read alike; a file whose lines end in CR only (classic Mac OS) is refused by every
// text reader with one short line, where it was read as one line (a joint name was the rest of a 200 KB file and
// the message quoted it whole). Real files of data/, their line endings rewritten.
#include <gtest/gtest.h>

#include "common/test_data.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/kinect_csv.h"

namespace mw {
namespace {

using mw::testing::read_data_file;

// The text with every line ending ("\r\n" or "\n") replaced by `ending`.
std::string with_line_endings(const std::string& text, std::string_view ending) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    if (text[i] == '\n') {
      out += ending;
    } else {
      out += text[i];
    }
  }
  return out;
}

void expect_cr_only_refused(const Error& error, const std::string& file) {
  EXPECT_EQ(error.kind, ErrorKind::Invalid);
  EXPECT_EQ(error.message, file +
                               ":1: the lines end in CR only (classic Mac OS line endings); convert them to LF or "
                               "CRLF");
}

TEST(LineEndings, ABvhWithCrOnlyLinesIsRefusedInOneLineAndCrlfReadsAsLf) {
  const std::string text = read_data_file("bvh/wspr/walk.bvh");
  ASSERT_GT(text.size(), 10000u);
  auto lf = read_bvh(with_line_endings(text, "\n"), "walk.bvh");
  ASSERT_TRUE(lf.ok()) << lf.error().message;
  auto crlf = read_bvh(with_line_endings(text, "\r\n"), "walk.bvh");
  ASSERT_TRUE(crlf.ok()) << crlf.error().message;
  EXPECT_EQ(crlf->motion.frame_count, lf->motion.frame_count);
  EXPECT_EQ(crlf->skeleton.joints.back().name, lf->skeleton.joints.back().name);
  auto cr = read_bvh(with_line_endings(text, "\r"), "walk-cr.bvh");
  ASSERT_FALSE(cr.ok());
  expect_cr_only_refused(cr.error(), "walk-cr.bvh");
}

TEST(LineEndings, AnAsfOrAmcWithCrOnlyLinesIsRefusedNamingIt) {
  const std::string asf = read_data_file("amc/cmu86/86.asf");
  const std::string amc = read_data_file("amc/cmu86/86_01.amc");
  ASSERT_TRUE(read_asf_amc(with_line_endings(asf, "\r\n"), "86.asf", with_line_endings(amc, "\r\n"), "86_01.amc").ok());
  auto bad_asf = read_asf_amc(with_line_endings(asf, "\r"), "86.asf", amc, "86_01.amc");
  ASSERT_FALSE(bad_asf.ok());
  expect_cr_only_refused(bad_asf.error(), "86.asf");
  auto bad_amc = read_asf_amc(asf, "86.asf", with_line_endings(amc, "\r"), "86_01.amc");
  ASSERT_FALSE(bad_amc.ok());
  expect_cr_only_refused(bad_amc.error(), "86_01.amc");
}

TEST(LineEndings, AKinectCsvWithCrOnlyLinesIsRefused) {
  const std::string csv = read_data_file("laban/labanotationsuite/kinect/Ges01_wavehand.csv");
  ASSERT_TRUE(read_kinect_csv(with_line_endings(csv, "\r\n"), "wave.csv").ok());
  auto cr = read_kinect_csv(with_line_endings(csv, "\r"), "wave.csv");
  ASSERT_FALSE(cr.ok());
  expect_cr_only_refused(cr.error(), "wave.csv");
}

}  // namespace
}  // namespace mw

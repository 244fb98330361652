#include <gtest/gtest.h>

#include "common/test_data.h"
#include "motion/bvh.h"

namespace mw {
namespace {

struct BrokenCase {
  const char* file;
  const char* location;  // "file:line" or "file:line:column" prefix the message must start with
  const char* expectation;
};

std::filesystem::path corpus(const char* name) { return std::filesystem::path(MW_TESTS_DIR) / "corpus/bvh" / name; }

class BrokenBvh : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenBvh, GivesOneClearErrorAndNoResult) {
  const BrokenCase& c = GetParam();
  auto parsed = read_skeleton_motion(corpus(c.file));
  ASSERT_FALSE(parsed.ok()) << c.file << " was accepted";
  const std::string& message = parsed.error().message;
  EXPECT_NE(message.find(std::string(c.file) + ":" + c.location), std::string::npos) << message;
  EXPECT_NE(message.find(c.expectation), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, BrokenBvh,
    ::testing::Values(BrokenCase{"truncated_header.bvh", "96:5:", "found end of file"},
                      BrokenCase{"truncated_motion.bvh", "190:", "frame 2 has"},
                      BrokenCase{"missing_brace.bvh", "", "expected JOINT, End Site or '}'"},
                      BrokenCase{"channel_count_mismatch.bvh", "10:3:", "expected a channel name"},
                      BrokenCase{"non_numeric.bvh", "189:", "found 'abc'"},
                      BrokenCase{"nan_value.bvh", "189:", "finite number"},
                      BrokenCase{"fewer_frames.bvh", "", "'Frames:' says 6 frames, found 4"},
                      BrokenCase{"more_frames.bvh", "191:1:", "more motion lines than 'Frames: 3' says"},
                      BrokenCase{"short_line.bvh", "190:", "expected 96 (one per channel)"},
                      BrokenCase{"unknown_keyword.bvh", "10:3:", "unknown keyword 'JOYNT'"},
                      BrokenCase{"empty.bvh", " empty file", "expected a BVH file"},
                      BrokenCase{"binary.bvh", "1:1:", "binary data"}),
    [](const auto& param_info) { return std::filesystem::path(param_info.param.file).stem().string(); });

TEST(BrokenBvh, MissingFileIsAnError) {
  auto parsed = read_skeleton_motion(corpus("no_such_file.bvh"));
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace mw

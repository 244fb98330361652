// check(): a sound library has no problems; damage made with raw SQL is found and named.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "db/library.h"
#include "db/motion_blob.h"
#include "db_test_support.h"

namespace mw {
namespace {

class CheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_library_path();
    Library library = test::create_library(path_);
    ASSERT_TRUE(
        library.import_take(test::sample_metadata(), "a.bvh", "original bytes of a", test::synthetic_motion(30, 4, 1)));
    ImportOptions options;
    options.companion_files = {{"b.asf", "skeleton file of b"}};
    ASSERT_TRUE(library.import_take({}, "b.amc", "original bytes of b", test::synthetic_motion(30, 4, 2), options));
    ASSERT_TRUE(library.check().value().empty());
  }

  // Reopens the library and returns check()'s problems.
  std::vector<CheckProblem> problems() {
    auto library = Library::open(path_, OpenMode::MustExist);
    EXPECT_TRUE(library) << library.error().message;
    if (!library) return {};
    auto found = library->check();
    EXPECT_TRUE(found) << found.error().message;
    return found ? *found : std::vector<CheckProblem>{};
  }

  static bool mentions(const std::vector<CheckProblem>& problems, int64_t take_id, std::string_view text) {
    return std::any_of(problems.begin(), problems.end(), [&](const CheckProblem& problem) {
      return problem.take_id == take_id && problem.what.find(text) != std::string::npos;
    });
  }

  std::filesystem::path path_;
};

std::string describe(const std::vector<CheckProblem>& problems) {
  std::string out;
  for (const auto& problem : problems) out += std::to_string(problem.take_id) + ": " + problem.what + "\n";
  return out;
}

TEST_F(CheckTest, FindsACorruptedMotionBlob) {
  // Overwrite one float of take 2's rotations, leaving the size alone.
  test::raw_exec(path_,
                 "UPDATE motion SET data = CAST(substr(data, 1, 100) || x'0000807f' || substr(data, 105) AS BLOB) "
                 "WHERE take_id = 2");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 2, "CRC mismatch")) << describe(found);
  auto library = Library::open(path_, OpenMode::MustExist).value();
  auto loaded = library.load_motion(2);
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().message.find("CRC"), std::string::npos);
  EXPECT_TRUE(library.load_motion(1));
}

// The hardening issue: a stored motion holding inf or NaN (with a valid CRC, as only a writer other than the
// readers could make it) is a problem check() names, with the frame.
TEST_F(CheckTest, FindsANonFiniteMotionValue) {
  Motion motion = test::synthetic_motion(30, 4, 2).motion;
  motion.local_rotations[4 * (7 * 4 + 2)] = std::numeric_limits<float>::quiet_NaN();
  auto blob = encode_motion(motion);
  ASSERT_TRUE(blob.ok()) << blob.error().message;
  std::string hex;
  for (unsigned char c : *blob) {
    char byte[3];
    std::snprintf(byte, sizeof byte, "%02x", c);
    hex += byte;
  }
  test::raw_exec(path_, "UPDATE motion SET data = x'" + hex + "' WHERE take_id = 2");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 2, "the motion's joint rotation at frame 7 is NaN")) << describe(found);
}

TEST_F(CheckTest, FindsATruncatedMotionBlob) {
  test::raw_exec(path_, "UPDATE motion SET data = substr(data, 1, length(data) - 4) WHERE take_id = 1");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 1, "bytes, expected")) << describe(found);
}

TEST_F(CheckTest, FindsAChangedOriginalByte) {
  test::raw_exec(path_, "UPDATE original SET bytes = CAST('Original bytes of a' AS BLOB) WHERE take_id = 1");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 1, "the original bytes hash to")) << describe(found);
  auto library = Library::open(path_, OpenMode::MustExist).value();
  auto bytes = library.original_bytes(1);
  ASSERT_FALSE(bytes);  // damaged bytes are never handed out as the original
  EXPECT_NE(bytes.error().message.find("do not match their SHA-256"), std::string::npos);
}

TEST_F(CheckTest, FindsAChangedCompanionByte) {
  test::raw_exec(path_, "UPDATE original SET bytes = CAST('skeleton file of B' AS BLOB) WHERE name = 'b.asf'");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 2, "companion file b.asf bytes hash to")) << describe(found);
  auto library = Library::open(path_, OpenMode::MustExist).value();
  EXPECT_FALSE(library.companion_files(2));
  EXPECT_TRUE(library.original_bytes(2));  // the imported file itself is intact
}

TEST_F(CheckTest, FindsAMissingOriginal) {
  test::raw_exec(path_, "DELETE FROM original WHERE take_id = 1");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 1, "the original bytes are missing")) << describe(found);
}

TEST_F(CheckTest, FindsMissingRowsAndMismatchedCounts) {
  test::raw_exec(path_, "DELETE FROM skeleton WHERE take_id = 1; UPDATE take SET frame_count = 31 WHERE id = 2;");
  const auto found = problems();
  EXPECT_TRUE(mentions(found, 1, "the skeleton is missing")) << describe(found);
  EXPECT_TRUE(mentions(found, 2, "do not match the record")) << describe(found);
}

TEST_F(CheckTest, FindsABrokenSkeleton) {
  test::raw_exec(path_, "UPDATE skeleton SET json = '{\"encoding\": \"motionwave-skeleton\"}' WHERE take_id = 2");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 2, "skeleton JSON")) << describe(found);
}

TEST_F(CheckTest, FindsASearchIndexOutOfStep) {
  test::raw_exec(path_, "UPDATE take SET place = 'Osaka' WHERE id = 1");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(mentions(found, 1, "search index")) << describe(found);
}

TEST_F(CheckTest, FindsForeignKeyViolations) {
  test::raw_exec(path_, "INSERT INTO take_performer (take_id, performer_id, position) VALUES (2, 77, 0)");
  const auto found = problems();
  EXPECT_TRUE(mentions(found, 0, "foreign key")) << describe(found);
}

}  // namespace
}  // namespace mw

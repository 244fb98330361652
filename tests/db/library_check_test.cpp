// check(): a sound library has no problems; damage made with raw SQL is found and named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "db/library.h"
#include "db/motion_blob.h"
#include "db_test_support.h"
#include "laban/native_json.h"
#include "motion/bvh.h"
#include "motion/motion_ops.h"
#include "motion/utf8.h"

namespace mw {
namespace {

// Opens the library at `path` again and returns check()'s problems.
std::vector<CheckProblem> check_problems(const std::filesystem::path& path) {
  auto library = Library::open(path, OpenMode::MustExist);
  EXPECT_TRUE(library) << library.error().message;
  if (!library) return {};
  auto found = library->check();
  EXPECT_TRUE(found) << found.error().message;
  return found ? *found : std::vector<CheckProblem>{};
}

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

  std::vector<CheckProblem> problems() { return check_problems(path_); }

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

// The damage the hardening issue found check missing, on a library of a real take (data/bvh/wspr/walk.bvh, with
// every metadata field), the shipped bodies, a clip and a composition whose first step pins a score. Each change is
// made by raw SQL through a second connection, as a damaged page or another program would leave it.
class CheckDamageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_library_path();
    Library library = test::create_library(path_);
    const std::string walk = test::read_bytes(std::filesystem::path(MW_DATA_DIR) / "bvh/wspr/walk.bvh");
    auto parsed = read_bvh(walk, "walk.bvh");
    ASSERT_TRUE(parsed) << parsed.error().message;
    TakeMetadata metadata = test::sample_metadata();
    metadata.tags = {"rehearsal"};
    auto imported = library.import_take(metadata, "walk.bvh", walk, *parsed);
    ASSERT_TRUE(imported) << imported.error().message;
    take_ = imported->take_id;
    auto clip = library.add_clip(take_, {.begin_frame = 0, .end_frame = 60, .label = "start"});
    ASSERT_TRUE(clip) << clip.error().message;
    const ParsedMotion stored = library.load_motion(take_).value();
    std::vector<CompositionSource> sources;
    for (int k = 0; k < 2; ++k) {
      CompositionSource source;
      source.position = k;
      source.ref = k == 0 ? "clip:" + std::to_string(*clip) : "take:" + std::to_string(take_) + ":60-120";
      source.take_id = take_;
      if (k == 0) source.clip_id = *clip;
      source.begin_frame = 60 * k;
      source.end_frame = 60 * k + 60;
      const Motion cut = extract_frames(stored.motion, source.begin_frame, source.end_frame).value();
      source.motion_sha256 = motion_content_sha256(stored.skeleton, cut).value();
      if (k == 0) {
        Score score;
        score.title = "start";
        score.symbols.push_back({BodyPart::ArmUpperRight, Direction::Forward, Level::High, 0.0, 0.5});
        source.score_json = write_native_json(score);
      }
      sources.push_back(source);
    }
    const std::string recipe = R"({"format":"motionwave-recipe","version":2,"clips":[{"ref":")" + sources[0].ref +
                               R"("},{"ref":")" + sources[1].ref + R"("}]})";
    auto saved = library.save_composition("phrase", recipe, sources);
    ASSERT_TRUE(saved) << saved.error().message;
    ASSERT_TRUE(library.check().value().empty()) << describe(library.check().value());
  }

  std::vector<CheckProblem> problems() { return check_problems(path_); }

  static bool has(const std::vector<CheckProblem>& problems, int64_t take_id, std::string_view what) {
    return std::any_of(problems.begin(), problems.end(),
                       [&](const CheckProblem& problem) { return problem.take_id == take_id && problem.what == what; });
  }

  std::filesystem::path path_;
  int64_t take_ = 0;
};

// Bytes flipped in the shipped female body: check names the body and both hashes, and the damaged bytes are never
// handed out (body export wrote them before, hashing to something else than the record).
TEST_F(CheckDamageTest, FindsAFlippedByteInABodyGlb) {
  std::string recorded;
  {
    Library library = Library::open(path_, OpenMode::MustExist).value();
    recorded = library.get_body("female").value().sha256;
  }
  test::raw_exec(path_,
                 "UPDATE body SET glb = CAST(substr(glb, 1, 1000) || CASE WHEN substr(glb, 1001, 1) = x'00' THEN "
                 "x'01' ELSE x'00' END || substr(glb, 1002) AS BLOB) WHERE name = 'female'");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_EQ(found[0].take_id, 0);
  EXPECT_TRUE(found[0].what.starts_with("body female: the GLB bytes hash to ")) << describe(found);
  EXPECT_TRUE(found[0].what.ends_with(", the record says " + recorded)) << describe(found);
  EXPECT_EQ(found[0].what.find('\n'), std::string::npos);
  Library library = Library::open(path_, OpenMode::MustExist).value();
  auto glb = library.body_glb("female");
  ASSERT_FALSE(glb);
  EXPECT_EQ(glb.error().message, path_.string() + ": body female: the GLB bytes do not match their SHA-256; run check");
  EXPECT_TRUE(library.body_glb("mascot"));
}

TEST_F(CheckDamageTest, FindsATruncatedBodyGlb) {
  test::raw_exec(path_, "UPDATE body SET glb = substr(glb, 1, 4096) WHERE name = 'stick'");
  const auto found = problems();
  ASSERT_EQ(found.size(), 2u) << describe(found);
  EXPECT_TRUE(found[0].what.starts_with("body stick: the GLB bytes hash to ")) << describe(found);
  EXPECT_TRUE(found[1].what.starts_with("body stick: the GLB is 4096 bytes, the record says ")) << describe(found);
}

// Text damaged into invalid UTF-8 in the catalogue's tables: each value is named by table, row and column (and by
// its take where the row has one), without quoting the bad bytes; the rows still read.
TEST_F(CheckDamageTest, FindsTextThatIsNotUtf8) {
  test::raw_exec(path_,
                 "UPDATE take SET place = CAST(x'4f73616bff61' AS TEXT) WHERE id = 1;"
                 "UPDATE dance SET genre = CAST(x'c3' AS TEXT) WHERE id = 1;"
                 "UPDATE performer SET name = CAST(x'4e696a696e736b79eda080' AS TEXT) WHERE id = 2;"
                 "UPDATE clip SET label = CAST(x'737461727480' AS TEXT) WHERE id = 1;"
                 "UPDATE take_tag SET tag = CAST(x'c0af' AS TEXT) WHERE take_id = 1;"
                 "UPDATE composition_source SET ref = CAST(x'636c69703af4908080' AS TEXT) WHERE position = 0");
  const auto found = problems();
  EXPECT_TRUE(has(found, take_, "take 1: place is not valid UTF-8 (byte 4)")) << describe(found);
  EXPECT_TRUE(has(found, 0, "dance 1: genre is not valid UTF-8 (byte 0)")) << describe(found);
  EXPECT_TRUE(has(found, 0, "performer 2: name is not valid UTF-8 (byte 8)")) << describe(found);
  EXPECT_TRUE(has(found, take_, "clip 1: label is not valid UTF-8 (byte 5)")) << describe(found);
  EXPECT_TRUE(has(found, take_, "take_tag 1: tag is not valid UTF-8 (byte 0)")) << describe(found);
  EXPECT_TRUE(has(found, take_, "composition_source (composition_id 1, position 0): ref is not valid UTF-8 (byte 5)"))
      << describe(found);
  for (const CheckProblem& problem : found) EXPECT_FALSE(first_invalid_utf8(problem.what)) << problem.what;
  Library library = Library::open(path_, OpenMode::MustExist).value();
  EXPECT_EQ(library.list_takes().value().size(), 1u);
}

// The composition's pinned score damaged (an unknown level; still valid JSON, as the table requires): check names
// the composition and the step, as replaying it (export composition) would fail on it.
TEST_F(CheckDamageTest, FindsAPinnedScoreThatDoesNotDecode) {
  test::raw_exec(path_,
                 "UPDATE composition_source SET score = replace(score, '\"high\"', '\"hi\"') WHERE position = 0");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_EQ(found[0].take_id, take_);
  EXPECT_TRUE(found[0].what.starts_with("composition 1 (phrase), step 1 (clip:1): the pinned score"))
      << describe(found);
  EXPECT_NE(found[0].what.find("hi"), std::string::npos) << describe(found);
}

TEST_F(CheckDamageTest, FindsAPinnedScoreThatIsNotAScore) {
  test::raw_exec(path_, "UPDATE composition_source SET score = '[1, 2]' WHERE position = 0");
  const auto found = problems();
  ASSERT_EQ(found.size(), 1u) << describe(found);
  EXPECT_TRUE(found[0].what.starts_with("composition 1 (phrase), step 1 (clip:1): the pinned score"))
      << describe(found);
}

}  // namespace
}  // namespace mw

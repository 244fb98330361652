// Marker takes through the command line: every command that needs a skeleton motion refuses a marker take with one
// line naming what it is and how to solve it, and changes nothing; what needs no motion (the original, the catalogue,
// check) works as for any take; the pose index and compose's candidates leave marker takes out.
#include <gtest/gtest.h>

#include "cli/library_cli_support.h"
#include "motion/c3d.h"

namespace mw::testing {
namespace {

constexpr const char* kRefusal = "take 1 is a marker take (C3D, 55 markers): solve it first: motionwave solve take 1";

class MarkerTakeCliTest : public ArchiveCliTest {
 protected:
  // Take 1: data/c3d/Qualisys.c3d as a marker take (through the library, as import stores it); take 2:
  // data/bvh/cmu05/005_02.bvh, a skeleton take.
  void SetUp() override {
    ArchiveCliTest::SetUp();
    ASSERT_EQ(run({"init"}).status, 0);
    qualisys_ = read_data_file("c3d/Qualisys.c3d");
    {
      auto capture = read_c3d(qualisys_, "Qualisys.c3d");
      ASSERT_TRUE(capture) << capture.error().message;
      auto library = Library::open(library_, OpenMode::MustExist);
      ASSERT_TRUE(library) << library.error().message;
      TakeMetadata metadata;
      metadata.dance.title = "Gait study";
      auto imported = library->import_marker_take(metadata, "Qualisys.c3d", qualisys_, *capture, {"C3D", "{}"});
      ASSERT_TRUE(imported) << imported.error().message;
      ASSERT_EQ(imported->take_id, 1);
    }
    const RunResult bvh = run({"import", data_path("bvh/cmu05/005_02.bvh").string()});
    ASSERT_EQ(bvh.status, 0) << bvh.err;
    before_ = dump();
  }
  std::string qualisys_;
};

TEST_F(MarkerTakeCliTest, EveryCommandThatNeedsAMotionRefusesItWithOneLine) {
  const std::vector<std::vector<std::string>> commands = {
      {"segment", "take", "1"},
      {"segment", "take", "1", "--dry-run"},
      {"laban", "generate", "take", "1", "--save"},
      {"export", "take", "1", "--out", (dir_ / "take1.bvh").string()},
      {"export", "take", "1", "--format", "glb", "--body", "stick", "--out", (dir_ / "take1.glb").string()},
      {"export", "take", "1", "--format", "bvh", "--skeleton", "standard", "--out", (dir_ / "std.bvh").string()},
      {"compose", "take:2", "take:1", "--out", (dir_ / "dance.bvh").string()},
      {"compose", "take:1:0-100", "take:2", "--out", (dir_ / "dance.bvh").string(), "--save", "phrase"},
      {"query", "clip", "--take", "1", "--range", "0:100"},
      {"query", "pose", "--take", "1", "--frame", "10"},
  };
  for (const std::vector<std::string>& command : commands) {
    SCOPED_TRACE(command[0] + " " + command[1]);
    expect_one_line_refusal(run(command), {kRefusal});
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "take1.bvh"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "dance.bvh"));
}

TEST_F(MarkerTakeCliTest, TheOriginalTheRecordAndCheckWorkAsForAnyTake) {
  const RunResult original = run({"export", "take", "1", "--format", "original", "--out", (dir_ / "q.c3d").string()});
  ASSERT_EQ(original.status, 0) << original.err;
  EXPECT_TRUE(read(dir_ / "q.c3d") == qualisys_);
  const RunResult check = run({"check"});
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  const nlohmann::json found = run_json({"search", "gait"});
  EXPECT_NE(found.dump().find("Qualisys.c3d"), std::string::npos) << found.dump();
}

TEST_F(MarkerTakeCliTest, TheIndexAndComposeCandidatesLeaveMarkerTakesOut) {
  const nlohmann::json built = run_json({"index", "build"});
  EXPECT_NE(built.dump().find("\"takes\":1"), std::string::npos) << built.dump();
  const nlohmann::json next = run_json({"compose", "next", "take:2:0-100"});
  EXPECT_EQ(next.dump().find("take:1"), std::string::npos) << next.dump();
  // A pose query against the index built without it still works for the skeleton take.
  const RunResult query = run({"query", "pose", "--take", "2", "--frame", "50"});
  EXPECT_EQ(query.status, 0) << query.err;
}

}  // namespace
}  // namespace mw::testing

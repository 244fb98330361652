// `motionwave solve take ID` through the command: the Qualisys sample imported as a marker take, solved (the set
// detected), the report printed and in JSON, the solved take linked both ways and used as any take; bad ids, a
// skeleton take and an unknown set refused with one line.
#include <gtest/gtest.h>

#include "cli/library_cli_support.h"

namespace mw::testing {
namespace {

class SolveCliTest : public ArchiveCliTest {
 protected:
  void import_qualisys() {
    const RunResult imported = run({"import", data_path("c3d/Qualisys.c3d").string(), "--dance", "Gait study"});
    ASSERT_EQ(imported.status, 0) << imported.err;
  }
};

TEST_F(SolveCliTest, SolvesTheQualisysSampleIntoATakeThatSegmentsAndExports) {
  import_qualisys();
  const RunResult solved = run({"solve", "take", "1", "--threads", "2"});
  ASSERT_EQ(solved.status, 0) << solved.err;
  EXPECT_NE(solved.out.find("take 1: 55 of its 55 markers are in the set cast; 340 frames at 200 Hz solved in"),
            std::string::npos)
      << solved.out;
  EXPECT_NE(solved.out.find("\nsolved as take 2\n"), std::string::npos) << solved.out;
  EXPECT_NE(solved.out.find("mm RMS over every sample"), std::string::npos) << solved.out;
  EXPECT_NE(solved.out.find("L_WAND1"), std::string::npos) << solved.out;
  EXPECT_NE(solved.out.find("frames that did not converge: none"), std::string::npos) << solved.out;
  EXPECT_NE(solved.out.find("LeftLeg 0."), std::string::npos) << solved.out;

  const RunResult shown = run({"show", "take", "1"});
  EXPECT_NE(shown.out.find("\nsolved as take 2\n"), std::string::npos) << shown.out;
  const nlohmann::json solved_take = run_json({"show", "take", "2"});
  EXPECT_EQ(solved_take["derived_from"]["take"], 1);
  EXPECT_EQ(solved_take["derived_from"]["parameters"]["marker_set"], "cast");
  EXPECT_LE(solved_take["derived_from"]["report"]["rms_mm"].get<double>(), 15.0);

  // The solved take does what a BVH take does: segment, generate a score, export.
  const RunResult segmented = run({"segment", "take", "2"});
  EXPECT_EQ(segmented.status, 0) << segmented.err;
  const RunResult score = run({"laban", "generate", "take", "2"});
  EXPECT_EQ(score.status, 0) << score.err;
  const RunResult exported = run({"export", "take", "2", "--out", (dir_ / "solved.bvh").string()});
  EXPECT_EQ(exported.status, 0) << exported.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "solved.bvh"));

  // --json: the ids, the parameters and the report with every frame's worst marker; solving again finds take 2.
  const nlohmann::json again = run_json({"solve", "take", "1", "--threads", "2"});
  EXPECT_EQ(again["marker_take"], 1);
  EXPECT_EQ(again["solved_take"], 2);
  EXPECT_EQ(again["already_there"], true);
  EXPECT_EQ(again["report"]["worst_per_frame"].size(), 340u);
  EXPECT_EQ(again["report"]["markers"].size(), 55u);
  EXPECT_EQ(again["parameters"]["marker_set_definition"]["name"], "cast");
}

TEST_F(SolveCliTest, RefusesWhatItCannotSolveWithOneLine) {
  import_qualisys();
  const std::string before = dump();
  const RunResult word = run({"solve", "take", "one"});
  EXPECT_EQ(word.status, 2);
  EXPECT_NE(word.err.find("solve take: 'one' is not a take id"), std::string::npos) << word.err;
  const RunResult missing = run({"solve", "take", "9"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("9"), std::string::npos) << missing.err;
  const RunResult set = run({"solve", "take", "1", "--markerset", "no-such-set"});
  EXPECT_EQ(set.status, 1);
  EXPECT_NE(set.err.find("no-such-set"), std::string::npos) << set.err;
  EXPECT_EQ(dump(), before);
  const RunResult bvh = run({"import", data_path("bvh/cmu05/005_11.bvh").string()});
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  const RunResult skeleton = run({"solve", "take", "2"});
  EXPECT_EQ(skeleton.status, 1);
  EXPECT_NE(skeleton.err.find("take 2"), std::string::npos) << skeleton.err;
}

}  // namespace
}  // namespace mw::testing

// Every wrong command line is one line on standard error, "motionwave: ...", with exit status 2 (docs/cli.md),
// whether CLI11 or the command itself finds the problem.
#include <gtest/gtest.h>

#include <algorithm>

#include "cli/cli_support.h"

namespace mw {
namespace {

using mw::testing::RunResult;

class UsageErrors : public mw::testing::LibraryCliTest {
 protected:
  void SetUp() override {
    LibraryCliTest::SetUp();
    ASSERT_EQ(run({"init"}).status, 0);
  }
};

struct BadLine {
  std::vector<std::string> args;
  std::string says;  // a piece of the one line
};

TEST_F(UsageErrors, EachBadLineGivesOneLineAndExitTwo) {
  const std::vector<BadLine> table = {
      {{}, "give a command"},
      {{"dance-for-me"}, "dance-for-me"},
      {{"list"}, "list: "},
      {{"list", "everything"}, "everything"},
      {{"list", "takes", "--colour", "red"}, "--colour"},
      {{"list", "clips", "--take", "x"}, "not a take id"},
      {{"show", "take"}, "id"},
      {{"show", "take", "x"}, "not an id"},
      {{"show", "take", "-3"}, "-3"},
      {{"show", "widget", "1"}, "widget"},
      {{"export", "take", "1"}, "--out"},
      {{"export", "take", "1", "--out", "x.bvh", "--format", "mp4"}, "mp4"},
      {{"export", "take", "x", "--out", "x.bvh"}, "not a take id"},
      {{"export", "take", "1", "--out", "x.glb", "--format", "glb"}, "--body"},
      {{"export", "clip", "1", "--out", "x.amc", "--format", "original"}, "a clip is frames of its take"},
      {{"export", "take", "1", "--out", "x.bvh", "--score-out", "s.json"}, "--score-out"},
      {{"export", "composition", "1", "--out", "x.bvh", "--range", "0:10"}, "--range"},
      {{"import"}, "import: "},
      {{"import", "--unit", "furlong", "x.bvh"}, "furlong"},
      {{"query"}, "query: "},
      {{"query", "pose", "--frame", "3"}, "either --take"},
      {{"query", "clip", "--take", "1"}, "--range"},
      {{"query", "laban"}, "expression"},
      {{"query", "laban", "arm.right:fwd"}, "query:1:11: unknown direction 'fwd'"},
      {{"query", "laban", "arm.right:forward", "-k", "0"}, "-k"},
      {{"laban"}, "laban: "},
      {{"laban", "render", "take", "--out", "x.svg"}, "give the take's id"},
      {{"laban", "generate", "--file", "x.bvh", "--format", "lbn"}, "--format"},
      {{"compose", "next", "clip:1", "-k", "0"}, "-k"},
      {{"segment"}, "segment"},
      {{"body"}, "body: "},
      {{"index"}, "index: "},
      {{"view", "--port", "99999"}, "--port"},
      {{"help", "nothing"}, "no command 'nothing'"},
      {{"help", "laban", "nothing"}, "no command 'laban nothing'"},
      {{"--json", "--bogus"}, "--bogus"},
  };
  for (const BadLine& line : table) {
    std::string text;
    for (const std::string& arg : line.args) text += arg + " ";
    const RunResult result = run(line.args);
    EXPECT_EQ(result.status, 2) << text << "\n" << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << text << "\n" << result.err;
    EXPECT_EQ(result.err.rfind("motionwave: ", 0), 0u) << text << "\n" << result.err;
    EXPECT_NE(result.err.find(line.says), std::string::npos) << text << "\n" << result.err;
  }
}

TEST_F(UsageErrors, HelpAndVersionAreNotErrors) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"help"}, {"--help"}, {"--version"}, {"export", "--help"}, {"help", "query", "laban"}}) {
    const RunResult result = run(args);
    EXPECT_EQ(result.status, 0) << args.front();
    EXPECT_TRUE(result.err.empty()) << result.err;
    EXPECT_FALSE(result.out.empty());
  }
}

// `help laban` is the laban group (generate, import, export, render, convert), not the Laban query; `help query
// laban` is the query; `laban render --file` says it takes a score file.
TEST_F(UsageErrors, HelpNamesTheGroupsAndWhatFilesTheyTake) {
  const RunResult group = run({"help", "laban"});
  ASSERT_EQ(group.status, 0);
  for (const char* sub : {"generate", "import", "export", "render", "convert"}) {
    EXPECT_NE(group.out.find(sub), std::string::npos) << sub << "\n" << group.out;
  }
  EXPECT_EQ(group.out.find("expression"), std::string::npos) << group.out;
  const RunResult query = run({"help", "query", "laban"});
  ASSERT_EQ(query.status, 0);
  EXPECT_NE(query.out.find("expression"), std::string::npos) << query.out;
  EXPECT_NE(query.out.find("seconds from the take's first frame"), std::string::npos) << query.out;
  const RunResult render = run({"help", "laban", "render"});
  ASSERT_EQ(render.status, 0);
  EXPECT_NE(render.out.find("A score file: native, LabanotationSuite or MoRTE JSON, or LED .lbn"), std::string::npos)
      << render.out;
  const RunResult generate = run({"help", "laban", "generate"});
  EXPECT_NE(generate.out.find("A motion file (.bvh, .amc) or a Kinect CSV capture"), std::string::npos) << generate.out;
}

}  // namespace
}  // namespace mw

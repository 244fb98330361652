// How the viewer holds its library: every read through a read-only connection (an older schema refused, not
// migrated, its file left byte for byte), the one write (a compose's "save") through a writable open made for it
// alone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "db/library.h"
#include "view/api.h"

namespace mw::testing {
namespace {

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A library made by the command in `dir`, holding data/bvh/wspr/walk.bvh as take 1.
std::filesystem::path make_library(const std::filesystem::path& dir) {
  const std::string library = (dir / "lib.db").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--library", library, "init"},
        {"--library", library, "import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk"}}) {
    const RunResult result = run_motionwave(args, dir);
    EXPECT_EQ(result.status, 0) << result.err;
  }
  return library;
}

TEST(ViewLibraryAccess, AnOlderSchemaIsRefusedAndLeftAsItWas) {
  const std::filesystem::path dir = scratch_dir("old");
  const std::filesystem::path library = dir / "old.db";
  std::filesystem::copy_file(std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite", library);
  const std::string before = file_bytes(library);
  ASSERT_FALSE(before.empty());

  auto api = view::LibraryApi::open(library);
  ASSERT_FALSE(api.ok());
  EXPECT_NE(api.error().message.find("schema version 1 needs migrating"), std::string::npos) << api.error().message;
  EXPECT_NE(api.error().message.find("open it once for writing"), std::string::npos) << api.error().message;
  EXPECT_EQ(file_bytes(library), before);

  // `motionwave view` says so in one line and exits 1, serving nothing.
  const RunResult served = run_motionwave({"--library", library.string(), "view", "--port", "0"}, dir);
  EXPECT_EQ(served.status, 1);
  EXPECT_TRUE(served.out.empty()) << served.out;
  EXPECT_EQ(std::count(served.err.begin(), served.err.end(), '\n'), 1) << served.err;
  EXPECT_NE(served.err.find("open it once for writing"), std::string::npos) << served.err;
  EXPECT_EQ(file_bytes(library), before);
}

TEST(ViewLibraryAccess, ReadsThroughAReadOnlyConnectionAndSavesThroughAWritableOne) {
  const std::filesystem::path dir = scratch_dir("rw");
  const std::filesystem::path library = make_library(dir);
  auto api = view::LibraryApi::open(library);
  ASSERT_TRUE(api.ok()) << api.error().message;

  // What every route reads through refuses a write.
  const Status planted = (*api)->with_library([](Library& reading) -> Status {
    EXPECT_TRUE(reading.read_only());
    auto id = reading.save_composition("planted", R"({"version": 1, "steps": []})");
    if (!id) return id.error();
    return {};
  });
  ASSERT_FALSE(planted.ok());
  EXPECT_NE(planted.error().message.find("read-only"), std::string::npos) << planted.error().message;

  // A compose asked to save opens the file for writing, saves, and is then listed.
  const view::Reply saved = (*api)->compose(R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "phrase"})");
  ASSERT_EQ(saved.status, 200) << saved.body;
  const nlohmann::json reply = nlohmann::json::parse(saved.body);
  ASSERT_TRUE(reply["saved_composition"].is_number_integer()) << saved.body;
  const nlohmann::json listed = nlohmann::json::parse((*api)->compositions().body);
  ASSERT_EQ(listed["compositions"].size(), 1u) << listed.dump();
  EXPECT_EQ(listed["compositions"][0]["name"], "phrase");
  EXPECT_EQ(listed["compositions"][0]["id"], reply["saved_composition"]);
  EXPECT_EQ(
      (*api)->composed_info(view::OwnerKind::Composition, std::to_string(reply["saved_composition"].get<int>())).status,
      200);
  // The name is taken now: a second save is refused, and the writable open it made is closed again.
  const view::Reply again = (*api)->compose(R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "phrase"})");
  EXPECT_EQ(again.status, 400) << again.body;
  EXPECT_NE(again.body.find("exists"), std::string::npos) << again.body;
  EXPECT_EQ(nlohmann::json::parse((*api)->compositions().body)["compositions"].size(), 1u);
  const RunResult command = run_motionwave({"--library", library.string(), "list", "compositions"}, dir);
  EXPECT_EQ(command.status, 0) << command.err;
  EXPECT_NE(command.out.find("phrase"), std::string::npos) << command.out;
  EXPECT_EQ(run_motionwave({"--library", library.string(), "check"}, dir).status, 0);
}

}  // namespace
}  // namespace mw::testing

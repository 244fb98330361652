// How the viewer holds its library: every read through a read-only connection (an older schema refused, not
// migrated, its file left byte for byte), the one write (a compose's "save") through a writable open made for it
// alone, and, served by a user who cannot write the library's folder (`nobody`, through setpriv), a library opened
// `immutable` that another user then writes: the viewer's answers follow the file, and a save is refused in one
// line while every read works.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "db/library.h"
#include "view/api.h"
#include "view/http_get.h"
#include "view_process.h"

namespace mw::testing {
namespace {

TEST(ViewLibraryAccess, AnOlderSchemaIsRefusedAndLeftAsItWas) {
  const std::filesystem::path dir = scratch_dir("old");
  const std::filesystem::path library = dir / "old.db";
  std::filesystem::copy_file(std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite", library);
  const std::string before = read_text(library);
  ASSERT_FALSE(before.empty());

  auto api = view::LibraryApi::open(library);
  ASSERT_FALSE(api.ok());
  EXPECT_NE(api.error().message.find("schema version 1 needs migrating"), std::string::npos) << api.error().message;
  EXPECT_NE(api.error().message.find("open it once for writing"), std::string::npos) << api.error().message;
  EXPECT_EQ(read_text(library), before);

  // `motionwave view` says so in one line and exits 1, serving nothing.
  const RunResult served = run_motionwave({"--library", library.string(), "view", "--port", "0"}, dir);
  EXPECT_EQ(served.status, 1);
  EXPECT_TRUE(served.out.empty()) << served.out;
  EXPECT_EQ(std::count(served.err.begin(), served.err.end(), '\n'), 1) << served.err;
  EXPECT_NE(served.err.find("open it once for writing"), std::string::npos) << served.err;
  EXPECT_EQ(read_text(library), before);
}

TEST(ViewLibraryAccess, ReadsThroughAReadOnlyConnectionAndSavesThroughAWritableOne) {
  const std::filesystem::path dir = scratch_dir("rw");
  const std::filesystem::path library = make_walk_library(dir);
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
  EXPECT_EQ(again.status, 409) << again.body;  // Conflict: the name is taken
  EXPECT_NE(again.body.find("exists"), std::string::npos) << again.body;
  EXPECT_EQ(nlohmann::json::parse((*api)->compositions().body)["compositions"].size(), 1u);
  const RunResult command = run_motionwave({"--library", library.string(), "list", "compositions"}, dir);
  EXPECT_EQ(command.status, 0) << command.err;
  EXPECT_NE(command.out.find("phrase"), std::string::npos) << command.out;
  EXPECT_EQ(run_motionwave({"--library", library.string(), "check"}, dir).status, 0);
}

nlohmann::json json_at(int port, const std::string& target) {
  const HttpReply reply = http_get(port, target);
  EXPECT_EQ(reply.status, 200) << target << ": " << reply.body;
  return nlohmann::json::parse(reply.body, nullptr, false);
}

// The takes as /api/library counts them, as /api/takes lists them, and how many of those listed answer 200.
void expect_takes(int port, size_t count) {
  EXPECT_EQ(json_at(port, "/api/library")["takes"], count);
  const nlohmann::json takes = json_at(port, "/api/takes")["takes"];
  ASSERT_EQ(takes.size(), count) << takes.dump();
  for (const auto& take : takes) {
    const std::string target = "/api/takes/" + std::to_string(take["id"].get<int>());
    EXPECT_EQ(http_get(port, target).status, 200) << target;
    EXPECT_EQ(http_get(port, target + "/frames").status, 200) << target;
  }
}

// The per-run token the page carries (<meta name="motionwave-token" content="...">).
std::string page_token(int port) {
  const std::string page = http_get(port, "/").body;
  const std::string marker = "name=\"motionwave-token\" content=\"";
  const size_t at = page.find(marker);
  if (at == std::string::npos) return "";
  const size_t begin = at + marker.size();
  return page.substr(begin, page.find('"', begin) - begin);
}

// A fresh folder in the system's temporary folder (which every user may reach, where the build tree's folders may
// not be), removed with the object.
class ReachableFolder {
 public:
  ReachableFolder() {
    std::string name = (std::filesystem::temp_directory_path() / "mw-view-access-XXXXXX").string();
    if (mkdtemp(name.data()) != nullptr) path_ = name;
  }
  ~ReachableFolder() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(ViewLibraryAccess, AnImmutableLibraryWrittenByAnotherUserIsReadAgain) {
  if (geteuid() != 0 || access("/usr/bin/setpriv", X_OK) != 0) GTEST_SKIP() << "needs root and setpriv";
  const ReachableFolder folder;
  ASSERT_FALSE(folder.path().empty());
  const std::filesystem::path dir = folder.path();
  const std::filesystem::path library = make_walk_library(dir);
  // Root's folder and file, which nobody may read but not write; cleanly closed, so the viewer opens it immutable.
  std::filesystem::permissions(dir, std::filesystem::perms(0755));
  std::filesystem::permissions(library, std::filesystem::perms(0644));
  ASSERT_FALSE(std::filesystem::exists(library.string() + "-wal"));
  // As nobody (setpriv): root's library in root's folder, readable and not writable.
  std::vector<std::string> as_nobody{"/usr/bin/setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups"};
  const std::string reach =
      "/usr/bin/setpriv --reuid=nobody --regid=nogroup --clear-groups test -r " + library.string();
  if (std::system(reach.c_str()) != 0) GTEST_SKIP() << "nobody cannot reach " << library;
  for (const std::string& arg : view_command(library.string(), {"--port", "0"})) as_nobody.push_back(arg);
  ViewProcess viewer(dir, as_nobody);
  const int port = viewer.port();
  ASSERT_GT(port, 0) << viewer.err();
  expect_takes(port, 1);

  // A save is refused in one line (the viewer's user cannot write the library), and reading goes on.
  const HttpReply save =
      http_request(port, "POST", "/api/compose", R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "phrase"})",
                   page_headers(port, page_token(port)));
  EXPECT_EQ(save.status, 403) << save.body;
  const nlohmann::json refusal = nlohmann::json::parse(save.body, nullptr, false);
  ASSERT_TRUE(refusal.contains("error")) << save.body;
  const std::string message = refusal["error"];
  EXPECT_NE(message.find("cannot write the library lib.db"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  expect_takes(port, 1);

  // Another user (root) imports a take and closes the file: the same -wal-less file, another size and time.
  const RunResult imported =
      run_motionwave({"--library", library.string(), "import", data_path("bvh/cmu131/131_03.bvh").string()}, dir);
  ASSERT_EQ(imported.status, 0) << imported.err;
  expect_takes(port, 2);

  // Root writes again while holding the file open: the -wal stays beside it, and the viewer reads through it.
  auto holder = Library::open(library, OpenMode::MustExist);
  ASSERT_TRUE(holder.ok()) << holder.error().message;
  ASSERT_TRUE(holder->list_takes().ok());
  const RunResult third =
      run_motionwave({"--library", library.string(), "import", data_path("bvh/cmu05/005_02.bvh").string()}, dir);
  ASSERT_EQ(third.status, 0) << third.err;
  EXPECT_TRUE(std::filesystem::exists(library.string() + "-wal"));
  expect_takes(port, 3);
  const RunResult fourth =
      run_motionwave({"--library", library.string(), "import", data_path("bvh/cmu05/005_06.bvh").string()}, dir);
  ASSERT_EQ(fourth.status, 0) << fourth.err;
  expect_takes(port, 4);

  EXPECT_EQ(viewer.interrupt(), 0);
  EXPECT_EQ(viewer.err().find("error"), std::string::npos) << viewer.err();
  EXPECT_EQ(run_motionwave({"--library", library.string(), "check"}, dir).status, 0);
}

}  // namespace
}  // namespace mw::testing

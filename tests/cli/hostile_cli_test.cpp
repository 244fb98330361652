// Hostile command lines (issue 16), run as a user runs them in a scratch folder: outputs that would destroy the
// archive, special files and links as inputs, failures that must leave the library unchanged, read-only archives.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/library_cli_support.h"
#include "common/test_data.h"
#include "db/library.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using mw::testing::data_path;
using mw::testing::RunResult;
using nlohmann::json;

class HostileCli : public mw::testing::ArchiveCliTest {
 protected:
  void SetUp() override {
    ArchiveCliTest::SetUp();
    walk_ = data_path("bvh/wspr/walk.bvh").string();
    ASSERT_EQ(run({"import", walk_}).status, 0);
    before_ = dump();
  }
  // Exit 1 with one line naming `expected`, never an internal error, and the library as it was.
  void expect_refused(const std::vector<std::string>& args, const std::string& expected) {
    expect_one_line_refusal(run(args), {expected});
  }
  std::string walk_;
};

TEST_F(HostileCli, AnOutputNeverReplacesTheLibraryOrItsFiles) {
  const std::string index = library_ + ".poseindex";
  for (const std::string& out : {library_, library_ + "-wal", library_ + "-shm", index}) {
    expect_refused({"export", "take", "1", "--out", out, "--force"}, "an output never replaces it");
  }
  // The same file under another name: a hard link is the library by device and inode.
  ASSERT_EQ(::link(library_.c_str(), (dir_ / "alias.bvh").c_str()), 0);
  expect_refused({"export", "take", "1", "--out", (dir_ / "alias.bvh").string(), "--force"}, "is the library");
  // Relative, and through every command that writes --out.
  expect_refused({"laban", "render", "--file", data_path("laban/lbn/mw_arms_support.lbn").string(), "--out", "./lib.db",
                  "--force"},
                 "is the library");
  expect_refused({"laban", "generate", "take", "1", "--out", "lib.db", "--force"}, "is the library");
  expect_refused({"compose", "take:1:0-100", "take:1:100-200", "--join", "end", "--out", "lib.db", "--force"},
                 "is the library");
  EXPECT_TRUE(Library::open(library_, OpenMode::MustExist).ok());
}

TEST_F(HostileCli, AnExistingOutputNeedsForceAndSpecialOnesAreRefused) {
  write(dir_ / "take.bvh", "mine");
  expect_refused({"export", "take", "1", "--out", "take.bvh"}, "take.bvh: exists; give --force to replace it");
  EXPECT_EQ(read(dir_ / "take.bvh"), "mine");
  ASSERT_EQ(run({"export", "take", "1", "--out", "take.bvh", "--force"}).status, 0);
  EXPECT_EQ(read(dir_ / "take.bvh").rfind("HIERARCHY", 0), 0u);

  ASSERT_EQ(::mkfifo((dir_ / "pipe.bvh").c_str(), 0600), 0);
  expect_refused({"export", "take", "1", "--out", "pipe.bvh", "--force"}, "is a FIFO");
  expect_refused({"export", "take", "1", "--out", "/dev/null", "--force"}, "is a character device");
  fs::create_directory(dir_ / "folder.bvh");
  expect_refused({"export", "take", "1", "--out", "folder.bvh", "--force"}, "is a directory");
  write(dir_ / "victim.txt", "keep");
  fs::create_symlink("victim.txt", dir_ / "link.bvh");
  expect_refused({"export", "take", "1", "--out", "link.bvh", "--force"}, "is a symbolic link");
  EXPECT_EQ(read(dir_ / "victim.txt"), "keep");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.bvh"));
  expect_refused({"export", "take", "1", "--out", "/no/such/dir/x.bvh"}, "cannot create a file in /no/such/dir");
}

TEST_F(HostileCli, APlantedPartFileIsNeverFollowedAndLeftoversGo) {
  write(dir_ / "victim.txt", "keep");
  fs::create_symlink("victim.txt", dir_ / "out.bvh.part");
  ASSERT_EQ(run({"export", "take", "1", "--out", "out.bvh"}).status, 0);
  EXPECT_EQ(read(dir_ / "victim.txt"), "keep");
  EXPECT_EQ(read(dir_ / "out.bvh").rfind("HIERARCHY", 0), 0u);
  // A killed run's temporary (pid 2^22 - 1 is above Linux's default pid_max) is removed by the next write.
  write(dir_ / "out2.bvh.part-4194303-a1b2c3", "half");
  ASSERT_EQ(run({"export", "take", "1", "--out", "out2.bvh"}).status, 0);
  EXPECT_FALSE(fs::exists(dir_ / "out2.bvh.part-4194303-a1b2c3"));
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.find(".part-") == std::string::npos) << name;
  }
}

TEST_F(HostileCli, DashWritesStandardOutput) {
  const RunResult bvh = run({"export", "take", "1", "--out", "-"});
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  EXPECT_EQ(bvh.out.rfind("HIERARCHY", 0), 0u);
  EXPECT_NE(bvh.err.find("to standard output"), std::string::npos) << bvh.err;
  EXPECT_FALSE(fs::exists(dir_ / "-"));
  const RunResult score = run({"laban", "generate", "take", "1", "--out", "-"});
  ASSERT_EQ(score.status, 0) << score.err;
  EXPECT_TRUE(json::accept(score.out)) << score.out.substr(0, 200);
  const RunResult svg =
      run({"laban", "render", "--file", data_path("laban/lbn/mw_arms_support.lbn").string(), "--out", "-"});
  ASSERT_EQ(svg.status, 0) << svg.err;
  EXPECT_NE(svg.out.find("<svg"), std::string::npos);
  expect_refused({"export", "take", "1", "--out", "-", "--json"}, "leave out --json");
}

TEST_F(HostileCli, AFailedOutputLeavesTheLibraryUnchanged) {
  // compose --save with an output that cannot be written: nothing saved, so the retry is not refused.
  expect_refused(
      {"compose", "take:1:0-100", "take:1:100-200", "--join", "end", "--save", "duet", "--out", "/no/dir/x.bvh"},
      "/no/dir/x.bvh");
  const RunResult retry =
      run({"compose", "take:1:0-100", "take:1:100-200", "--join", "end", "--save", "duet", "--out", "x.bvh"});
  EXPECT_EQ(retry.status, 0) << retry.err;
  before_ = dump();
  expect_refused({"laban", "generate", "take", "1", "--save", "--out", "/no/dir/x.json"}, "/no/dir/x.json");
  const RunResult no_score = run({"laban", "export", "take", "1", "--out", "score.json"});
  EXPECT_EQ(no_score.status, 1);
  EXPECT_NE(no_score.err.find("has no score"), std::string::npos) << no_score.err;
}

TEST_F(HostileCli, SpecialFilesAsInputsAreRefusedAtOnce) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo.bvh").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir_ / "fifo.csv").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir_ / "fifo.json").c_str(), 0600), 0);
  // import reports a refused file among its failures (exit 1); the message names it and the reason.
  for (const std::string& input : {(dir_ / "fifo.bvh").string(), std::string("/dev/zero")}) {
    const RunResult imported = run({"import", input, "--unit", "cm"});
    EXPECT_EQ(imported.status, 1) << imported.err;
    EXPECT_EQ(imported.err.find("internal error"), std::string::npos) << imported.err;
    EXPECT_EQ(dump(), before_);
  }
  expect_refused({"import", "--manifest", "fifo.csv"}, "fifo.csv: is a FIFO");
  expect_refused({"compose", "--recipe", "/dev/zero"}, "/dev/zero: is a character device");
  write(dir_ / "recipe.json", R"({"format": "motionwave-recipe", "version": 1, "clips": [
    {"ref": "take:1:0-100", "score": "fifo.json"}, {"ref": "take:1:100-200", "join": {"join": "end"}}]})");
  expect_refused({"compose", "--recipe", "recipe.json"}, "fifo.json: is a FIFO");
  expect_refused({"laban", "import", "/dev/urandom", "--take", "1"}, "/dev/urandom: is a character device");
  expect_refused({"laban", "render", "--file", "fifo.json", "--out", "x.svg"}, "fifo.json: is a FIFO");
  EXPECT_FALSE(fs::exists(dir_ / "x.svg"));
}

TEST_F(HostileCli, OddNumbersAndLinkLoopsAreOneLineNotAnInternalError) {
  write(dir_ / "big.json", R"({"format": "motionwave-recipe", "version": 1e309, "clips": []})");
  expect_refused({"compose", "--recipe", "big.json"}, "big.json");
  write(dir_ / "score.json", R"({"format": "motionwave-laban", "version": 1, "tempo_bpm": 1e309, "symbols": []})");
  expect_refused({"laban", "import", "score.json", "--take", "1"}, "score.json");
  fs::create_symlink("loop2.db", dir_ / "loop1.db");
  fs::create_symlink("loop1.db", dir_ / "loop2.db");
  for (const std::vector<std::string>& args : {std::vector<std::string>{"list", "takes"}, {"init"}, {"check"}}) {
    std::vector<std::string> full{"--library", (dir_ / "loop1.db").string()};
    full.insert(full.end(), args.begin(), args.end());
    const RunResult result = mw::testing::run_motionwave(full, dir_);
    EXPECT_EQ(result.status, 1) << args[0] << ": " << result.err;
    EXPECT_NE(result.err.find("motionwave: " + (dir_ / "loop1.db").string() + ": "), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("symbolic links"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("internal error"), std::string::npos) << result.err;
  }
}

TEST_F(HostileCli, ImplausibleRatesAreRefusedOnImport) {
  std::string text = read(walk_);
  const size_t at = text.find("Frame Time:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "Frame Time: 1e-300");
  write(dir_ / "fast.bvh", text);
  const RunResult result = run({"import", "fast.bvh"});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("is outside 1-10000 fps"), std::string::npos) << result.err;
  EXPECT_EQ(dump(), before_);
}

// A library the user cannot write: reading commands work, writes say read-only. Under root (which writes
// anything) the commands run as `nobody` through setpriv; skipped where neither is possible.
class ReadOnlyLibrary : public HostileCli {
 protected:
  RunResult run_unprivileged(std::vector<std::string> args) {
    args.insert(args.begin(), {"--library", library_});
    const std::string prefix = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups" : "";
    return mw::testing::run_motionwave(args, dir_, prefix);
  }
  void make_read_only(bool folder_too) {
    // A read-write open and close checkpoints and removes the -wal and -shm the read-only dumps may have left, as a
    // cleanly closed library has none. Exports go to a folder anyone may write.
    ASSERT_TRUE(Library::open(library_, OpenMode::MustExist).ok());
    ASSERT_FALSE(fs::exists(library_ + "-wal"));
    fs::create_directory(dir_ / "out");
    ASSERT_EQ(::chmod((dir_ / "out").c_str(), 0777), 0);
    ASSERT_EQ(::chmod(library_.c_str(), 0444), 0);
    // The folder: writable by the command's user (so SQLite may make its -shm), or by nobody.
    ASSERT_EQ(::chmod(dir_.c_str(), folder_too ? 0555 : 0777), 0);
    folder_read_only_ = folder_too;
  }
  void TearDown() override { ::chmod(dir_.c_str(), 0755); }
  bool folder_read_only_ = false;
  static std::vector<std::string> names_in(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  void check_reads_work_and_writes_refused() {
    // Only stderr.txt (written by the test's shell) may appear beside the library.
    std::vector<std::string> names = names_in(dir_);
    names.push_back("stderr.txt");
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    const RunResult list = run_unprivileged({"list", "takes"});
    EXPECT_EQ(list.status, 0) << list.err;
    EXPECT_NE(list.out.find("walk.bvh"), std::string::npos) << list.out;
    EXPECT_EQ(run_unprivileged({"show", "take", "1"}).status, 0);
    EXPECT_EQ(run_unprivileged({"search", "walk"}).status, 0);
    const RunResult check = run_unprivileged({"check"});
    EXPECT_EQ(check.status, 0) << check.out << check.err;
    EXPECT_EQ(check.out.find("fts"), std::string::npos) << check.out;
    const RunResult exported = run_unprivileged({"export", "take", "1", "--out", "out/take.bvh"});
    EXPECT_EQ(exported.status, 0) << exported.err;
    const RunResult write = run_unprivileged({"laban", "generate", "take", "1", "--save"});
    EXPECT_EQ(write.status, 1);
    EXPECT_NE(write.err.find("the library is read-only"), std::string::npos) << write.err;
    EXPECT_EQ(std::count(write.err.begin(), write.err.end(), '\n'), 1) << write.err;
    if (folder_read_only_) {
      EXPECT_EQ(names_in(dir_), names);  // opened immutable: no -wal, no -shm
    }
    EXPECT_EQ(dump(), before_);
  }
};

TEST_F(ReadOnlyLibrary, AReadOnlyFileIsReadAndNeverWritten) {
  if (::geteuid() == 0 && std::system("setpriv --reuid=65534 --regid=65534 --clear-groups true") != 0) {
    GTEST_SKIP() << "running as root without setpriv: cannot make a file read-only for the command";
  }
  make_read_only(false);
  check_reads_work_and_writes_refused();
}

TEST_F(ReadOnlyLibrary, AReadOnlyFolderIsReadAndNeverWritten) {
  if (::geteuid() == 0 && std::system("setpriv --reuid=65534 --regid=65534 --clear-groups true") != 0) {
    GTEST_SKIP() << "running as root without setpriv: cannot make a folder read-only for the command";
  }
  make_read_only(true);
  check_reads_work_and_writes_refused();
}

}  // namespace
}  // namespace mw

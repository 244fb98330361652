// Bounded reads of regular files and temporaries that are never predictable or followed (issue 16), in a scratch
// folder with real FIFOs, devices and symbolic links.
#include "motion/file_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "common/test_data.h"

namespace mw {
namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A pid that ran and has exited (its number is not reused this quickly).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(ReadRegularFile, ReadsAFileAndFollowsALinkToOne) {
  const fs::path dir = testing::scratch_dir("io");
  write_text(dir / "a.txt", "hello");
  fs::create_symlink("a.txt", dir / "link.txt");
  auto bytes = read_regular_file(dir / "link.txt", 100);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  EXPECT_EQ(*bytes, "hello");
}

TEST(ReadRegularFile, RefusesSpecialFilesWithoutBlocking) {
  const fs::path dir = testing::scratch_dir("io");
  ASSERT_EQ(::mkfifo((dir / "pipe.bvh").c_str(), 0600), 0);
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {dir / "pipe.bvh", "is a FIFO"},
      {"/dev/zero", "is a character device"},
      {"/dev/urandom", "is a character device"},
      {dir, "is a directory"},
  };
  for (const auto& [path, expected] : cases) {
    auto bytes = read_regular_file(path, 1 << 20);
    ASSERT_FALSE(bytes.ok()) << path;
    EXPECT_EQ(bytes.error().message, path.string() + ": " + expected + ", expected a regular file");
  }
}

TEST(ReadRegularFile, RefusesAFileOverTheLimitAndALinkLoop) {
  const fs::path dir = testing::scratch_dir("io");
  write_text(dir / "big.bvh", std::string(2048, 'x'));
  auto big = read_regular_file(dir / "big.bvh", 1024);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error().message,
            (dir / "big.bvh").string() + ": is 2048 bytes, over the 1024 bytes limit for this input");
  EXPECT_TRUE(read_regular_file(dir / "big.bvh", 2048).ok());
  fs::create_symlink("loop2", dir / "loop1");
  fs::create_symlink("loop1", dir / "loop2");
  auto loop = read_regular_file(dir / "loop1", 1024);
  ASSERT_FALSE(loop.ok());
  EXPECT_NE(loop.error().message.find("symbolic links"), std::string::npos) << loop.error().message;
  EXPECT_FALSE(read_regular_file(dir / "absent", 1024).ok());
}

TEST(TemporaryFile, PublishesByRenameAndLeavesNothingBehind) {
  const fs::path dir = testing::scratch_dir("io");
  const fs::path target = dir / "out.bvh";
  write_text(target, "old");
  {
    auto temporary = TemporaryFile::create(target);
    ASSERT_TRUE(temporary.ok()) << temporary.error().message;
    const std::string name = temporary->path().filename().string();
    EXPECT_EQ(name.rfind("out.bvh.part-" + std::to_string(::getpid()) + "-", 0), 0u) << name;
    EXPECT_EQ(read_text(target), "old");  // untouched until published
    ASSERT_TRUE(temporary->write("new").ok());
    ASSERT_TRUE(temporary->publish().ok());
  }
  EXPECT_EQ(read_text(target), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  {
    auto abandoned = TemporaryFile::create(target);
    ASSERT_TRUE(abandoned.ok());
    ASSERT_TRUE(abandoned->write("half").ok());
  }  // not published: removed
  EXPECT_EQ(read_text(target), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(TemporaryFile, TwoWritersGetTwoNamesAndAPlantedLinkIsNotFollowed) {
  const fs::path dir = testing::scratch_dir("io");
  const fs::path target = dir / "out.json";
  write_text(dir / "victim.txt", "keep me");
  // The old predictable name, planted as a link to a victim.
  fs::create_symlink("victim.txt", dir / "out.json.part");
  auto a = TemporaryFile::create(target);
  auto b = TemporaryFile::create(target);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a->path(), b->path());
  ASSERT_TRUE(a->write("a").ok());
  ASSERT_TRUE(a->publish().ok());
  EXPECT_EQ(read_text(target), "a");
  EXPECT_EQ(read_text(dir / "victim.txt"), "keep me");
  EXPECT_TRUE(fs::is_symlink(dir / "out.json.part"));
}

TEST(TemporaryFile, LeftoversOfDeadWritersAreRemovedOthersKept) {
  const fs::path dir = testing::scratch_dir("io");
  const fs::path target = dir / "lib.db.poseindex";
  const std::string dead = std::to_string(dead_pid());
  write_text(dir / ("lib.db.poseindex.part-" + dead + "-abc123"), "killed");
  write_text(dir / ("lib.db.poseindex.part-" + dead), "killed, older name");
  const fs::path live = dir / ("lib.db.poseindex.part-" + std::to_string(::getppid()) + "-xyz789");
  write_text(live, "running");
  write_text(dir / "lib.db.poseindex.part-notapid", "not ours");
  write_text(dir / ("other.bvh.part-" + dead + "-abc123"), "another target");
  EXPECT_EQ(remove_stale_temporaries(target), 2);
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(dir / "lib.db.poseindex.part-notapid"));
  EXPECT_TRUE(fs::exists(dir / ("other.bvh.part-" + dead + "-abc123")));
  EXPECT_FALSE(fs::exists(dir / ("lib.db.poseindex.part-" + dead + "-abc123")));
}

TEST(TemporaryFile, AMissingFolderIsOneClearError) {
  auto temporary = TemporaryFile::create("/no/such/dir/x.bvh");
  ASSERT_FALSE(temporary.ok());
  EXPECT_EQ(temporary.error().message,
            "/no/such/dir/x.bvh: cannot create a file in /no/such/dir: No such file or directory");
}

}  // namespace
}  // namespace mw

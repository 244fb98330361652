// `motionwave view` as a user runs it: the address as the first line of standard output, --open running
// $BROWSER or xdg-open with that address (stub programs first in PATH record what they were given), the warning
// for a host other than loopback, and a clean exit 0 on SIGINT.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "view_process.h"

namespace mw::testing {
namespace {

// A shell script that writes its arguments, one a line, to `record`.
void write_recording_stub(const std::filesystem::path& script, const std::filesystem::path& record) {
  std::ofstream(script) << "#!/bin/sh\nprintf '%s\\n' \"$@\" > '" << record.string() << ".part'\nmv '"
                        << record.string() << ".part' '" << record.string() << "'\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
}

// Waits up to 20 s for a file to appear and returns its text.
std::string wait_for_file(const std::filesystem::path& path) {
  for (int i = 0; i < 200 && !std::filesystem::exists(path); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return read_text(path);
}

class ViewCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("view");
    library_ = (dir_ / "lib.db").string();
    const RunResult init = run_motionwave({"--library", library_, "init"}, dir_);
    ASSERT_EQ(init.status, 0) << init.err;
    std::filesystem::create_directories(dir_ / "bin");
    path_ = (dir_ / "bin").string() + ":" + (std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin");
  }
  std::filesystem::path dir_;
  std::string library_;
  std::string path_;
};

TEST_F(ViewCommandTest, OpenRunsXdgOpenWithTheAddress) {
  write_recording_stub(dir_ / "bin" / "xdg-open", dir_ / "opened.txt");
  ViewProcess view(dir_, view_command(library_, {"--port", "0", "--open"}), {{"PATH", path_}, {"BROWSER", ""}});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(url.back(), '/');
  EXPECT_EQ(wait_for_file(dir_ / "opened.txt"), url + "\n") << view.err();
  EXPECT_EQ(view.interrupt(), 0) << view.err();
}

TEST_F(ViewCommandTest, OpenPrefersBrowser) {
  write_recording_stub(dir_ / "bin" / "xdg-open", dir_ / "xdg-opened.txt");
  write_recording_stub(dir_ / "bin" / "my-browser", dir_ / "opened.txt");
  ViewProcess view(dir_, view_command(library_, {"--port", "0", "--open"}),
                   {{"PATH", path_}, {"BROWSER", "my-browser:other"}});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(wait_for_file(dir_ / "opened.txt"), url + "\n") << view.err();
  EXPECT_FALSE(std::filesystem::exists(dir_ / "xdg-opened.txt"));
  EXPECT_EQ(view.interrupt(), 0) << view.err();
}

TEST_F(ViewCommandTest, OpenWithoutABrowserStillServes) {
  ViewProcess view(dir_, view_command(library_, {"--port", "0", "--open"}),
                   {{"PATH", (dir_ / "bin").string()}, {"BROWSER", (dir_ / "bin" / "absent").string()}});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(view.interrupt(), 0);
  EXPECT_NE(view.err().find("cannot run"), std::string::npos) << view.err();
}

TEST_F(ViewCommandTest, WithoutOpenNothingIsRun) {
  write_recording_stub(dir_ / "bin" / "xdg-open", dir_ / "opened.txt");
  ViewProcess view(dir_, view_command(library_, {"--port", "0"}), {{"PATH", path_}, {"BROWSER", ""}});
  ASSERT_EQ(view.first_line().rfind("http://127.0.0.1:", 0), 0u) << view.err();
  EXPECT_EQ(view.interrupt(), 0);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "opened.txt"));
}

TEST_F(ViewCommandTest, AnyOtherHostIsWarnedAbout) {
  ViewProcess view(dir_, view_command(library_, {"--host", "0.0.0.0", "--port", "0"}), {});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://0.0.0.0:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(view.interrupt(), 0);
  EXPECT_NE(view.err().find("warning: serving on 0.0.0.0, not loopback"), std::string::npos) << view.err();
}

}  // namespace
}  // namespace mw::testing

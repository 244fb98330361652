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

namespace mw::testing {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A shell script that writes its arguments, one a line, to `record`.
void write_recording_stub(const std::filesystem::path& script, const std::filesystem::path& record) {
  std::ofstream(script) << "#!/bin/sh\nprintf '%s\\n' \"$@\" > '" << record.string() << ".part'\nmv '"
                        << record.string() << ".part' '" << record.string() << "'\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
}

// `motionwave --library LIBRARY view ARGS...` running in the background with `environment` added, its standard
// error in a file.
class ViewProcess {
 public:
  ViewProcess(const std::filesystem::path& dir, const std::string& library, const std::vector<std::string>& args,
              const std::vector<std::pair<std::string, std::string>>& environment)
      : err_path_(dir / "view.err") {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      FILE* err = std::freopen(err_path_.c_str(), "w", stderr);
      (void)err;
      for (const auto& [name, value] : environment) {
        if (value.empty()) {
          unsetenv(name.c_str());
        } else {
          setenv(name.c_str(), value.c_str(), 1);
        }
      }
      std::vector<std::string> all{MW_MOTIONWAVE_BIN, "--library", library, "view"};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& arg : all) argv.push_back(arg.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    out_ = out[0];
  }
  ~ViewProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }

  // The first line of standard output, waiting up to 60 s for it.
  std::string first_line() {
    std::string line;
    char c = 0;
    while (line.empty() || line.back() != '\n') {
      pollfd wait{out_, POLLIN, 0};
      if (poll(&wait, 1, 60000) <= 0 || read(out_, &c, 1) != 1) break;
      line += c;
    }
    if (!line.empty() && line.back() == '\n') line.pop_back();
    return line;
  }

  // Sends SIGINT and returns the exit status (or -1 when the process did not exit normally).
  int interrupt() {
    kill(pid_, SIGINT);
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string err() const { return read_text(err_path_); }

 private:
  std::filesystem::path err_path_;
  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
};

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
  ViewProcess view(dir_, library_, {"--port", "0", "--open"}, {{"PATH", path_}, {"BROWSER", ""}});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(url.back(), '/');
  EXPECT_EQ(wait_for_file(dir_ / "opened.txt"), url + "\n") << view.err();
  EXPECT_EQ(view.interrupt(), 0) << view.err();
}

TEST_F(ViewCommandTest, OpenPrefersBrowser) {
  write_recording_stub(dir_ / "bin" / "xdg-open", dir_ / "xdg-opened.txt");
  write_recording_stub(dir_ / "bin" / "my-browser", dir_ / "opened.txt");
  ViewProcess view(dir_, library_, {"--port", "0", "--open"}, {{"PATH", path_}, {"BROWSER", "my-browser:other"}});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(wait_for_file(dir_ / "opened.txt"), url + "\n") << view.err();
  EXPECT_FALSE(std::filesystem::exists(dir_ / "xdg-opened.txt"));
  EXPECT_EQ(view.interrupt(), 0) << view.err();
}

TEST_F(ViewCommandTest, OpenWithoutABrowserStillServes) {
  ViewProcess view(dir_, library_, {"--port", "0", "--open"},
                   {{"PATH", (dir_ / "bin").string()}, {"BROWSER", (dir_ / "bin" / "absent").string()}});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(view.interrupt(), 0);
  EXPECT_NE(view.err().find("cannot run"), std::string::npos) << view.err();
}

TEST_F(ViewCommandTest, WithoutOpenNothingIsRun) {
  write_recording_stub(dir_ / "bin" / "xdg-open", dir_ / "opened.txt");
  ViewProcess view(dir_, library_, {"--port", "0"}, {{"PATH", path_}, {"BROWSER", ""}});
  ASSERT_EQ(view.first_line().rfind("http://127.0.0.1:", 0), 0u) << view.err();
  EXPECT_EQ(view.interrupt(), 0);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "opened.txt"));
}

TEST_F(ViewCommandTest, AnyOtherHostIsWarnedAbout) {
  ViewProcess view(dir_, library_, {"--host", "0.0.0.0", "--port", "0"}, {});
  const std::string url = view.first_line();
  ASSERT_EQ(url.rfind("http://0.0.0.0:", 0), 0u) << url << "\n" << view.err();
  EXPECT_EQ(view.interrupt(), 0);
  EXPECT_NE(view.err().find("warning: serving on 0.0.0.0, not loopback"), std::string::npos) << view.err();
}

}  // namespace
}  // namespace mw::testing

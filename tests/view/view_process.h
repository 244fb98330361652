// Shared by the viewer's tests: a library of one real take made by the command, and `motionwave view` running as a
// child process (its address read from the first line of standard output, its standard error kept in a file).
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_support.h"
#include "common/test_data.h"

namespace mw::testing {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A library made by the command in `dir` (created if missing), holding data/bvh/wspr/walk.bvh as take 1.
inline std::filesystem::path make_walk_library(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::string library = (dir / "lib.db").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--library", library, "init"},
        {"--library", library, "import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk"}}) {
    const RunResult result = run_motionwave(args, dir);
    EXPECT_EQ(result.status, 0) << result.err;
  }
  return library;
}

// `motionwave --library LIBRARY view ARGS...` as a command line.
inline std::vector<std::string> view_command(const std::string& library, const std::vector<std::string>& args) {
  std::vector<std::string> command{MW_MOTIONWAVE_BIN, "--library", library, "view"};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

// A command line run in the background in `dir` with `environment` set (an empty value unsets the variable), its
// standard error in DIR/view.err. Killed when the object goes, unless interrupt() ended it.
class ViewProcess {
 public:
  ViewProcess(const std::filesystem::path& dir, std::vector<std::string> command,
              const std::vector<std::pair<std::string, std::string>>& environment = {})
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
      if (chdir(dir.c_str()) != 0) _exit(126);
      for (const auto& [name, value] : environment) {
        if (value.empty()) {
          unsetenv(name.c_str());
        } else {
          setenv(name.c_str(), value.c_str(), 1);
        }
      }
      std::vector<char*> argv;
      for (std::string& arg : command) argv.push_back(arg.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    out_ = out[0];
  }
  ViewProcess(const ViewProcess&) = delete;
  ViewProcess& operator=(const ViewProcess&) = delete;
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

  // The port of the address on the first line of standard output, or 0.
  int port() {
    const std::string line = first_line();
    const size_t colon = line.rfind(':');
    return colon == std::string::npos ? 0 : std::atoi(line.c_str() + colon + 1);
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

}  // namespace mw::testing

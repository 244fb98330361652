// A viewer for a test suite: a scratch folder (one per process: CTest runs each test in its own process, several at
// once) with a library the motionwave command builds, and a real ViewServer on a free loopback port serving it from
// a thread of its own.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_support.h"
#include "view/server.h"

namespace mw::testing {

class SuiteServer {
 public:
  // Makes the folder MW_TEST_TMP/NAME.PID, runs each of `commands` there (motionwave's arguments after `--library
  // LIB`), then serves LIB. A command that fails fails the suite, naming it.
  void start(const std::string& name, const std::vector<std::vector<std::string>>& commands) {
    dir_ = std::filesystem::path(MW_TEST_TMP) / (name + "." + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::string library = (dir_ / "lib.db").string();
    for (const std::vector<std::string>& command : commands) {
      std::vector<std::string> args{"--library", library};
      args.insert(args.end(), command.begin(), command.end());
      const RunResult result = run_motionwave(args, dir_);
      ASSERT_EQ(result.status, 0) << "motionwave " << command.front() << ": " << result.err;
    }
    auto server = view::ViewServer::start({library, "127.0.0.1", 0});
    ASSERT_TRUE(server.ok()) << server.error().message;
    server_ = std::move(*server);
    thread_ = std::make_unique<std::thread>([this] { server_->run(); });
  }

  void stop() {
    if (server_) server_->stop();
    if (thread_) thread_->join();
    thread_.reset();
    server_.reset();
  }

  view::ViewServer& server() const { return *server_; }
  int port() const { return server_->port(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<view::ViewServer> server_;
  std::unique_ptr<std::thread> thread_;
};

}  // namespace mw::testing

// `motionwave view`'s HTTP server: the JSON API under /api/ and the embedded page, on one host and port.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "motion/result.h"

namespace mw::view {

struct ServerOptions {
  std::filesystem::path library;
  std::string host = "127.0.0.1";  // loopback only unless asked
  int port = 8470;                 // 0: a free port chosen by the system
};

class ViewServer {
 public:
  // Opens the library (kept open for the server's life) and binds the port; fails with one clear message.
  static Result<std::unique_ptr<ViewServer>> start(const ServerOptions& options);
  ~ViewServer();

  int port() const;
  // http://HOST:PORT/ (an IPv6 host in brackets).
  std::string url() const;
  // Serves until stop() is called (from another thread or a signal handler's thread).
  void run();
  void stop();

 private:
  struct Impl;
  explicit ViewServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mw::view

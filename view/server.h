// `motionwave view`'s HTTP server: the JSON API under /api/ and the embedded page, on one host and port.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "motion/result.h"
#include "view/connection_guard.h"

namespace mw::view {

struct ServerOptions {
  ServerOptions(std::filesystem::path library_ = {}, std::string host_ = "127.0.0.1", int port_ = 8470)
      : library(std::move(library_)), host(std::move(host_)), port(port_) {}
  std::filesystem::path library;
  std::string host = "127.0.0.1";  // loopback only unless asked
  int port = 8470;                 // 0: a free port chosen by the system
  // Further names the server answers to in `Host` (besides its address; see view/request_guard.h).
  std::vector<std::string> allow_hosts;
  ConnectionLimits limits;
  size_t max_request_bytes = size_t(1) << 20;  // a request body larger than this is refused with 413
};

class ViewServer {
 public:
  // Opens the library (kept open for the server's life) and binds the port, which no other socket may share;
  // fails with one clear message.
  static Result<std::unique_ptr<ViewServer>> start(const ServerOptions& options);
  ~ViewServer();

  int port() const;
  // http://HOST:PORT/ (an IPv6 host in brackets).
  std::string url() const;
  // The per-run token the page sends with every request that changes the library (X-MotionWave-Token).
  const std::string& token() const;
  // Serves until stop() is called (from another thread or a signal handler's thread), even a stop() that came
  // before run().
  void run();
  void stop();

 private:
  struct Impl;
  explicit ViewServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mw::view

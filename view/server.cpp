#include "view/server.h"

#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "view/api.h"
#include "view/request_guard.h"
#include "view/routes.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {

struct ViewServer::Impl {
  std::unique_ptr<LibraryApi> api;
  httplib::Server http;
  std::string host;
  int port = 0;
  RequestGuard guard;
  // stop() may come before run() has started listening, when httplib's own stop() does nothing: these tell it.
  std::atomic<bool> stopping{false};
  std::atomic<bool> in_run{false};
};

ViewServer::ViewServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ViewServer::~ViewServer() = default;

Result<std::unique_ptr<ViewServer>> ViewServer::start(const ServerOptions& options) {
  if (options.port < 0 || options.port > 65535) return Error{"the port must be 0-65535"};
  auto api = LibraryApi::open(options.library);
  if (!api) return api.error();
  auto impl = std::make_unique<Impl>();
  impl->api = std::move(*api);
  impl->host = options.host;
  // The port is this server's alone: httplib's default also sets SO_REUSEPORT, which lets a second server (or
  // any local user) bind the same port and take every other connection. SO_REUSEADDR alone only allows a
  // restart while old connections linger in TIME_WAIT.
  impl->http.set_socket_options([](int socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  impl->http.set_payload_max_length(options.max_request_bytes);
  if (options.port == 0) {
    impl->port = impl->http.bind_to_any_port(options.host);
    if (impl->port < 0) return Error{"cannot listen on " + options.host + " (no free port)"};
  } else {
    if (!impl->http.bind_to_port(options.host, options.port)) {
      return Error{"cannot listen on " + options.host + ":" + std::to_string(options.port) +
                   " (in use, or not an address of this machine); port 0 picks a free one"};
    }
    impl->port = options.port;
  }
  impl->guard = RequestGuard{allowed_hosts(options.host, impl->port, options.allow_hosts), random_token()};
  add_routes(impl->http, *impl->api, impl->guard);
  const ConnectionLimits limits = options.limits;
  const int port = impl->port;
  impl->http.new_task_queue = [limits, port] { return new_guarded_task_queue(limits, port); };
  impl->http.set_logger([](const httplib::Request&, const httplib::Response&) { connection_reply_written(); });
  return std::unique_ptr<ViewServer>(new ViewServer(std::move(impl)));
}

int ViewServer::port() const { return impl_->port; }

std::string ViewServer::url() const {
  const bool ipv6 = impl_->host.find(':') != std::string::npos;
  return "http://" + (ipv6 ? "[" + impl_->host + "]" : impl_->host) + ":" + std::to_string(impl_->port) + "/";
}

const std::string& ViewServer::token() const { return impl_->guard.token; }

void ViewServer::run() {
  impl_->in_run = true;
  if (!impl_->stopping) impl_->http.listen_after_bind();
  impl_->in_run = false;
}

void ViewServer::stop() {
  impl_->stopping = true;
  // run() either sees `stopping` and returns, or starts listening, which is then stopped.
  while (impl_->in_run && !impl_->http.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->http.stop();
}

}  // namespace mw::view

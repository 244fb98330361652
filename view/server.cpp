#include "view/server.h"

#include "view/api.h"
#include "view/routes.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {

struct ViewServer::Impl {
  std::unique_ptr<LibraryApi> api;
  httplib::Server http;
  std::string host;
  int port = 0;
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
  add_routes(impl->http, *impl->api);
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
  return std::unique_ptr<ViewServer>(new ViewServer(std::move(impl)));
}

int ViewServer::port() const { return impl_->port; }

std::string ViewServer::url() const {
  const bool ipv6 = impl_->host.find(':') != std::string::npos;
  return "http://" + (ipv6 ? "[" + impl_->host + "]" : impl_->host) + ":" + std::to_string(impl_->port) + "/";
}

void ViewServer::run() { impl_->http.listen_after_bind(); }

void ViewServer::stop() { impl_->http.stop(); }

}  // namespace mw::view

// Who may call the viewer: the checks made on every request before any route sees it. A request must name in
// its `Host` the address the server answers to (a page that rebinds its own name to this machine's address is
// refused), and a request that changes the library (any method but GET and HEAD) must come from the server's
// own page: a same-origin `Origin`, a JSON body, and the per-run token the page was handed (docs/viewer.md).
// Pure functions over the request's parts, so that they are tested without a socket.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mw::view {

struct RequestGuard {
  std::vector<std::string> hosts;  // "127.0.0.1:8470", "localhost:8470", ... in lower case
  std::string token;               // the per-run token the page sends in X-MotionWave-Token
};

struct Refusal {
  int status = 403;
  std::string message;
};

// The `Host` values a server bound to `bind_host` on `port` answers to: the bound address; for a loopback
// address also localhost, 127.0.0.1 and [::1]; for a wildcard address (0.0.0.0, ::) every address of this
// machine and its host name; and each of `extra_hosts` (names a proxy or DNS gives the machine). Each with the
// port.
std::vector<std::string> allowed_hosts(const std::string& bind_host, int port,
                                       const std::vector<std::string>& extra_hosts);

// A fresh token: 256 random bits from the system's generator, in hexadecimal.
std::string random_token();

// Whether two strings are equal, in a time that depends on their lengths only.
bool constant_time_equal(std::string_view a, std::string_view b);

// Why the request is refused, or nothing when it may go on. Empty strings stand for absent headers.
std::optional<Refusal> refuse_request(const RequestGuard& guard, std::string_view method, std::string_view host,
                                      std::string_view origin, std::string_view content_type, std::string_view token);

// Whether the method changes state (anything but GET and HEAD).
bool changes_state(std::string_view method);

}  // namespace mw::view

#include "view/request_guard.h"

#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <random>

#include "motion/text_scan.h"

namespace mw::view {
namespace {

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

bool is_wildcard_host(const std::string& host) { return host == "0.0.0.0" || host == "::" || host.empty(); }

// An address as a Host header writes it: IPv6 in brackets.
std::string host_form(const std::string& address) {
  if (address.find(':') != std::string::npos && address.front() != '[') return "[" + address + "]";
  return address;
}

std::vector<std::string> machine_addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (const ifaddrs* entry = list; entry != nullptr; entry = entry->ifa_next) {
      if (entry->ifa_addr == nullptr) continue;
      const int family = entry->ifa_addr->sa_family;
      if (family != AF_INET && family != AF_INET6) continue;
      char text[NI_MAXHOST];
      const socklen_t length = family == AF_INET ? sizeof(sockaddr_in) : sizeof(sockaddr_in6);
      if (getnameinfo(entry->ifa_addr, length, text, sizeof text, nullptr, 0, NI_NUMERICHOST) != 0) continue;
      std::string address = text;
      // A link-local IPv6 address carries its interface ("fe80::1%eth0"), which no Host header does.
      if (const size_t zone = address.find('%'); zone != std::string::npos) address.resize(zone);
      out.push_back(address);
    }
    freeifaddrs(list);
  }
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) == 0 && name[0] != '\0') out.emplace_back(name);
  return out;
}

}  // namespace

std::vector<std::string> allowed_hosts(const std::string& bind_host, int port,
                                       const std::vector<std::string>& extra_hosts) {
  std::vector<std::string> names;
  if (!is_wildcard_host(bind_host)) names.push_back(bind_host);
  if (is_loopback_host(bind_host) || is_wildcard_host(bind_host)) {
    for (const char* name : {"localhost", "127.0.0.1", "::1"}) names.emplace_back(name);
  }
  if (is_wildcard_host(bind_host)) {
    for (std::string& address : machine_addresses()) names.push_back(std::move(address));
  }
  names.insert(names.end(), extra_hosts.begin(), extra_hosts.end());
  std::vector<std::string> hosts;
  for (const std::string& name : names) {
    std::string host = to_lower_ascii(host_form(name)) + ":" + std::to_string(port);
    if (std::find(hosts.begin(), hosts.end(), host) == hosts.end()) hosts.push_back(std::move(host));
  }
  return hosts;
}

std::string random_token() {
  std::random_device device;  // getrandom(2) on Linux
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int k = 0; k < 8; ++k) {
    const uint32_t word = device();
    for (int shift = 28; shift >= 0; shift -= 4) token += kHex[(word >> shift) & 0xf];
  }
  return token;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char difference = 0;
  for (size_t k = 0; k < a.size(); ++k) difference |= static_cast<unsigned char>(a[k] ^ b[k]);
  return difference == 0;
}

bool changes_state(std::string_view method) { return method != "GET" && method != "HEAD"; }

std::optional<Refusal> refuse_request(const RequestGuard& guard, std::string_view method, std::string_view host,
                                      std::string_view origin, std::string_view content_type, std::string_view token) {
  const std::string wanted = to_lower_ascii(host);
  if (std::find(guard.hosts.begin(), guard.hosts.end(), wanted) == guard.hosts.end()) {
    const std::string shown = host.empty() ? "no Host header" : "Host '" + std::string(host.substr(0, 80)) + "'";
    return Refusal{421, "this server answers to " + guard.hosts.front() + ", not to " + shown};
  }
  if (!changes_state(method)) return std::nullopt;
  if (origin.empty() || to_lower_ascii(origin) != "http://" + wanted) {
    const std::string shown = origin.empty() ? "none" : "'" + std::string(origin.substr(0, 80)) + "'";
    return Refusal{403, std::string(method) + " is answered only from the viewer's own page (Origin http://" + wanted +
                            "; this request's Origin: " + shown + ")"};
  }
  const std::string_view media = content_type.substr(0, content_type.find(';'));
  if (to_lower_ascii(trim(media)) != "application/json") {
    return Refusal{415, std::string(method) + " takes a JSON body (Content-Type: application/json)"};
  }
  if (!constant_time_equal(token, guard.token)) {
    return Refusal{403, std::string(method) +
                            " needs the page's token in X-MotionWave-Token (reload the page: the "
                            "token changes each time the viewer starts)"};
  }
  return std::nullopt;
}

}  // namespace mw::view

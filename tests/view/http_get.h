// A plain HTTP/1.1 GET over a socket, sending the target exactly as given (no client-side normalisation), for
// testing how the viewer's server treats what a hostile client could send.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <map>
#include <string>

namespace mw::testing {

struct HttpReply {
  int status = 0;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;
  std::string header(const std::string& name) const {
    const auto found = headers.find(name);
    return found == headers.end() ? std::string() : found->second;
  }
};

// A TCP connection to 127.0.0.1:port, or -1.
inline int connect_loopback(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

// `headers` are sent as given, after a Host header naming 127.0.0.1 and the port unless they hold one of their
// own ("Host" with an empty value sends none).
inline HttpReply http_request(int port, const std::string& method, const std::string& target, const std::string& body,
                              const std::map<std::string, std::string>& headers) {
  HttpReply reply;
  const int fd = connect_loopback(port);
  if (fd < 0) return reply;
  std::string request = method + " " + target + " HTTP/1.1\r\nConnection: close\r\n";
  const auto host = headers.find("Host");
  if (host == headers.end()) {
    request += "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
  } else if (!host->second.empty()) {
    request += "Host: " + host->second + "\r\n";
  }
  for (const auto& [name, value] : headers) {
    if (name != "Host") request += name + ": " + value + "\r\n";
  }
  if (!body.empty() || method == "POST") {
    if (headers.count("Content-Type") == 0) request += "Content-Type: application/json\r\n";
    request += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  }
  request += "\r\n" + body;
  for (size_t sent = 0; sent < request.size();) {
    const ssize_t n = send(fd, request.data() + sent, request.size() - sent, 0);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  std::string raw;
  char buffer[65536];
  for (ssize_t n; (n = recv(fd, buffer, sizeof buffer, 0)) > 0;) raw.append(buffer, static_cast<size_t>(n));
  close(fd);
  const size_t head_end = raw.find("\r\n\r\n");
  if (head_end == std::string::npos || raw.size() < 12) return reply;
  reply.status = std::stoi(raw.substr(9, 3));
  size_t line = raw.find("\r\n") + 2;
  while (line < head_end) {
    const size_t end = raw.find("\r\n", line);
    const std::string header = raw.substr(line, end - line);
    const size_t colon = header.find(':');
    if (colon != std::string::npos) {
      std::string name = header.substr(0, colon);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      reply.headers[name] = header.substr(header.find_first_not_of(' ', colon + 1));
    }
    line = end + 2;
  }
  reply.body = raw.substr(head_end + 4);
  return reply;
}

inline HttpReply http_request(int port, const std::string& method, const std::string& target,
                              const std::string& body = "") {
  return http_request(port, method, target, body, {});
}

inline HttpReply http_get(int port, const std::string& target) { return http_request(port, "GET", target); }

// What the viewer's own page sends with a request that changes the library: its origin and the server's token.
inline std::map<std::string, std::string> page_headers(int port, const std::string& token) {
  return {{"Origin", "http://127.0.0.1:" + std::to_string(port)}, {"X-MotionWave-Token", token}};
}

}  // namespace mw::testing

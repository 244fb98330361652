#include "view/static_files.h"

#include <string>

#include "motion/text_scan.h"
#include "view/embedded_assets.h"

namespace mw::view {
namespace {

std::string_view content_type_of(std::string_view path) {
  auto ends = [&](std::string_view suffix) {
    return path.size() >= suffix.size() && path.substr(path.size() - suffix.size()) == suffix;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  return "text/plain; charset=utf-8";
}

}  // namespace

std::string_view unsafe_path_reason(std::string_view path, std::string_view raw_target) {
  if (path.empty() || path.front() != '/') return "the path must start with /";
  for (unsigned char c : path) {
    if (c < 0x20 || c == 0x7f) return "control characters are not allowed in a path";
    if (c == '\\') return "backslashes are not allowed in a path";
  }
  if (path.find("//") != std::string_view::npos) return "empty path segments are not allowed";
  size_t begin = 1;
  while (begin <= path.size()) {
    size_t end = path.find('/', begin);
    if (end == std::string_view::npos) end = path.size();
    const std::string_view segment = path.substr(begin, end - begin);
    if (segment == ".." || segment == ".") return "'.' and '..' segments are not allowed";
    begin = end + 1;
  }
  const std::string raw = to_lower_ascii(raw_target.substr(0, raw_target.find('?')));
  for (std::string_view escape : {"%2e", "%2f", "%5c", "%00"}) {
    if (raw.find(escape) != std::string::npos) return "escaped dots, slashes and NUL are not allowed in a path";
  }
  return "";
}

Reply static_file(std::string_view path, std::string_view token) {
  const std::string_view wanted = path == "/" ? std::string_view("/index.html") : path;
  for (const EmbeddedFile& file : embedded_files()) {
    if (file.path != wanted) continue;
    Reply reply{200, std::string(content_type_of(wanted))};
    if (wanted == "/index.html") {
      static constexpr std::string_view kSlot = "content=\"MOTIONWAVE-TOKEN\"";
      reply.body = std::string(file.bytes);
      if (const size_t at = reply.body.find(kSlot); at != std::string::npos) {
        reply.body.replace(at, kSlot.size(), "content=\"" + std::string(token) + "\"");
      }
      return reply;
    }
    reply.static_body = file.bytes;
    if (wanted.rfind("/vendor/", 0) == 0) reply.cache_control = "max-age=86400";
    return reply;
  }
  return error_reply(404, "no file " + std::string(path) + " in the viewer");
}

}  // namespace mw::view

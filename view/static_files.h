// The page's files as the server serves them: only embedded files, never the disk. A request path is refused
// before any lookup when it could name anything outside the served root.
#pragma once

#include <string_view>

#include "view/api.h"

namespace mw::view {

// Why `path` (the request's path, percent-decoded, and `raw_target` as sent) may not be served: "" when it is
// acceptable. Refuses "..", "." segments, backslashes, NUL and control characters, "//", and any %2e/%2f/%5c
// escape in the raw target, whatever case.
std::string_view unsafe_path_reason(std::string_view path, std::string_view raw_target);

// The embedded file at `path` ("/" is /index.html) with its content type, or a 404 JSON reply. Files are sent
// from the binary without a copy, except the page itself, which carries `token` (the per-run token the page
// sends back with every request that changes the library) in its <meta name="motionwave-token">. The vendored
// files (vendor/) may be kept by the browser for a day; the page's own files are always asked for again.
Reply static_file(std::string_view path, std::string_view token);

}  // namespace mw::view

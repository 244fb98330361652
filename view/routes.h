// The server's routes: every /api/ route calls LibraryApi; any other path is an embedded file. httplib itself is
// included only in the .cpp files.
#pragma once

#include <string>
#include <vector>

namespace httplib {
class Server;
}

namespace mw::view {

class LibraryApi;
struct RequestGuard;

// One route of the router, as the security tests walk them: its method, its pattern (a regular expression
// over the path), and a path it answers.
struct RouteInfo {
  std::string method;
  std::string pattern;
  std::string example;
};

// Every route add_routes installs, in the order they are matched.
std::vector<RouteInfo> route_list();

// Installs the routes, and before them the checks of view/request_guard.h and of the path; `guard` must outlive
// the server.
void add_routes(httplib::Server& server, LibraryApi& api, const RequestGuard& guard);

}  // namespace mw::view

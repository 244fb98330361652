// The server's routes: every /api/ route calls LibraryApi; any other path is an embedded file. httplib itself is
// included only in the .cpp files.
#pragma once

namespace httplib {
class Server;
}

namespace mw::view {

class LibraryApi;

void add_routes(httplib::Server& server, LibraryApi& api);

}  // namespace mw::view

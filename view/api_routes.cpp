#include <algorithm>
#include <nlohmann/json.hpp>

#include "motion/utf8.h"
#include "view/api.h"
#include "view/connection_guard.h"
#include "view/impl/route.h"
#include "view/request_guard.h"
#include "view/routes.h"
#include "view/static_files.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {

std::optional<std::string> parameter(const httplib::Request& request, const char* name) {
  if (!request.has_param(name)) return std::nullopt;
  return request.get_param_value(name);
}

OwnerKind owner_of(const std::string& plural) {
  if (plural == "clips") return OwnerKind::Clip;
  if (plural == "compositions") return OwnerKind::Composition;
  if (plural == "results") return OwnerKind::Result;
  return OwnerKind::Take;
}

namespace {

std::vector<Route> core_routes();

void send(httplib::Response& response, Reply reply) {
  response.status = reply.status;
  response.set_header("X-Content-Type-Options", "nosniff");
  response.set_header("Referrer-Policy", "no-referrer");
  response.set_header("X-Frame-Options", "DENY");
  response.set_header("Cache-Control", reply.cache_control);
  if (!reply.static_body.empty()) {
    const std::string_view bytes = reply.static_body;
    return response.set_content_provider(
        bytes.size(), reply.content_type.c_str(), [bytes](size_t offset, size_t length, httplib::DataSink& sink) {
          return sink.write(bytes.data() + offset, std::min(length, bytes.size() - offset));
        });
  }
  if (!reply.shared_body) return response.set_content(std::move(reply.body), reply.content_type.c_str());
  // Kept bytes (a cached motion) are written to the socket from where they are, in the pieces httplib asks for.
  std::shared_ptr<const std::string> bytes = std::move(reply.shared_body);
  const size_t size = bytes->size();
  response.set_content_provider(size, reply.content_type.c_str(),
                                [bytes](size_t offset, size_t length, httplib::DataSink& sink) {
                                  return sink.write(bytes->data() + offset, std::min(length, bytes->size() - offset));
                                });
}

Reply motion_frames(const RouteContext& c, const httplib::Request& req) {
  std::map<std::string, std::string> headers;
  Reply reply = c.api.motion_frames(owner_of(req.matches[1].str()), req.matches[2].str(), headers);
  for (const auto& [name, value] : headers) c.response.set_header(name.c_str(), value);
  return reply;
}

// The page and its files, and a 404 for an /api/ path no route above took.
Reply page_file(const RouteContext& c, const httplib::Request& req) {
  if (req.path.rfind("/api/", 0) == 0 || req.path == "/api") {
    return error_reply(404, "no API route " + req.path + " (see docs/viewer.md)");
  }
  return static_file(req.path, c.guard.token);
}

// The router, in the order routes are matched: the core routes, those of view/api_*.cpp, then the page's files.
const std::vector<Route>& routes() {
  static const std::vector<Route> table = [] {
    std::vector<Route> all = core_routes();
    const std::vector<Route> modules = module_routes();
    all.insert(all.end(), modules.begin(), modules.end());
    all.push_back({"GET", R"(/.*)", "/index.html", page_file});
    return all;
  }();
  return table;
}

// The library's items, their scores and motions, and the bodies; composed motions' information.
std::vector<Route> core_routes() {
  return {
      {"GET", "/api/library", "/api/library",
       [](const RouteContext& c, const httplib::Request&) { return c.api.library_summary(); }},
      {"GET", "/api/takes", "/api/takes", [](const RouteContext& c, const httplib::Request&) { return c.api.takes(); }},
      {"GET", R"(/api/takes/([^/]+))", "/api/takes/1",
       [](const RouteContext& c, const httplib::Request& req) { return c.api.take(req.matches[1].str()); }},
      {"GET", "/api/clips", "/api/clips",
       [](const RouteContext& c, const httplib::Request& req) { return c.api.clips(parameter(req, "take")); }},
      {"GET", R"(/api/clips/([^/]+))", "/api/clips/1",
       [](const RouteContext& c, const httplib::Request& req) { return c.api.clip(req.matches[1].str()); }},
      {"GET", "/api/dances", "/api/dances",
       [](const RouteContext& c, const httplib::Request&) { return c.api.dances(); }},
      {"GET", "/api/compositions", "/api/compositions",
       [](const RouteContext& c, const httplib::Request&) { return c.api.compositions(); }},
      {"GET", "/api/bodies", "/api/bodies",
       [](const RouteContext& c, const httplib::Request&) { return c.api.bodies(); }},
      {"GET", R"(/api/bodies/([^/]+)/glb)", "/api/bodies/stick/glb",
       [](const RouteContext& c, const httplib::Request& req) { return c.api.body_glb(req.matches[1].str()); }},
      {"GET", R"(/api/bodies/([^/]+))", "/api/bodies/stick",
       [](const RouteContext& c, const httplib::Request& req) { return c.api.body(req.matches[1].str()); }},
      {"GET", "/api/search", "/api/search?q=walk",
       [](const RouteContext& c, const httplib::Request& req) {
         const auto text = parameter(req, "q");
         if (!text || text->empty()) return error_reply(400, "search needs ?q=WORDS");
         return c.api.search(*text);
       }},
      {"GET", R"(/api/(takes|clips|compositions|results)/([^/]+)/score\.(json|svg))", "/api/takes/1/score.svg",
       [](const RouteContext& c, const httplib::Request& req) {
         return c.api.score(owner_of(req.matches[1].str()), req.matches[2].str(), req.matches[3].str());
       }},
      {"GET", R"(/api/(takes|clips|compositions|results)/([^/]+)/motion\.glb)", "/api/takes/1/motion.glb?body=stick",
       [](const RouteContext& c, const httplib::Request& req) {
         return c.api.motion_glb(owner_of(req.matches[1].str()), req.matches[2].str(),
                                 parameter(req, "body").value_or(""));
       }},
      {"GET", R"(/api/(takes|clips|compositions|results)/([^/]+)/frames)", "/api/takes/1/frames", motion_frames},
      {"GET", R"(/api/(compositions|results)/([^/]+))", "/api/compositions/1",
       [](const RouteContext& c, const httplib::Request& req) {
         return c.api.composed_info(owner_of(req.matches[1].str()), req.matches[2].str());
       }},
  };
}

// What every route does first: the request has been read (the connection's deadline stops), and a library file
// replaced under the server is refused before anything reads or writes it.
std::optional<Reply> before_route(LibraryApi& api) {
  connection_request_read();
  if (auto problem = api.library_file_problem()) return error_reply(503, *problem);
  return std::nullopt;
}

// A path or query parameter that is not UTF-8 (/api/takes/%ff) names nothing the library holds.
std::optional<std::string> non_utf8_reason(const httplib::Request& req) {
  if (first_invalid_utf8(req.path)) return "the request's path is not UTF-8 text";
  for (const auto& [name, value] : req.params) {
    if (first_invalid_utf8(name) || first_invalid_utf8(value)) return "a query parameter is not UTF-8 text";
  }
  return std::nullopt;
}

}  // namespace

std::vector<RouteInfo> route_list() {
  std::vector<RouteInfo> out;
  for (const Route& route : routes()) out.push_back({route.method, route.pattern, route.example});
  return out;
}

void add_routes(httplib::Server& server, LibraryApi& api, const RequestGuard& guard) {
  // Nothing outside the served root, and nothing for a request the guard refuses: both before any route.
  server.set_pre_routing_handler([&guard](const httplib::Request& req, httplib::Response& res) {
    const std::string_view reason = unsafe_path_reason(req.path, req.target);
    if (!reason.empty()) {
      send(res, error_reply(400, std::string(reason)));
      return httplib::Server::HandlerResponse::Handled;
    }
    if (auto not_text = non_utf8_reason(req)) {
      connection_request_read();
      send(res, error_reply(400, *not_text));
      return httplib::Server::HandlerResponse::Handled;
    }
    // A harvester's POST /oai only reads (OAI-PMH allows its arguments as a form): it is checked as a GET is, its
    // Host; every other POST changes the library and must come from the page (view/request_guard.h).
    const bool harvest = req.method == "POST" && req.path == "/oai";
    const auto refusal = refuse_request(guard, harvest ? "GET" : req.method, req.get_header_value("Host"),
                                        req.get_header_value("Origin"), req.get_header_value("Content-Type"),
                                        req.get_header_value("X-MotionWave-Token"));
    if (!refusal) return httplib::Server::HandlerResponse::Unhandled;
    connection_request_read();
    send(res, error_reply(refusal->status, refusal->message));
    return httplib::Server::HandlerResponse::Handled;
  });
  for (const Route& route : routes()) {
    const Handler handler = route.handler;
    httplib::Server::Handler wrapped = [&api, &guard, handler](const httplib::Request& req, httplib::Response& res) {
      if (auto refused = before_route(api)) return send(res, std::move(*refused));
      Reply reply = handler(RouteContext{api, guard, res}, req);
      if (auto torn = api.library_changed_while_read()) reply = error_reply(503, *torn);
      send(res, std::move(reply));
    };
    if (std::string_view(route.method) == "GET") {
      server.Get(route.pattern, std::move(wrapped));
    } else {
      server.Post(route.pattern, std::move(wrapped));
    }
  }
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string message = res.status == 404   ? "no route " + req.method + " " + req.path
                                : res.status == 413 ? "the request is larger than the viewer takes"
                                                    : "HTTP " + std::to_string(res.status) + " for " + req.path;
    send(res, error_reply(res.status, message));
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
    std::string message = "internal error";
    try {
      if (error) std::rethrow_exception(error);
    } catch (const std::exception& e) {
      message += std::string(": ") + e.what();
    } catch (...) {
    }
    send(res, error_reply(500, message));
  });
}

}  // namespace mw::view

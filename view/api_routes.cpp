#include <algorithm>
#include <nlohmann/json.hpp>

#include "view/api.h"
#include "view/routes.h"
#include "view/static_files.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {
namespace {

void send(httplib::Response& response, Reply reply) {
  response.status = reply.status;
  response.set_header("X-Content-Type-Options", "nosniff");
  response.set_header("Cache-Control", "no-store");
  if (!reply.shared_body) return response.set_content(std::move(reply.body), reply.content_type.c_str());
  // Kept bytes (a cached motion) are written to the socket from where they are, in the pieces httplib asks for.
  std::shared_ptr<const std::string> bytes = std::move(reply.shared_body);
  const size_t size = bytes->size();
  response.set_content_provider(size, reply.content_type.c_str(),
                                [bytes](size_t offset, size_t length, httplib::DataSink& sink) {
                                  return sink.write(bytes->data() + offset, std::min(length, bytes->size() - offset));
                                });
}

OwnerKind owner_of(const std::string& plural) {
  if (plural == "clips") return OwnerKind::Clip;
  if (plural == "compositions") return OwnerKind::Composition;
  if (plural == "results") return OwnerKind::Result;
  return OwnerKind::Take;
}

std::optional<std::string> parameter(const httplib::Request& request, const char* name) {
  if (!request.has_param(name)) return std::nullopt;
  return request.get_param_value(name);
}

void add_catalogue_routes(httplib::Server& server, LibraryApi& api) {
  server.Get("/api/library",
             [&api](const httplib::Request&, httplib::Response& res) { send(res, api.library_summary()); });
  server.Get("/api/takes", [&api](const httplib::Request&, httplib::Response& res) { send(res, api.takes()); });
  server.Get(R"(/api/takes/([^/]+))", [&api](const httplib::Request& req, httplib::Response& res) {
    send(res, api.take(req.matches[1].str()));
  });
  server.Get("/api/clips", [&api](const httplib::Request& req, httplib::Response& res) {
    send(res, api.clips(parameter(req, "take")));
  });
  server.Get(R"(/api/clips/([^/]+))", [&api](const httplib::Request& req, httplib::Response& res) {
    send(res, api.clip(req.matches[1].str()));
  });
  server.Get("/api/dances", [&api](const httplib::Request&, httplib::Response& res) { send(res, api.dances()); });
  server.Get("/api/compositions",
             [&api](const httplib::Request&, httplib::Response& res) { send(res, api.compositions()); });
  server.Get("/api/bodies", [&api](const httplib::Request&, httplib::Response& res) { send(res, api.bodies()); });
  server.Get(R"(/api/bodies/([^/]+)/glb)", [&api](const httplib::Request& req, httplib::Response& res) {
    send(res, api.body_glb(req.matches[1].str()));
  });
  server.Get(R"(/api/bodies/([^/]+))", [&api](const httplib::Request& req, httplib::Response& res) {
    send(res, api.body(req.matches[1].str()));
  });
  server.Get("/api/search", [&api](const httplib::Request& req, httplib::Response& res) {
    const auto text = parameter(req, "q");
    if (!text || text->empty()) return send(res, error_reply(400, "search needs ?q=WORDS"));
    send(res, api.search(*text));
  });
}

void add_motion_routes(httplib::Server& server, LibraryApi& api) {
  server.Get(R"(/api/(takes|clips|compositions|results)/([^/]+)/score\.(json|svg))",
             [&api](const httplib::Request& req, httplib::Response& res) {
               send(res, api.score(owner_of(req.matches[1].str()), req.matches[2].str(), req.matches[3].str()));
             });
  server.Get(R"(/api/(takes|clips|compositions|results)/([^/]+)/motion\.glb)",
             [&api](const httplib::Request& req, httplib::Response& res) {
               send(res, api.motion_glb(owner_of(req.matches[1].str()), req.matches[2].str(),
                                        parameter(req, "body").value_or("")));
             });
  server.Get(R"(/api/(takes|clips|compositions|results)/([^/]+)/frames)",
             [&api](const httplib::Request& req, httplib::Response& res) {
               std::map<std::string, std::string> headers;
               Reply reply = api.motion_frames(owner_of(req.matches[1].str()), req.matches[2].str(), headers);
               for (const auto& [name, value] : headers) res.set_header(name.c_str(), value);
               send(res, std::move(reply));
             });
}

void add_compose_routes(httplib::Server& server, LibraryApi& api) {
  server.Get(R"(/api/(compositions|results)/([^/]+))", [&api](const httplib::Request& req, httplib::Response& res) {
    send(res, api.composed_info(owner_of(req.matches[1].str()), req.matches[2].str()));
  });
  server.Post("/api/compose",
              [&api](const httplib::Request& req, httplib::Response& res) { send(res, api.compose(req.body)); });
}

void add_query_routes(httplib::Server& server, LibraryApi& api) {
  server.Get("/api/query/pose", [&api](const httplib::Request& req, httplib::Response& res) {
    const bool clip = req.has_param("clip");
    const auto id = parameter(req, clip ? "clip" : "take");
    const auto frame = parameter(req, "frame");
    if (!id || !frame) return send(res, error_reply(400, "pose query needs ?take=ID (or clip=ID) and frame=N"));
    send(res, api.pose_query(clip ? OwnerKind::Clip : OwnerKind::Take, *id, *frame, parameter(req, "k").value_or("")));
  });
  server.Get("/api/query/laban", [&api](const httplib::Request& req, httplib::Response& res) {
    const auto text = parameter(req, "q");
    if (!text || text->empty()) return send(res, error_reply(400, "Laban query needs ?q=QUERY"));
    send(res, api.laban_query(*text, parameter(req, "within").value_or("")));
  });
}

}  // namespace

void add_routes(httplib::Server& server, LibraryApi& api) {
  // Nothing outside the served root: a path that could climb out is refused before any route sees it.
  server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    const std::string_view reason = unsafe_path_reason(req.path, req.target);
    if (reason.empty()) return httplib::Server::HandlerResponse::Unhandled;
    send(res, error_reply(400, std::string(reason)));
    return httplib::Server::HandlerResponse::Handled;
  });
  add_catalogue_routes(server, api);
  add_motion_routes(server, api);
  add_query_routes(server, api);
  add_compose_routes(server, api);
  server.Get(R"(/.*)", [](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) == 0 || req.path == "/api") {
      return send(res, error_reply(404, "no API route " + req.path + " (see docs/viewer.md)"));
    }
    send(res, static_file(req.path));
  });
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string message = res.status == 404 ? "no route " + req.method + " " + req.path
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

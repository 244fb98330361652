// The viewer's performances (several dancers recorded together): GET /api/performances and
// GET /api/performances/ID, read-only. The page loads each dancer's motion and score through the take routes
// (/api/takes/ID/motion.glb, /frames, /score.svg) and plays them by time, each from its offset.
#include <nlohmann/json.hpp>

#include "view/api.h"
#include "view/impl/route.h"
#include "workflow/performance.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {
namespace {

// A library error as a reply, its status from its kind, without the "PATH: " the library's messages start with.
Reply performance_error(const Error& error, const Library& library) {
  const std::string prefix = library.path().string() + ": ";
  const std::string message = error.message.rfind(prefix, 0) == 0 ? error.message.substr(prefix.size()) : error.message;
  return error_reply(http_status(error.kind, 500), message);
}

// [{"id", "name", "dancers": N, "duration_s"}], by id.
Reply performances(LibraryApi& api) {
  return api.with_library([](Library& library) {
    auto views = workflow::list_performance_views(library);
    if (!views) return performance_error(views.error(), library);
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const workflow::PerformanceView& view : *views) list.push_back(workflow::summary_json(view));
    return json_reply(list);
  });
}

// {"kind": "performance", "id", "name", "notes", "created_at", "duration_s", "dancers": [...]}
Reply performance(LibraryApi& api, const std::string& id_text) {
  const auto id = parse_positive_id(id_text);
  if (!id) return error_reply(400, "'" + id_text + "' is not a performance id (a positive whole number)");
  return api.with_library([&](Library& library) {
    auto record = library.get_performance(*id);
    if (!record) return performance_error(record.error(), library);
    auto view = workflow::load_performance_view(library, *record);
    if (!view) return performance_error(view.error(), library);
    return json_reply(workflow::to_json(*view));
  });
}

}  // namespace

// GET /api/performances, GET /api/performances/ID.
std::vector<Route> performance_routes() {
  return {
      {"GET", "/api/performances", "/api/performances",
       [](const RouteContext& c, const httplib::Request&) { return performances(c.api); }},
      {"GET", R"(/api/performances/([^/]+))", "/api/performances/1",
       [](const RouteContext& c, const httplib::Request& req) { return performance(c.api, req.matches[1].str()); }}};
}

}  // namespace mw::view

// A marker take's tracks for the page (issue 25): GET /api/takes/ID/markers, read-only. The page draws them as
// points (view/web/markers.js): measured and filled samples in two colours, missing ones not drawn; a solved take's
// page draws its source marker take's points over the body.
#include <cmath>
#include <nlohmann/json.hpp>

#include "view/api.h"
#include "view/impl/route.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {
namespace {

// The most samples (frames x markers) one reply carries: about 40 MB of JSON, an hour of 41 markers at 20 fps.
constexpr size_t kMaxMarkerSamples = 3'000'000;

Reply marker_error(const Error& error, const Library& library) {
  const std::string prefix = library.path().string() + ": ";
  const std::string message = error.message.rfind(prefix, 0) == 0 ? error.message.substr(prefix.size()) : error.message;
  return error_reply(http_status(error.kind, 500), message);
}

// {"take", "format", "frame_rate", "frames", "first_frame", "markers": [{"name", "description"}], "positions":
// [x, y, z, ...] (metres, +Y up, frame-major, 0.1 mm; 0 where missing), "samples": "0112..." (one digit a sample:
// 0 missing, 1 measured, 2 filled), "events": [{"label", "context", "time_s"}]}
nlohmann::ordered_json markers_json(int64_t take_id, const StoredMarkers& stored) {
  const MarkerCapture& capture = stored.capture;
  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  for (int m = 0; m < capture.marker_count(); ++m) {
    markers.push_back(
        {{"name", capture.marker_names[m]},
         {"description", m < static_cast<int>(capture.descriptions.size()) ? capture.descriptions[m] : std::string()}});
  }
  nlohmann::ordered_json positions = nlohmann::ordered_json::array();
  for (const float value : capture.positions) positions.push_back(std::round(static_cast<double>(value) * 1e4) / 1e4);
  std::string samples(capture.samples.size(), '0');
  for (size_t i = 0; i < capture.samples.size(); ++i)
    samples[i] = static_cast<char>('0' + static_cast<int>(capture.samples[i]));
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const MarkerEvent& event : capture.events) {
    events.push_back({{"label", event.label}, {"context", event.context}, {"time_s", event.time_s}});
  }
  return {{"take", take_id},
          {"format", stored.source_kind},
          {"frame_rate", capture.frame_rate},
          {"frames", capture.frame_count},
          {"first_frame", capture.first_frame},
          {"markers", markers},
          {"positions", positions},
          {"samples", samples},
          {"events", events}};
}

Reply take_markers(LibraryApi& api, const std::string& id_text) {
  const auto id = parse_positive_id(id_text);
  if (!id) return error_reply(400, "'" + id_text + "' is not a take id (a positive whole number)");
  return api.with_library([&](Library& library) {
    auto take = library.get_take(*id);
    if (!take) return marker_error(take.error(), library);
    if (take->kind == TakeKind::Marker &&
        static_cast<size_t>(take->frame_count) * static_cast<size_t>(take->marker_count) > kMaxMarkerSamples) {
      return error_reply(413, "take " + std::to_string(*id) + "'s " + std::to_string(take->marker_count) +
                                  " markers over " + std::to_string(take->frame_count) +
                                  " frames are more than the page draws (" + std::to_string(kMaxMarkerSamples) +
                                  " samples)");
    }
    auto stored = library.load_markers(*id);
    if (!stored) return marker_error(stored.error(), library);
    return json_reply(markers_json(*id, *stored));
  });
}

}  // namespace

// GET /api/takes/ID/markers.
std::vector<Route> markers_routes() {
  return {
      {"GET", R"(/api/takes/([^/]+)/markers)", "/api/takes/1/markers",
       [](const RouteContext& c, const httplib::Request& req) { return take_markers(c.api, req.matches[1].str()); }}};
}

}  // namespace mw::view

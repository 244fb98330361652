// The viewer's queries: "find moments like this pose" (the pose index) and the Laban query box (stored scores).
#include <cmath>
#include <nlohmann/json.hpp>

#include "index/pose_index_store.h"
#include "laban/query.h"
#include "view/api.h"
#include "view/impl/route.h"
#include "workflow/json_records.h"
#include "workflow/laban_search.h"
#include "workflow/pose_library_view.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {
namespace {

std::optional<double> parse_number(std::string_view text) {
  try {
    size_t used = 0;
    const double value = std::stod(std::string(text), &used);
    if (used != text.size() || !std::isfinite(value)) return std::nullopt;  // "nan" and "inf" are no numbers here
    return value;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

// GET /api/query/pose and /api/query/laban.
std::vector<Route> query_routes() {
  return {
      {"GET", "/api/query/pose", "/api/query/pose?take=1&frame=10",
       [](const RouteContext& c, const httplib::Request& req) {
         const bool clip = req.has_param("clip");
         const auto id = parameter(req, clip ? "clip" : "take");
         const auto frame = parameter(req, "frame");
         if (!id || !frame) return error_reply(400, "pose query needs ?take=ID (or clip=ID) and frame=N");
         return c.api.pose_query(clip ? OwnerKind::Clip : OwnerKind::Take, *id, *frame,
                                 parameter(req, "k").value_or(""));
       }},
      {"GET", "/api/query/laban", "/api/query/laban?q=support",
       [](const RouteContext& c, const httplib::Request& req) {
         const auto text = parameter(req, "q");
         if (!text || text->empty()) return error_reply(400, "Laban query needs ?q=QUERY");
         return c.api.laban_query(*text, parameter(req, "within").value_or(""));
       }},
  };
}

Reply LibraryApi::pose_query(OwnerKind kind, std::string_view id_text, std::string_view frame_text,
                             std::string_view k_text) {
  if (kind == OwnerKind::Composition) return error_reply(400, "pose queries start from a take or a clip");
  const auto id = parse_positive_id(id_text);
  if (!id) return error_reply(400, "'" + std::string(id_text) + "' is not an id (a positive whole number)");
  const auto frame = parse_number(frame_text);
  if (!frame || *frame < 0 || *frame != static_cast<int>(*frame)) {
    return error_reply(400, "frame='" + std::string(frame_text) + "' is not a frame number (from 0)");
  }
  const auto k = k_text.empty() ? std::optional<double>(10) : parse_number(k_text);
  if (!k || *k < 1 || *k > 1000 || *k != static_cast<int>(*k)) return error_reply(400, "k must be 1-1000");
  std::lock_guard lock(mutex_);
  check_cache_generation();  // a pose index loaded at another generation is dropped, and opened again below
  int64_t take_id = *id;
  int take_frame = static_cast<int>(*frame);
  if (kind == OwnerKind::Clip) {
    auto clip = library_.get_clip(*id);
    if (!clip) return error_reply(http_status(clip.error().kind, 500), clip.error().message);
    take_id = clip->take_id;
    take_frame += clip->begin_frame;
    if (take_frame >= clip->end_frame)
      return error_reply(404, "clip " + std::to_string(*id) + " has no frame " + std::string(frame_text));
  }
  if (!pose_index_) {
    // The library as the pose index sees it, as the query commands make it (workflow/pose_library_view.h).
    auto view = workflow::pose_library_view(library_);
    if (!view) return error_reply(500, view.error().message);
    PoseIndexOpenOptions open;
    open.rebuild = false;  // the viewer never writes the index; `motionwave index build` does
    auto index = pose_index_open(*view, open);
    if (!index) return error_reply(404, index.error().message + " (run motionwave index build)");
    pose_index_ = std::make_unique<PoseIndex>(std::move(*index));
  }
  const PoseTakeRows* take = pose_index_->features().find_take(take_id);
  if (!take) return error_reply(404, "take " + std::to_string(take_id) + " is not in the pose index");
  if (take_frame >= take->frame_count) {
    return error_reply(404, "take " + std::to_string(take_id) + " has no frame " + std::to_string(take_frame));
  }
  const float* row = pose_index_->features().row(take->first_row + take_frame);
  const std::vector<float> pose(row, row + pose_index_->features().feature_count);
  PoseQueryOptions options;
  options.k = static_cast<int>(*k);
  auto matches = pose_index_->query(pose, options);
  if (!matches) return error_reply(500, matches.error().message);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const PoseMatch& match : *matches) {
    list.push_back(to_json(match));
  }
  return json_reply({{"take", take_id}, {"frame", take_frame}, {"matches", list}});
}

Reply LibraryApi::laban_query(const std::string& text, std::string_view within_text) {
  auto query = parse_query(text);
  if (!query) return error_reply(400, query.error().message);
  LabanQueryOptions options;
  if (!within_text.empty()) {
    const auto within = parse_number(within_text);
    if (!within || *within < 0) return error_reply(400, "within must be a number of seconds >= 0");
    options.within_s = *within;
  }
  std::lock_guard lock(mutex_);
  // Each moment once, in its take's time, as `motionwave query laban` reports it (workflow/laban_search.h).
  auto search = workflow::find_laban_moments(library_, *query, options, 100);
  if (!search) return error_reply(500, search.error().message);
  std::map<int64_t, double> rates;
  if (auto takes = library_.list_takes()) {
    for (const TakeRecord& take : *takes) rates[take.id] = take.frame_rate;
  }
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const workflow::LabanMoment& moment : search->moments) {
    list.push_back({{"owner", "take"},
                    {"id", moment.take_id},
                    {"take", moment.take_id},
                    {"clip", moment.clip_id ? nlohmann::ordered_json(*moment.clip_id) : nlohmann::ordered_json()},
                    {"begin_s", moment.begin_s},
                    {"end_s", moment.end_s},
                    {"begin_frame", static_cast<int>(moment.begin_s * rates[moment.take_id] + 0.5)}});
  }
  return json_reply({{"query", text}, {"scores", search->score_count}, {"matches", list}});
}

}  // namespace mw::view

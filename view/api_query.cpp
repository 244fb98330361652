// The viewer's queries: "find moments like this pose" (the pose index) and the Laban query box (stored scores).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "index/pose_features.h"
#include "index/pose_index_store.h"
#include "laban/query.h"
#include "motion/motion_ops.h"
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
         static constexpr std::pair<const char*, OwnerKind> kOwners[] = {{"take", OwnerKind::Take},
                                                                         {"clip", OwnerKind::Clip},
                                                                         {"composition", OwnerKind::Composition},
                                                                         {"result", OwnerKind::Result}};
         for (const auto& [name, kind] : kOwners) {
           const auto id = parameter(req, name);
           const auto frame = parameter(req, "frame");
           if (!id) continue;
           if (!frame) break;
           return c.api.pose_query(kind, *id, *frame, parameter(req, "k").value_or(""));
         }
         return error_reply(400, "pose query needs ?take=ID (or clip=, composition= or result=ID) and frame=N");
       }},
      {"GET", "/api/query/laban", "/api/query/laban?q=support",
       [](const RouteContext& c, const httplib::Request& req) {
         const auto text = parameter(req, "q");
         if (!text || text->empty()) return error_reply(400, "Laban query needs ?q=QUERY");
         return c.api.laban_query(*text, parameter(req, "within").value_or(""));
       }},
  };
}

namespace {

// The pose of frame `frame` of a composed motion as the index's rows are: its features (velocities from the frames
// either side) normalised like them.
Result<std::vector<float>> composed_pose(const ComposedMotion& composed, int frame, const PoseIndex& index) {
  const int begin = std::max(0, frame - 1), end = std::min(composed.motion.frame_count, frame + 2);
  MW_ASSIGN_OR_RETURN(const Motion window, extract_frames(composed.motion, begin, end));
  MW_ASSIGN_OR_RETURN(const std::vector<float> raw,
                      pose_features_compute(composed.skeleton, window, index.info().features));
  const size_t count = static_cast<size_t>(index.features().feature_count);
  return index.normalise(std::span<const float>(raw).subspan(static_cast<size_t>(frame - begin) * count, count));
}

}  // namespace

// The pose index, opened the first time a query needs it.
Status LibraryApi::open_pose_index() {
  if (pose_index_) return {};
  // The library as the pose index sees it, as the query commands make it (workflow/pose_library_view.h).
  MW_ASSIGN_OR_RETURN(const auto view, workflow::pose_library_view(library_));
  PoseIndexOpenOptions open;
  open.rebuild = false;  // the viewer never writes the index; `motionwave index build` does
  auto index = pose_index_open(view, open);
  if (!index) return Error{index.error().message + " (run motionwave index build)", ErrorKind::NotFound};
  pose_index_ = std::make_unique<PoseIndex>(std::move(*index));
  return {};
}

// A pose query from a frame of a composition or a compose result: the frame's pose measured on the composed motion.
Reply LibraryApi::composed_pose_query(OwnerKind kind, int64_t id, int frame, const PoseQueryOptions& options) {
  auto composed = this->composed(kind, id);
  if (!composed) return error_reply(http_status(composed.error().kind, 500), composed.error().message);
  const std::string owner = kind == OwnerKind::Composition ? "composition" : "result";
  const std::string name = owner + " " + std::to_string(id);
  if (frame >= (*composed)->motion.frame_count)
    return error_reply(404, name + " has no frame " + std::to_string(frame));
  if (Status opened = open_pose_index(); !opened) {
    return error_reply(http_status(opened.error().kind, 500), opened.error().message);
  }
  auto pose = composed_pose(**composed, frame, *pose_index_);
  if (!pose) return error_reply(400, name + ": " + pose.error().message);
  auto matches = pose_index_->query(*pose, options);
  if (!matches) return error_reply(500, matches.error().message);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const PoseMatch& match : *matches) list.push_back(to_json(match));
  return json_reply({{owner, id}, {"frame", frame}, {"matches", list}});
}

Reply LibraryApi::pose_query(OwnerKind kind, std::string_view id_text, std::string_view frame_text,
                             std::string_view k_text) {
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
  PoseQueryOptions options;
  options.k = static_cast<int>(*k);
  if (kind == OwnerKind::Composition || kind == OwnerKind::Result) {
    return composed_pose_query(kind, *id, static_cast<int>(*frame), options);
  }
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
  if (Status opened = open_pose_index(); !opened) {
    return error_reply(http_status(opened.error().kind, 500), opened.error().message);
  }
  const PoseTakeRows* take = pose_index_->features().find_take(take_id);
  if (!take) return error_reply(404, "take " + std::to_string(take_id) + " is not in the pose index");
  if (take_frame >= take->frame_count) {
    return error_reply(404, "take " + std::to_string(take_id) + " has no frame " + std::to_string(take_frame));
  }
  const float* row = pose_index_->features().row(take->first_row + take_frame);
  const std::vector<float> pose(row, row + pose_index_->features().feature_count);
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

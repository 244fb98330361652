#include "view/api.h"

#include <charconv>
#include <cstring>
#include <nlohmann/json.hpp>

#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "laban/native_json.h"
#include "laban/svg_render.h"
#include "motion/kinematics.h"
#include "workflow/json_records.h"
#include "workflow/library_item.h"
#include "workflow/motion_encoding.h"

namespace mw::view {

Reply error_reply(int status, const std::string& message) {
  return Reply{status, "application/json", nlohmann::ordered_json{{"error", message}}.dump()};
}

Reply json_reply(const nlohmann::ordered_json& document, int status) {
  return Reply{status, "application/json", document.dump()};
}

std::optional<int64_t> parse_positive_id(std::string_view text) {
  int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value <= 0) return std::nullopt;
  return value;
}

namespace {

const char* kind_name(OwnerKind kind) {
  switch (kind) {
    case OwnerKind::Take:
      return "take";
    case OwnerKind::Clip:
      return "clip";
    case OwnerKind::Composition:
      return "composition";
    case OwnerKind::Result:
      return "result";
  }
  return "take";
}

// A library error as a reply: "no take 7" and the like are 404, anything else is the server's own failure. The
// library's file name is left out of the message.
Reply library_error(const Error& error, const Library& library) {
  std::string m = error.message;
  const std::string prefix = library.path().string() + ": ";
  if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
  const bool missing = m.rfind("no ", 0) == 0 || m.find(" no ") != std::string::npos ||
                       m.find("not found") != std::string::npos || m.find("does not exist") != std::string::npos;
  return error_reply(missing ? 404 : 500, m);
}

nlohmann::ordered_json body_json(const BodyRecord& body) {
  return {{"name", body.name},       {"licence", body.licence},
          {"credit", body.credit},   {"joints", body.joint_names},
          {"bytes", body.size},      {"sha256", body.sha256},
          {"shipped", body.shipped}, {"glb", "/api/bodies/" + body.name + "/glb"}};
}

// The score as native JSON, or as the staff in SVG drawn in one column from 0 to `duration_s`, so that time runs
// straight up the page and the page can place its cursor.
Reply score_reply(const Score& score, double duration_s, std::string_view format) {
  if (format == "json") return Reply{200, "application/json", write_native_json(score)};
  RenderOptions options;
  options.to_s = duration_s;
  options.bars_per_column = 1 << 20;
  return Reply{200, "image/svg+xml", render_svg(score, options)};
}

}  // namespace

struct LibraryApi::LoadedMotion {
  Skeleton skeleton;
  Motion motion;
  std::string name;                 // "take 3", "clip 12"
  std::optional<ScoreOwner> owner;  // whose stored score goes with it
};

LibraryApi::LibraryApi(Library library) : library_(std::move(library)) {}
LibraryApi::~LibraryApi() = default;

Result<std::unique_ptr<LibraryApi>> LibraryApi::open(const std::filesystem::path& library_path) {
  auto library = Library::open(library_path, OpenMode::MustExist);
  if (!library) return library.error();
  return std::unique_ptr<LibraryApi>(new LibraryApi(std::move(*library)));
}

Result<LibraryApi::LoadedMotion> LibraryApi::load(OwnerKind kind, int64_t id) {
  if (kind == OwnerKind::Composition || kind == OwnerKind::Result) {
    auto composed_motion = composed(kind, id);
    if (!composed_motion) return composed_motion.error();
    return LoadedMotion{(*composed_motion)->skeleton, (*composed_motion)->motion, (*composed_motion)->name,
                        std::nullopt};
  }
  const ScoreOwner owner{kind == OwnerKind::Clip ? ScoreOwner::Kind::Clip : ScoreOwner::Kind::Take, id};
  auto item = workflow::find_library_item(library_, owner);
  if (!item) return item.error();
  auto parsed = workflow::load_item_motion(library_, *item);
  if (!parsed) return parsed.error();
  return LoadedMotion{std::move(parsed->skeleton), std::move(parsed->motion),
                      std::string(kind_name(kind)) + " " + std::to_string(id), owner};
}

Result<const ComposedMotion*> LibraryApi::composed(OwnerKind kind, int64_t id) {
  if (kind == OwnerKind::Composition) return composition_motion(id);
  const auto found = results_.find(id);
  if (found == results_.end()) {
    return Error{"no result " + std::to_string(id) + " (compose results are kept until the server stops; at most 16)"};
  }
  return &found->second;
}

Reply LibraryApi::composed_info(OwnerKind kind, std::string_view id_text) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  std::lock_guard lock(mutex_);
  auto composed_motion = composed(kind, *id);
  if (!composed_motion) return library_error(composed_motion.error(), library_);
  return json_reply((*composed_motion)->info(kind_name(kind), *id));
}

Reply LibraryApi::library_summary() {
  std::lock_guard lock(mutex_);
  auto takes = library_.list_takes();
  auto clips = library_.list_clips();
  auto compositions = library_.list_compositions();
  auto bodies = library_.list_bodies();
  if (!takes) return library_error(takes.error(), library_);
  if (!clips) return library_error(clips.error(), library_);
  if (!compositions) return library_error(compositions.error(), library_);
  if (!bodies) return library_error(bodies.error(), library_);
  return json_reply({{"library", library_.path().filename().string()},
                     {"schema_version", library_.schema_version()},
                     {"takes", takes->size()},
                     {"clips", clips->size()},
                     {"compositions", compositions->size()},
                     {"bodies", bodies->size()}});
}

Reply LibraryApi::takes() {
  std::lock_guard lock(mutex_);
  auto takes = library_.list_takes();
  if (!takes) return library_error(takes.error(), library_);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const TakeRecord& take : *takes) list.push_back(to_json(take));
  return json_reply({{"takes", list}});
}

Reply LibraryApi::take(std::string_view id_text) {
  const auto id = parse_positive_id(id_text);
  if (!id) return error_reply(400, "'" + std::string(id_text) + "' is not a take id (a positive whole number)");
  std::lock_guard lock(mutex_);
  auto take = library_.get_take(*id);
  if (!take) return library_error(take.error(), library_);
  auto score = library_.load_score(ScoreOwner{ScoreOwner::Kind::Take, *id});
  nlohmann::ordered_json document = to_json(*take);
  document["has_score"] = score && score->has_value();
  return json_reply(document);
}

Reply LibraryApi::clips(const std::optional<std::string>& take_id_text) {
  ClipFilter filter;
  if (take_id_text) {
    const auto id = parse_positive_id(*take_id_text);
    if (!id) return error_reply(400, "take='" + *take_id_text + "' is not a take id (a positive whole number)");
    filter.take_id = *id;
  }
  std::lock_guard lock(mutex_);
  auto clips = library_.list_clips(filter);
  if (!clips) return library_error(clips.error(), library_);
  auto takes = library_.list_takes();
  if (!takes) return library_error(takes.error(), library_);
  std::map<int64_t, double> rates;
  for (const TakeRecord& take : *takes) rates[take.id] = take.frame_rate;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ClipRecord& clip : *clips) {
    nlohmann::ordered_json item = to_json(clip, rates[clip.take_id]);
    item["frame_rate"] = rates[clip.take_id];
    list.push_back(item);
  }
  return json_reply({{"clips", list}});
}

Reply LibraryApi::clip(std::string_view id_text) {
  const auto id = parse_positive_id(id_text);
  if (!id) return error_reply(400, "'" + std::string(id_text) + "' is not a clip id (a positive whole number)");
  std::lock_guard lock(mutex_);
  auto clip = library_.get_clip(*id);
  if (!clip) return library_error(clip.error(), library_);
  auto take = library_.get_take(clip->take_id);
  if (!take) return library_error(take.error(), library_);
  nlohmann::ordered_json document = to_json(*clip, take->frame_rate);
  document["frame_rate"] = take->frame_rate;
  document["frames"] = clip->end_frame - clip->begin_frame;
  auto item = workflow::find_library_item(library_, ScoreOwner{ScoreOwner::Kind::Clip, *id});
  auto score = item ? workflow::find_item_score(library_, *item) : Result<std::optional<Score>>(item.error());
  document["has_score"] = score && score->has_value();
  return json_reply(document);
}

Reply LibraryApi::dances() {
  std::lock_guard lock(mutex_);
  auto dances = library_.list_dances();
  if (!dances) return library_error(dances.error(), library_);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const DanceRecord& dance : *dances) list.push_back(to_json(dance));
  return json_reply({{"dances", list}});
}

Reply LibraryApi::compositions() {
  std::lock_guard lock(mutex_);
  auto compositions = library_.list_compositions();
  if (!compositions) return library_error(compositions.error(), library_);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const CompositionRecord& composition : *compositions) {
    nlohmann::ordered_json recipe = nlohmann::ordered_json::parse(composition.recipe_json, nullptr, false);
    list.push_back({{"id", composition.id},
                    {"name", composition.name},
                    {"created_at", composition.created_at},
                    {"recipe", recipe.is_discarded() ? nlohmann::ordered_json(nullptr) : recipe}});
  }
  return json_reply({{"compositions", list}});
}

Reply LibraryApi::bodies() {
  std::lock_guard lock(mutex_);
  auto bodies = library_.list_bodies();
  if (!bodies) return library_error(bodies.error(), library_);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const BodyRecord& body : *bodies) list.push_back(body_json(body));
  return json_reply({{"bodies", list}});
}

Reply LibraryApi::body(std::string_view name) {
  std::lock_guard lock(mutex_);
  auto body = library_.get_body(name);
  if (!body) return library_error(body.error(), library_);
  return json_reply(body_json(*body));
}

Reply LibraryApi::body_glb(std::string_view name) {
  std::lock_guard lock(mutex_);
  auto glb = library_.body_glb(name);
  if (!glb) return library_error(glb.error(), library_);
  return Reply{200, "model/gltf-binary", std::move(*glb)};
}

Reply LibraryApi::search(const std::string& text) {
  std::lock_guard lock(mutex_);
  auto hits = library_.search(text);
  if (!hits) return library_error(hits.error(), library_);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const SearchHit& hit : *hits) {
    list.push_back(to_json(hit));
  }
  return json_reply({{"query", text}, {"hits", list}});
}

Reply LibraryApi::score(OwnerKind kind, std::string_view id_text, std::string_view format) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  if (format != "json" && format != "svg") return error_reply(400, "score format must be json or svg");
  std::lock_guard lock(mutex_);
  if (kind == OwnerKind::Composition || kind == OwnerKind::Result) {
    auto composed_motion = composed(kind, *id);
    if (!composed_motion) return library_error(composed_motion.error(), library_);
    if (!(*composed_motion)->score) {
      return error_reply(404, std::string(kind_name(kind)) + " " + std::to_string(*id) + " has no score");
    }
    return score_reply(*(*composed_motion)->score, (*composed_motion)->motion.duration_s(), format);
  }
  const ScoreOwner owner{kind == OwnerKind::Clip ? ScoreOwner::Kind::Clip : ScoreOwner::Kind::Take, *id};
  auto item = workflow::find_library_item(library_, owner);
  if (!item) return library_error(item.error(), library_);
  // A clip's own score, else its take's cut to the clip (what compose and laban use).
  auto score = workflow::find_item_score(library_, *item);
  if (!score) return library_error(score.error(), library_);
  if (!score->has_value()) {
    return error_reply(404, std::string(kind_name(kind)) + " " + std::to_string(*id) +
                                " has no score; run motionwave laban generate take " + std::to_string(item->take_id) +
                                " --save");
  }
  return score_reply(**score, item->frames.frame_count() / item->frame_rate, format);
}

Reply LibraryApi::motion_glb(OwnerKind kind, std::string_view id_text, std::string_view body) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  if (body.empty()) return error_reply(400, "name the body: ?body=female (GET /api/bodies lists them)");
  std::lock_guard lock(mutex_);
  if (auto known = library_.get_body(body); !known) return library_error(known.error(), library_);
  auto loaded = load(kind, *id);
  if (!loaded) return library_error(loaded.error(), library_);
  workflow::MotionEncoding encoding{"glb", "standard", std::string(body), true};
  auto encoded = workflow::encode_motion(&library_, loaded->skeleton, loaded->motion, encoding, loaded->name);
  if (!encoded) return error_reply(400, encoded.error().message);
  return Reply{200, "model/gltf-binary", std::move(encoded->bytes)};
}

Reply LibraryApi::motion_frames(OwnerKind kind, std::string_view id_text, std::map<std::string, std::string>& headers) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  std::lock_guard lock(mutex_);
  auto loaded = load(kind, *id);
  if (!loaded) return library_error(loaded.error(), library_);
  RetargetOptions options;
  options.allow_partial = true;
  Motion standard;
  if (workflow::same_rig(loaded->skeleton, standard_skeleton())) {
    standard = std::move(loaded->motion);
  } else {
    auto retargeted = retarget_to_standard(loaded->skeleton, loaded->motion, options, loaded->name);
    if (!retargeted) return error_reply(400, retargeted.error().message);
    standard = std::move(retargeted->motion);
  }
  const std::vector<float> positions = global_positions(standard_skeleton(), standard);
  headers["X-MotionWave-Frames"] = std::to_string(standard.frame_count);
  headers["X-MotionWave-Joints"] = std::to_string(standard.joint_count);
  headers["X-MotionWave-Frame-Rate"] = std::to_string(standard.frame_rate);
  std::string joints;
  for (std::string_view name : standard_joint_names()) joints += (joints.empty() ? "" : ",") + std::string(name);
  headers["X-MotionWave-Joint-Names"] = joints;
  std::string bytes(positions.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), positions.data(), bytes.size());
  return Reply{200, "application/octet-stream", std::move(bytes)};
}

}  // namespace mw::view

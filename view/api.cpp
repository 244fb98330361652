#include "view/api.h"

#include <sys/stat.h>

#include <algorithm>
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
#include "workflow/motion_credit.h"
#include "workflow/motion_encoding.h"

namespace mw::view {

// Text from the library or the request that is not UTF-8 (a damaged row) is sent with U+FFFD for each bad byte
// rather than failing the reply.
Reply error_reply(int status, const std::string& message) {
  return Reply{
      status, "application/json",
      nlohmann::ordered_json{{"error", message}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)};
}

size_t motion_bytes(const Motion& motion) {
  return sizeof(float) *
         (motion.local_rotations.size() + motion.root_positions.size() + motion.joint_translations.size());
}

int http_status(ErrorKind kind, int otherwise) {
  switch (kind) {
    case ErrorKind::NotFound:
      return 404;
    case ErrorKind::Invalid:
    case ErrorKind::MissingInput:
      return 400;
    case ErrorKind::Forbidden:
      return 403;
    case ErrorKind::NoSpace:
      return 507;  // Insufficient Storage
    case ErrorKind::Conflict:
    case ErrorKind::Referenced:
      return 409;
    case ErrorKind::Failed:
      break;
  }
  return otherwise;
}

Reply json_reply(const nlohmann::ordered_json& document, int status) {
  return Reply{status, "application/json", document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)};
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

// A library's message without the "PATH: " it starts with.
std::string without_path(const std::string& message, const std::filesystem::path& path) {
  const std::string prefix = path.string() + ": ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

// A library error as a reply, its status from its kind; the library's file name is left out of the message.
Reply library_error(const Error& error, const Library& library) {
  return error_reply(http_status(error.kind, 500), without_path(error.message, library.path()));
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

LibraryApi::LibraryApi(Library library, std::filesystem::path path)
    : library_(std::move(library)), library_path_(std::move(path)) {}
LibraryApi::~LibraryApi() = default;

std::optional<LibraryApi::FileStamp> LibraryApi::stamp_of(const std::filesystem::path& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return std::nullopt;
  FileStamp stamp;
  stamp.size = static_cast<uint64_t>(status.st_size);
  stamp.modified_ns = static_cast<int64_t>(status.st_mtim.tv_sec) * 1000000000 + status.st_mtim.tv_nsec;
  struct stat wal {};
  stamp.has_wal = ::stat((path.string() + "-wal").c_str(), &wal) == 0;
  return stamp;
}

Result<std::unique_ptr<LibraryApi>> LibraryApi::open(const std::filesystem::path& library_path) {
  // Taken before opening: a change made while the file is opened is then seen as a change at the first request.
  const std::optional<FileStamp> stamp = stamp_of(library_path);
  // Read-only: nothing the viewer reads can write the file, and an older schema is refused, not migrated.
  auto library = Library::open(library_path, OpenMode::ReadOnly);
  if (!library) return library.error();
  struct stat status {};
  if (::stat(library_path.c_str(), &status) != 0)
    return Error{library_path.string() + ": cannot stat the library file"};
  std::unique_ptr<LibraryApi> api(new LibraryApi(std::move(*library), library_path));
  api->library_device_ = static_cast<uint64_t>(status.st_dev);
  api->library_inode_ = static_cast<uint64_t>(status.st_ino);
  if (api->library_.immutable()) api->opened_stamp_ = stamp;
  return api;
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

// The caller has checked the cache's generation.
Result<std::shared_ptr<const ComposedMotion>> LibraryApi::composed(OwnerKind kind, int64_t id) {
  if (kind == OwnerKind::Composition) return composition_motion(id);
  if (auto kept = composed_.find("result/" + std::to_string(id))) return kept;
  return Error{"no result " + std::to_string(id) + " (the viewer keeps the last " + std::to_string(kResultsKept) +
                   " compose results while memory allows, until it stops; compose again)",
               ErrorKind::NotFound};
}

std::optional<std::string> LibraryApi::library_file_problem() {
  std::lock_guard lock(mutex_);
  if (auto replaced = replaced_problem()) return replaced;
  return reopen_if_changed();
}

std::optional<std::string> LibraryApi::replaced_problem() const {
  struct stat status {};
  const bool same = ::stat(library_path_.c_str(), &status) == 0 &&
                    static_cast<uint64_t>(status.st_dev) == library_device_ &&
                    static_cast<uint64_t>(status.st_ino) == library_inode_;
  if (same) return std::nullopt;
  return "the library file " + library_path_.filename().string() +
         " was replaced or removed while the viewer ran; the viewer no longer reads or writes it (restart the "
         "viewer on the new file)";
}

// An immutable connection reads the file with no locks and ignores any -wal: once another user writes the file it
// would answer from the old pages, or from a mixture of old and new. Opened again, it reads the file as it is now
// (immutable again when no -wal is there, else through the -wal as any reader does).
std::optional<std::string> LibraryApi::reopen_if_changed() {
  if (!library_.immutable()) return std::nullopt;
  const std::optional<FileStamp> now = stamp_of(library_path_);
  if (now && now == opened_stamp_) return std::nullopt;
  auto reopened = Library::open(library_path_, OpenMode::ReadOnly);
  if (!reopened) {
    const std::string why = without_path(reopened.error().message, library_path_);
    return "the library file " + library_path_.filename().string() +
           " changed since the viewer opened it (another user writes it) and cannot be read again: " + why;
  }
  library_ = std::move(*reopened);
  opened_stamp_ = library_.immutable() ? now : std::nullopt;
  return std::nullopt;
}

std::optional<std::string> LibraryApi::library_changed_while_read() {
  std::lock_guard lock(mutex_);
  if (!library_.immutable() || !opened_stamp_) return std::nullopt;
  // A -wal appearing leaves the file's own pages as they were; only a write to the file itself can tear a read.
  const std::optional<FileStamp> now = stamp_of(library_path_);
  if (now && now->size == opened_stamp_->size && now->modified_ns == opened_stamp_->modified_ns) return std::nullopt;
  return "the library file " + library_path_.filename().string() +
         " changed while the viewer read it (another user writes it, and the viewer, which cannot write its "
         "folder, reads it without locks); ask again";
}

Result<Library> LibraryApi::open_for_saving() {
  const std::string name = library_path_.filename().string();
  auto library = Library::open(library_path_, OpenMode::MustExist);
  if (!library) {
    const std::string why = without_path(library.error().message, library_path_);
    return Error{"cannot open the library " + name + " for writing to save the composition: " + why,
                 library.error().kind};
  }
  if (library->read_only()) {
    return Error{"the viewer's user cannot write the library " + name +
                     " (the file or its folder is read-only); the composition was not saved",
                 ErrorKind::Forbidden};
  }
  // The file opened for writing must be the one the viewer reads (it was checked before the route, by path).
  if (auto replaced = replaced_problem()) return Error{*replaced};
  return library;
}

Reply LibraryApi::composed_info(OwnerKind kind, std::string_view id_text) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  std::lock_guard lock(mutex_);
  check_cache_generation();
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
  auto performances = library_.list_performances();
  if (!takes) return library_error(takes.error(), library_);
  if (!performances) return library_error(performances.error(), library_);
  if (!clips) return library_error(clips.error(), library_);
  if (!compositions) return library_error(compositions.error(), library_);
  if (!bodies) return library_error(bodies.error(), library_);
  return json_reply({{"library", library_.path().filename().string()},
                     {"schema_version", library_.schema_version()},
                     {"takes", takes->size()},
                     {"clips", clips->size()},
                     {"compositions", compositions->size()},
                     {"performances", performances->size()},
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
  // The performance the take is a dancer of, so that the page can open the others with it.
  auto performance = library_.performance_of_take(*id);
  if (!performance) return library_error(performance.error(), library_);
  document["performance"] = *performance
                                ? nlohmann::ordered_json{{"id", (*performance)->id}, {"name", (*performance)->name}}
                                : nlohmann::ordered_json(nullptr);
  // Its dance's record (the page shows the dance's fields, music and production, with the take's).
  if (take->dance_id) {
    auto dance = library_.get_dance(*take->dance_id);
    if (!dance) return library_error(dance.error(), library_);
    document["dance_record"] = to_json(*dance);
  }
  // Each original's last fixity check (motionwave verify), shown in the page's catalogue record.
  auto checks = library_.fixity_events(*id);
  if (!checks) return library_error(checks.error(), library_);
  document["fixity"] = last_fixity_json(*take, *checks);
  // The take it was solved from (its markers are drawn over the body) and the takes solved from it.
  auto from = library_.derived_from(*id);
  auto derived = library_.derivations_of(*id);
  if (!from) return library_error(from.error(), library_);
  if (!derived) return library_error(derived.error(), library_);
  const auto link = [](int64_t other, const TakeDerivation& d) {
    return nlohmann::ordered_json{{"take", other}, {"method", d.method}, {"created_at", d.created_at}};
  };
  document["derived_from"] = *from ? link((*from)->source_take_id, **from) : nlohmann::ordered_json(nullptr);
  document["derived_takes"] = nlohmann::ordered_json::array();
  for (const TakeDerivation& d : *derived) document["derived_takes"].push_back(link(d.take_id, d));
  // Whose motion it is and under what licence, shown beside the body's credit.
  auto credit = workflow::credit_of_takes(library_, {*id});
  if (!credit) return library_error(credit.error(), library_);
  document["motion_credit"] = credit->line();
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
  auto credit = workflow::credit_of_takes(library_, {take->id});
  if (!credit) return library_error(credit.error(), library_);
  document["motion_credit"] = credit->line();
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
    check_cache_generation();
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
    // In the API's terms: the item's record says "has_score": false; no stored score belongs to it or its take.
    return error_reply(404, std::string(kind_name(kind)) + " " + std::to_string(*id) +
                                " has no score (\"has_score\": false): none is stored for it or for its take " +
                                std::to_string(item->take_id));
  }
  return score_reply(**score, item->frames.frame_count() / item->frame_rate, format);
}

void LibraryApi::check_cache_generation() {
  auto generation = library_.generation();
  const std::optional<int64_t> now = generation ? std::optional<int64_t>(*generation) : std::nullopt;
  if (now && cache_generation_ == now) return;
  standard_motions_.clear();
  replies_.clear();
  composed_.erase_prefix("composition/");
  pose_index_.reset();
  cache_generation_ = now;
}

std::optional<Reply> LibraryApi::refresh_cache(OwnerKind kind, int64_t id) {
  check_cache_generation();
  if (kind != OwnerKind::Composition) return std::nullopt;
  // A composition's replay, made again if its row changed (which drops what the cache made of the old one).
  if (auto current = composed(kind, id); !current) return library_error(current.error(), library_);
  return std::nullopt;
}

std::pair<size_t, size_t> LibraryApi::cache_bytes() {
  std::lock_guard lock(mutex_);
  return {standard_motions_.used_bytes(), replies_.used_bytes()};
}

namespace {

std::string cache_key(OwnerKind kind, int64_t id) { return std::string(kind_name(kind)) + "/" + std::to_string(id); }

}  // namespace

// The owner's motion on the standard skeleton, as encode_motion makes it for export (workflow/motion_encoding.h):
// the motion itself when it is on the standard skeleton already, else retargeted (limbs a rig lacks held at rest).
Result<std::shared_ptr<const LibraryApi::CachedMotion>> LibraryApi::standard_motion(OwnerKind kind, int64_t id,
                                                                                    bool& retarget_failed) {
  retarget_failed = false;  // the caller has checked the cache's generation
  const std::string key = cache_key(kind, id);
  if (auto kept = standard_motions_.find(key)) return kept;
  auto loaded = load(kind, id);
  if (!loaded) return loaded.error();
  auto standard = workflow::standard_motion(loaded->skeleton, loaded->motion, true, loaded->name);
  retarget_failed = !standard.ok();
  if (!standard) return standard.error();
  auto cached = std::make_shared<const CachedMotion>(CachedMotion{std::move(standard->motion), loaded->name});
  standard_motions_.insert(key, cached, motion_bytes(cached->motion));
  return cached;
}

// A rig that cannot be retargeted is the request's failure (400); a missing item is 404.
Reply LibraryApi::motion_failure(const Error& error, bool retarget_failed) const {
  return retarget_failed ? error_reply(400, error.message) : library_error(error, library_);
}

Result<const GlbBody*> LibraryApi::glb_body(const BodyRecord& body) {
  const std::string key = body.name + "/" + body.sha256;
  if (const auto found = glb_bodies_.find(key); found != glb_bodies_.end()) return &found->second;
  auto glb = library_.body_glb(body.name);
  if (!glb) return glb.error();
  auto parsed = GlbBody::parse(*glb, "body " + body.name);
  if (!parsed) return parsed.error();
  return &glb_bodies_.emplace(key, std::move(*parsed)).first->second;
}

namespace {

// The takes an owner's motion comes from: a take itself, a clip's take, a stored composition's pinned sources; an
// unsaved result's are not kept (none).
Result<std::vector<int64_t>> credit_takes(const Library& library, OwnerKind kind, int64_t id) {
  if (kind == OwnerKind::Take) return std::vector<int64_t>{id};
  if (kind == OwnerKind::Clip) {
    MW_ASSIGN_OR_RETURN(const ClipRecord clip, library.get_clip(id));
    return std::vector<int64_t>{clip.take_id};
  }
  std::vector<int64_t> takes;
  if (kind == OwnerKind::Composition) {
    MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> pins, library.composition_sources(id));
    for (const CompositionSource& pin : pins) takes.push_back(pin.take_id);
  }
  return takes;
}

}  // namespace

Reply LibraryApi::motion_glb(OwnerKind kind, std::string_view id_text, std::string_view body) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  if (body.empty()) return error_reply(400, "name the body: ?body=female (GET /api/bodies lists them)");
  std::lock_guard lock(mutex_);
  auto known = library_.get_body(body);
  if (!known) return library_error(known.error(), library_);
  if (auto stale = refresh_cache(kind, *id)) return std::move(*stale);
  const std::string key = cache_key(kind, *id) + "/glb/" + known->name + "/" + known->sha256;
  auto kept = replies_.find(key);
  if (!kept) {
    bool retarget_failed = false;
    auto standard = standard_motion(kind, *id, retarget_failed);
    if (!standard) return motion_failure(standard.error(), retarget_failed);
    auto prepared = glb_body(*known);
    if (!prepared) return error_reply(400, prepared.error().message);
    GlbExportOptions options;
    options.animation_name = (*standard)->name;
    // The motion's sources, as `export --format glb` names them (workflow/motion_credit.h).
    auto takes = credit_takes(library_, kind, *id);
    if (!takes) return library_error(takes.error(), library_);
    if (!takes->empty()) {
      auto credit = workflow::credit_of_takes(library_, *takes);
      if (!credit) return library_error(credit.error(), library_);
      options.motion_copyright = credit->line();
      options.motion_credit_json = credit->json().dump();
    }
    auto bytes = export_glb(**prepared, (*standard)->motion, options);
    if (!bytes) return error_reply(400, bytes.error().message);
    kept = std::make_shared<const CachedReply>(CachedReply{std::move(*bytes), {}});
    replies_.insert(key, kept, kept->bytes.size());
  }
  return Reply{200, "model/gltf-binary", {}, std::shared_ptr<const std::string>(kept, &kept->bytes)};
}

Reply LibraryApi::motion_frames(OwnerKind kind, std::string_view id_text, std::map<std::string, std::string>& headers) {
  const auto id = parse_positive_id(id_text);
  if (!id) {
    return error_reply(400,
                       "'" + std::string(id_text) + "' is not a " + kind_name(kind) + " id (a positive whole number)");
  }
  std::lock_guard lock(mutex_);
  if (auto stale = refresh_cache(kind, *id)) return std::move(*stale);
  const std::string key = cache_key(kind, *id) + "/frames";
  auto kept = replies_.find(key);
  if (!kept) {
    bool retarget_failed = false;
    auto standard = standard_motion(kind, *id, retarget_failed);
    if (!standard) return motion_failure(standard.error(), retarget_failed);
    const Motion& motion = (*standard)->motion;
    CachedReply reply;
    const std::vector<float> positions = global_positions(standard_skeleton(), motion);
    reply.headers["X-MotionWave-Frames"] = std::to_string(motion.frame_count);
    reply.headers["X-MotionWave-Joints"] = std::to_string(motion.joint_count);
    reply.headers["X-MotionWave-Frame-Rate"] = std::to_string(motion.frame_rate);
    std::string joints;
    for (std::string_view name : standard_joint_names()) joints += (joints.empty() ? "" : ",") + std::string(name);
    reply.headers["X-MotionWave-Joint-Names"] = joints;
    reply.bytes.resize(positions.size() * sizeof(float));
    std::memcpy(reply.bytes.data(), positions.data(), reply.bytes.size());
    kept = std::make_shared<const CachedReply>(std::move(reply));
    replies_.insert(key, kept, kept->bytes.size());
  }
  headers = kept->headers;
  return Reply{200, "application/octet-stream", {}, std::shared_ptr<const std::string>(kept, &kept->bytes)};
}

}  // namespace mw::view

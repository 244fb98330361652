// The viewer's JSON API (docs/viewer.md), independent of HTTP: each call takes the request's parts and returns
// the reply. The library is opened read-only once and kept (opened again only when it was opened immutable and
// has changed since; library_file_problem); calls are serialised (a Library is used by one thread at a time), so
// the HTTP server may call from its worker threads.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "body/glb_export.h"
#include "db/library.h"
#include "index/pose_index.h"
#include "laban/score.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"
#include "view/motion_cache.h"

namespace mw::view {

struct Reply {
  Reply(int status_ = 200, std::string content_type_ = "application/json", std::string body_ = "",
        std::shared_ptr<const std::string> shared_body_ = nullptr)
      : status(status_),
        content_type(std::move(content_type_)),
        body(std::move(body_)),
        shared_body(std::move(shared_body_)) {}
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  // Instead of `body`: bytes the API keeps (its motion cache), sent from where they are without a copy.
  std::shared_ptr<const std::string> shared_body = nullptr;
  // Instead of `body`: bytes that live as long as the program (the embedded page), sent without a copy.
  std::string_view static_body;
  std::string cache_control = "no-store";
};

// {"error": message} with the status (400 for a malformed request, 404 for something that is not there).
Reply error_reply(int status, const std::string& message);
Reply json_reply(const nlohmann::ordered_json& document, int status = 200);
// The HTTP status for an error of `kind` (404 NotFound, 400 Invalid and MissingInput, 403 Forbidden, 409 Conflict
// and Referenced); `otherwise` for a plain failure: 500 where the server failed, 400 where the request's own
// input did (a composition that cannot be made of the clips it names).
int http_status(ErrorKind kind, int otherwise);
// The bytes of a motion's tracks, as the caches count them.
size_t motion_bytes(const Motion& motion);

// A motion's owner: a take, a clip (its take's frame range), a stored composition, or a result of POST /api/compose
// (kept in memory until the server stops).
enum class OwnerKind { Take, Clip, Composition, Result };

// A composed motion as the viewer keeps it: the motion, its spliced score, and where A, the transitions and B lie.
struct ComposedMotion {
  std::string name;
  Skeleton skeleton;
  Motion motion;
  std::optional<Score> score;
  nlohmann::ordered_json marks;  // [{"kind": "a"|"transition"|"b", "label", "from_s", "to_s"}]
  nlohmann::ordered_json joins;
  std::vector<std::string> warnings;
  std::string retarget_note;
  std::string source;  // a stored composition's row as replayed (created_at and recipe), to tell it is current
  nlohmann::ordered_json info(const std::string& kind, int64_t id) const;
  size_t bytes() const;  // about what it holds in memory, for the cache's bound
};

class LibraryApi {
 public:
  // Opens the library read-only (OpenMode::ReadOnly) for everything the viewer reads: nothing is written through
  // this connection, and a library of an older schema is refused ("... needs migrating ...; open it once for
  // writing"), not migrated. The one write, a compose asked to "save", opens the file for writing for that save
  // alone and closes it after.
  static Result<std::unique_ptr<LibraryApi>> open(const std::filesystem::path& library_path);
  ~LibraryApi();
  LibraryApi(const LibraryApi&) = delete;
  LibraryApi& operator=(const LibraryApi&) = delete;

  Reply library_summary();
  Reply takes();
  Reply take(std::string_view id_text);
  Reply clips(const std::optional<std::string>& take_id_text);
  Reply clip(std::string_view id_text);
  Reply dances();
  Reply compositions();
  Reply bodies();
  Reply body(std::string_view name);
  Reply body_glb(std::string_view name);
  Reply search(const std::string& text);
  // The owner's score as native JSON ("json") or as the staff in SVG ("svg"), drawn in one column from 0 to the
  // motion's duration so that the page can place its cursor.
  Reply score(OwnerKind kind, std::string_view id_text, std::string_view format);
  // The owner's motion retargeted onto the standard skeleton, as a GLB on `body`: the bytes `motionwave export
  // ... --format glb --body NAME` writes. The retargeted motion and the replies are kept (see kCacheBytes).
  Reply motion_glb(OwnerKind kind, std::string_view id_text, std::string_view body);
  // The same motion as little-endian float32 joint world positions, frame by frame (x, y, z per joint), with its
  // shape in the X-MotionWave-* headers (see docs/viewer.md); `headers` receives them.
  Reply motion_frames(OwnerKind kind, std::string_view id_text, std::map<std::string, std::string>& headers);
  // What the motion cache holds at most, in bytes: the motions on the standard skeleton (about 4.7 MB per
  // 10,000 frames), the replies made from them (a 10,000-frame GLB on the female body is 6.6 MB, its joint
  // positions 3.5 MB) and the composed motions (stored compositions replayed, compose results), each bounded by
  // this, least recently used dropped first: at most 3 x kCacheBytes in all. Everything but the compose results
  // is dropped when the library's generation changes (a take imported, a clip or composition added or removed).
  static constexpr size_t kCacheBytes = size_t(256) << 20;
  // Bytes held by the motion cache now (motions, replies), for tests.
  std::pair<size_t, size_t> cache_bytes();

  // Moments like frame `frame` of the take, clip, composition or compose result, from the library's pose index
  // (built by motionwave index build; loaded on first use and kept); a composed frame's pose is measured on the
  // composed motion. view/api_query.cpp.
  Reply pose_query(OwnerKind kind, std::string_view id_text, std::string_view frame_text, std::string_view k_text);
  // Spans of the stored scores where the Laban query holds, best first (laban/query.h).
  Reply laban_query(const std::string& text, std::string_view within_text);
  // A stored composition (replayed once, then kept) or a compose result: its frames, rate, marks and joins.
  Reply composed_info(OwnerKind kind, std::string_view id_text);
  // Why the server must not touch its library any more, or nothing: the file at the library's path is no longer
  // the one opened (replaced by `mv`, or removed), and SQLite would write the old file's journal beside the new
  // one. Checked before every route. A library opened `immutable` (Library::immutable: a folder the viewer's user
  // cannot write) that has changed since (a -wal beside it, or another size or modification time) is opened again
  // first, so that no answer mixes the old file with the new; why it cannot be, if it cannot.
  std::optional<std::string> library_file_problem();
  // After a route: why its answer may mix two states of the file, or nothing. Only a library opened `immutable`
  // can be read torn (SQLite takes no locks on it): its file changed while the route read it.
  std::optional<std::string> library_changed_while_read();
  // Composes two library references with the request's settings (JSON, see docs/viewer.md); saves the recipe as a
  // composition only when "save" names it. view/api_compose.cpp.
  Reply compose(const std::string& body);

  // Runs `use(Library&)` under the lock every route of this class takes: how a view/api_NAME.cpp of its own (a new
  // panel's routes, view/impl/route.h) reads the library.
  template <class Use>
  decltype(auto) with_library(Use&& use) {
    std::lock_guard<std::mutex> lock(mutex_);
    return use(library_);
  }

 private:
  LibraryApi(Library library, std::filesystem::path path);
  struct LoadedMotion;
  // The library file's size and modification time, and whether a -wal is beside it: what changes when another
  // process writes it.
  struct FileStamp {
    uint64_t size = 0;
    int64_t modified_ns = 0;
    bool has_wal = false;
    bool operator==(const FileStamp&) const = default;
  };
  static std::optional<FileStamp> stamp_of(const std::filesystem::path& path);
  // Under mutex_: library_file_problem's work.
  std::optional<std::string> replaced_problem() const;
  std::optional<std::string> reopen_if_changed();
  // The library opened for writing for one save (Forbidden when the viewer's user cannot write it).
  Result<Library> open_for_saving();
  Result<LoadedMotion> load(OwnerKind kind, int64_t id);
  // Under mutex_: the pose index, opened on first use (NotFound when the library has none).
  Status open_pose_index();
  Reply composed_pose_query(OwnerKind kind, int64_t id, int frame, const PoseQueryOptions& options);

  std::mutex mutex_;
  Library library_;
  std::unique_ptr<PoseIndex> pose_index_;  // loaded by the first pose query
  // Replayed stored compositions ("composition/ID", dropped with the rest when the library's generation changes)
  // and compose results ("result/ID", at most kResultsKept, the oldest dropped first), bounded by bytes as the
  // motion cache is.
  BoundedCache<ComposedMotion> composed_{kCacheBytes};
  static constexpr size_t kResultsKept = 16;
  std::deque<int64_t> result_ids_;
  int64_t last_result_id_ = 0;
  Result<std::shared_ptr<const ComposedMotion>> composition_motion(int64_t id);
  void keep_result(int64_t id, ComposedMotion result);
  void drop_composed(const std::string& key);
  // The library file as opened (device and inode), to refuse requests once it has been replaced or removed.
  const std::filesystem::path library_path_;
  uint64_t library_device_ = 0;
  uint64_t library_inode_ = 0;
  // For a library opened immutable: the file as it was when opened (reopen_if_changed).
  std::optional<FileStamp> opened_stamp_;

  // The motion cache (under mutex_). A cached reply: its bytes and its headers.
  struct CachedMotion {
    Motion motion;     // on the standard skeleton
    std::string name;  // "take 3", as the GLB's animation is named
  };
  struct CachedReply {
    std::string bytes;
    std::map<std::string, std::string> headers;
  };
  // Empties the cache when the library's generation is not the one it was filled at.
  void check_cache_generation();
  // check_cache_generation, and for a composition its replay made current; the error reply if it is not there.
  std::optional<Reply> refresh_cache(OwnerKind kind, int64_t id);
  // The owner's motion on the standard skeleton; `retarget_failed` tells a rig that cannot be retargeted from an
  // owner that is not there.
  Result<std::shared_ptr<const CachedMotion>> standard_motion(OwnerKind kind, int64_t id, bool& retarget_failed);
  Reply motion_failure(const Error& error, bool retarget_failed) const;
  Result<const GlbBody*> glb_body(const BodyRecord& body);
  BoundedCache<CachedMotion> standard_motions_{kCacheBytes};
  BoundedCache<CachedReply> replies_{kCacheBytes};
  std::map<std::string, GlbBody> glb_bodies_;  // parsed bodies, by name and SHA-256
  std::optional<int64_t> cache_generation_;
  Result<std::shared_ptr<const ComposedMotion>> composed(OwnerKind kind, int64_t id);
};

// A positive whole number, or nullopt.
std::optional<int64_t> parse_positive_id(std::string_view text);

}  // namespace mw::view

// The viewer's JSON API (docs/viewer.md), independent of HTTP: each call takes the request's parts and returns
// the reply. The library is opened once and kept; calls are serialised (a Library is used by one thread at a
// time), so the HTTP server may call from its worker threads.
#pragma once

#include <cstdint>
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
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  // Instead of `body`: bytes the API keeps (its motion cache), sent from where they are without a copy.
  std::shared_ptr<const std::string> shared_body = nullptr;
};

// {"error": message} with the status (400 for a malformed request, 404 for something that is not there).
Reply error_reply(int status, const std::string& message);
Reply json_reply(const nlohmann::ordered_json& document, int status = 200);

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
  nlohmann::ordered_json info(const std::string& kind, int64_t id) const;
};

class LibraryApi {
 public:
  // Opens the library read-only (the viewer never changes it unless a compose asks to save).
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
  // 10,000 frames) and the replies made from them (a 10,000-frame GLB on the female body is 6.6 MB, its joint
  // positions 3.5 MB), each bounded by this, least recently used dropped first. Everything is dropped when the
  // library's generation changes (a take imported, a clip added or removed).
  static constexpr size_t kCacheBytes = size_t(256) << 20;
  // Bytes held by the motion cache now (motions, replies), for tests.
  std::pair<size_t, size_t> cache_bytes();

  // Moments like frame `frame` of the take or clip, from the library's pose index (built by motionwave index
  // build; loaded on first use and kept). view/api_query.cpp.
  Reply pose_query(OwnerKind kind, std::string_view id_text, std::string_view frame_text, std::string_view k_text);
  // Spans of the stored scores where the Laban query holds, best first (laban/query.h).
  Reply laban_query(const std::string& text, std::string_view within_text);
  // A stored composition (replayed once, then kept) or a compose result: its frames, rate, marks and joins.
  Reply composed_info(OwnerKind kind, std::string_view id_text);
  // Composes two library references with the request's settings (JSON, see docs/viewer.md); saves the recipe as a
  // composition only when "save" names it. view/api_compose.cpp.
  Reply compose(const std::string& body);

 private:
  explicit LibraryApi(Library library);
  struct LoadedMotion;
  Result<LoadedMotion> load(OwnerKind kind, int64_t id);

  std::mutex mutex_;
  Library library_;
  std::unique_ptr<PoseIndex> pose_index_;           // loaded by the first pose query
  std::map<int64_t, ComposedMotion> compositions_;  // replayed stored compositions, by id
  std::map<int64_t, ComposedMotion> results_;       // compose results, by their own id (at most 16 kept)
  int64_t last_result_id_ = 0;
  Result<const ComposedMotion*> composition_motion(int64_t id);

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
  // The owner's motion on the standard skeleton; `retarget_failed` tells a rig that cannot be retargeted from an
  // owner that is not there.
  Result<std::shared_ptr<const CachedMotion>> standard_motion(OwnerKind kind, int64_t id, bool& retarget_failed);
  Reply motion_failure(const Error& error, bool retarget_failed) const;
  Result<const GlbBody*> glb_body(const BodyRecord& body);
  BoundedCache<CachedMotion> standard_motions_{kCacheBytes};
  BoundedCache<CachedReply> replies_{kCacheBytes};
  std::map<std::string, GlbBody> glb_bodies_;  // parsed bodies, by name and SHA-256
  std::optional<int64_t> cache_generation_;
  Result<const ComposedMotion*> composed(OwnerKind kind, int64_t id);
};

// A positive whole number, or nullopt.
std::optional<int64_t> parse_positive_id(std::string_view text);

}  // namespace mw::view

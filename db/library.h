// The library file: one SQLite file holding the catalogue (dances, performers, takes, clips), the original bytes
// of every imported file and the decoded motions. See docs/library-file.md for the schema.
//
// Every method returns a Result; none throws. Every write is one transaction: on any error (or a cancelled
// import) the file is exactly as it was. One Library is used by one thread at a time; several processes may open
// the same file (SQLite's WAL locking; a writer waits up to 5 s for another).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/records.h"
#include "motion/motion_file.h"
#include "motion/result.h"

namespace mw {

// The schema version this build writes; files of older versions are migrated on open.
inline constexpr int kLibrarySchemaVersion = 8;

enum class OpenMode {
  CreateIfMissing,  // create and initialise the file if it does not exist
  MustExist,        // fail if it does not exist
  ReadOnly,         // must exist and be of the current version; nothing is ever written
};

class Library {
 public:
  // Opens or creates the file, switches it to WAL, turns foreign keys on and runs the missing migrations (each in
  // its own transaction; all in one for a new file, which is removed again when they fail). Refuses a file that is
  // not a MotionWave library, or whose schema is newer than this build, without changing it. ReadOnly on a file
  // the user may write is a read-write connection with query_only, so that its close leaves no -wal or -shm.
  static Result<Library> open(const std::filesystem::path& path, OpenMode mode);

  Library(Library&&) noexcept;
  Library& operator=(Library&&) noexcept;
  ~Library();

  const std::filesystem::path& path() const;
  int schema_version() const;
  // Whether every write is refused: opened ReadOnly, or a file or folder the user cannot write.
  bool read_only() const;
  // Whether the file was opened `immutable` (read-only, in a folder the user cannot write, with no -wal beside it):
  // SQLite then reads the file with no locks and no -shm, assuming nobody changes it, so a write by another user
  // is not seen and can make later reads inconsistent; a caller that stays open must notice the file changed and
  // open it again.
  bool immutable() const;
  // Incremented by every write that changes motions or clips (a take imported, a clip added or removed). The pose
  // index records the generation it was built from, to detect that it is stale.
  Result<int64_t> generation() const;

  // Runs `body` inside one read transaction, so that every read it makes through this Library sees the file as it
  // was at the first of them, whatever other processes write meanwhile (WAL snapshots). `body` may only read: a
  // write inside it is refused. Returns `body`'s error unchanged, or the error of beginning or ending the
  // transaction.
  Status read_transaction(const std::function<Status()>& body) const;
  // Runs `body`, whose writes (import_take, add_clip, save_score, ...) then all happen in this one write
  // transaction: all of them are kept, or, when `body` fails, none (import bag restores a bag so).
  Status write_transaction(const std::function<Status()>& body);

  // Imports one take in one transaction. `source_name` is the file's name, `original_bytes` its exact content,
  // `parsed` what the reader made of it (options.companion_files: other files it was read from, kept too). If a
  // take read from the same files exists (the same SHA-256 of `original_bytes` and of every companion file, in
  // order: an AMC with another ASF is another take), nothing changes and the outcome is `skipped` with its id. The
  // dance and the performers are found by name or created; an existing dance keeps its fields (empty ones are filled
  // in, tags are added; a differing value becomes a warning).
  Result<ImportResult> import_take(const TakeMetadata& metadata, std::string_view source_name,
                                   std::string_view original_bytes, const ParsedMotion& parsed,
                                   const ImportOptions& options = {});
  // Imports a marker take (the labelled marker tracks of an optical capture, no skeleton) in one transaction, as
  // import_take does a skeleton take (db/library_markers.cpp): the same dedup by its files' SHA-256, metadata,
  // companion files and performance, the stage "markers" in place of "skeleton" and "motion". The capture is stored
  // as given, its Filled samples marked filled; `how` says what kind of file it came from and how it was gap-filled.
  Result<ImportResult> import_marker_take(const TakeMetadata& metadata, std::string_view source_name,
                                          std::string_view original_bytes, const MarkerCapture& capture,
                                          const MarkerImport& how, const ImportOptions& options = {});
  // A marker take's tracks, verified (the blob's CRC, its sizes against the record). A skeleton take is a Conflict.
  Result<StoredMarkers> load_markers(int64_t take_id) const;
  // Adds a skeleton take derived from take `source_take_id` (a skeleton solved from its markers) in one write
  // transaction: the take inherits the source's catalogue record (dance, performers, date, place, capture system,
  // licence, notes, tags, fields but its accession), its original is the BVH of `derived` (written by write_bvh,
  // named after the source: "Qualisys.solved.bvh"), and take_derivation links it to its source with `method`, the
  // parameters and the report (JSON objects). Deriving the same motion again finds the take already there
  // (Skipped, its id). Nothing changes on any error.
  Result<ImportResult> add_derived_take(int64_t source_take_id, const ParsedMotion& derived,
                                        std::string_view parameters_json, std::string_view report_json,
                                        std::string_view method = kMarkerSolveMethod);
  // The take `take_id` was derived from, if any; the takes derived from it, oldest first. NotFound without the take.
  Result<std::optional<TakeDerivation>> derived_from(int64_t take_id) const;
  Result<std::vector<TakeDerivation>> derivations_of(int64_t take_id) const;
  // The take read from this one file alone, by its SHA-256 (lowercase hex), if any: lets a caller skip parsing a
  // known file. A take read with companion files (an AMC and its ASF) is not found by its first file's hash.
  Result<std::optional<int64_t>> find_take_by_sha256(std::string_view sha256) const;

  Result<std::vector<TakeRecord>> list_takes(const TakeFilter& filter = {}) const;  // by id
  Result<std::vector<DanceRecord>> list_dances() const;                             // by title
  Result<std::vector<ClipRecord>> list_clips(const ClipFilter& filter = {}) const;  // by take, begin frame, id
  Result<TakeRecord> get_take(int64_t take_id) const;
  Result<DanceRecord> get_dance(int64_t dance_id) const;
  Result<ClipRecord> get_clip(int64_t clip_id) const;

  // Full-text search over dances and takes. The text is split at white space into words that must all occur
  // (a trailing '*' makes a word a prefix); FTS5 operators and quotes in it are taken as plain text, so no input
  // can produce a syntax error. Hits are ordered by rank, at most `limit` of them.
  Result<std::vector<SearchHit>> search(std::string_view text, int limit = 50) const;

  // The skeleton and motion as imported (metres), and how the unit was decided. A marker take has none: it is
  // refused (Conflict) with marker_take_refusal's line, so that every command that needs a motion says so.
  Result<ParsedMotion> load_motion(int64_t take_id) const;
  // The imported file's bytes, exactly (verified against their SHA-256 first).
  Result<std::string> original_bytes(int64_t take_id) const;
  // The companion files kept with the take (ImportOptions::companion_files), in the order given, verified.
  Result<std::vector<StoredFile>> companion_files(int64_t take_id) const;

  // Adds a clip to a take (0 <= begin < end <= the take's frame count). Returns its id.
  Result<int64_t> add_clip(int64_t take_id, const ClipSpec& clip);
  // Replaces, in one transaction, the take's clips made by `method` (not "manual") with `clips`, whose method
  // must all be `method`, and writes each clip's score when it has one (ClipSpec::score). Other methods' clips and
  // manual clips are kept. New clips get new ids: an id is never handed out twice.
  // Saved work is kept and reported: a hand-made score (any whose source does not start "segmented from") of a
  // removed clip moves to the new clip of the same frames, or stays with its clip, kept as a manual clip. Stored
  // compositions that name a removed clip are listed; a pinned one still replays exactly, an unpinned one (saved
  // before schema 4) would be orphaned, so the replacement fails naming it unless `orphan_unpinned`.
  // On any error, a score that does not validate included, nothing changes.
  Result<ClipReplacement> replace_clips_made_by(int64_t take_id, std::string_view method,
                                                const std::vector<ClipSpec>& clips, bool orphan_unpinned = false);
  Status remove_clip(int64_t clip_id);

  // Deletions, each one transaction (db/library_delete.cpp). A take or clip still referenced (a take's clips,
  // scores and compositions; a clip's score and the unpinned compositions naming it) is refused, naming what refers
  // to it, unless `cascade`: then those go with it and Deletion::removed lists them. A composition pinned to a clip
  // does not need the clip. Original files are deleted with their take, never changed.
  Result<Deletion> delete_take(int64_t take_id, bool cascade);
  Result<Deletion> delete_clip(int64_t clip_id, bool cascade);
  Result<Deletion> delete_score(int64_t score_id);
  Result<Deletion> delete_composition(int64_t composition_id);
  // A dance with no takes (a mistyped title left behind); one that has takes is Referenced.
  Result<Deletion> delete_dance(int64_t dance_id);

  // Changes a take's catalogue fields in one transaction (db/library_edit.cpp); its original files, skeleton and
  // motion stay as imported. Returns one line per change ("place: \"\" -> \"Leeds\""); fails, changing nothing,
  // on a bad value or an unknown tag to remove.
  Result<std::vector<std::string>> edit_take(int64_t take_id, const TakeEdit& edit);

  // The same for a dance's title, genre, choreographer, tradition, notes, tags and fields (db/library_edit.cpp);
  // a title another dance has is a Conflict.
  Result<std::vector<std::string>> edit_dance(int64_t dance_id, const DanceEdit& edit);
  // The same for a clip's label, notes and tags (db/library_edit.cpp).
  Result<std::vector<std::string>> edit_clip(int64_t clip_id, const ClipEdit& edit);

  // The Labanotation score of a take or clip: stored as native JSON and as symbol rows, replacing the owner's
  // previous score, in one transaction. The score must validate. Returns the score's id.
  Result<int64_t> save_score(const ScoreOwner& owner, const Score& score, std::string_view source);
  // Several owners' scores in one transaction, each as save_score writes it: all are saved or, on any error (a score
  // that does not validate, an owner that is not there), none. Returns their ids, in order.
  Result<std::vector<int64_t>> save_scores(const std::vector<OwnedScore>& scores);
  // The owner's score, or nullopt when it has none.
  Result<std::optional<Score>> load_score(const ScoreOwner& owner) const;
  // Every stored score with its owner, ordered by take, then the take's own score before its clips'.
  Result<std::vector<StoredScore>> list_scores() const;

  // A composition: a recipe (JSON) that reproduces a composed motion, under a unique name, with what each step
  // read pinned (`sources`, one per step, in order; db/library_compositions.cpp), in one transaction.
  Result<int64_t> save_composition(std::string_view name, std::string_view recipe_json,
                                   const std::vector<CompositionSource>& sources = {});
  // The composition's pinned sources in step order; empty for a composition saved before schema 4.
  Result<std::vector<CompositionSource>> composition_sources(int64_t composition_id) const;
  // The stored compositions that name the clip, or the take (directly or through one of its clips).
  Result<std::vector<CompositionUse>> find_compositions_using(const ScoreOwner& item) const;
  Result<CompositionRecord> get_composition(int64_t composition_id) const;
  Result<std::vector<CompositionRecord>> list_compositions() const;

  // Performances: takes recorded together, one dancer each, with each take's start (db/library_performances.cpp).
  // Each write is one transaction and changes nothing on error: an empty name or one that is a whole number
  // (Invalid), a name taken (Conflict), a take that does not exist (NotFound), a take listed twice (Invalid), a take
  // already in another performance (Conflict), an offset that is negative or not finite (Invalid).
  Result<int64_t> create_performance(const PerformanceSpec& spec);
  Result<std::vector<PerformanceRecord>> list_performances() const;  // by id
  Result<PerformanceRecord> get_performance(int64_t performance_id) const;
  Result<PerformanceRecord> find_performance(std::string_view name) const;  // by name, case-insensitively
  // The performance the take is in, if any.
  Result<std::optional<PerformanceRecord>> performance_of_take(int64_t take_id) const;
  // Returns one line per change ("name: \"a\" -> \"b\"", "added take 5 at 0.5 s"); removing a take that is not
  // a member, or setting the offset of one, is Invalid.
  Result<std::vector<std::string>> edit_performance(int64_t performance_id, const PerformanceEdit& edit);
  // Adds the take at the end of the performance named `name` (created when absent); nothing changes and false is
  // returned when it is a member already. What import does for a take it skips.
  Result<bool> join_performance(std::string_view name, const PerformanceMember& member);
  // The performance goes; its takes stay.
  Result<Deletion> delete_performance(int64_t performance_id);

  // Fixity (db/library_fixity.cpp): reads originals in full, hashes them again and records one FixityEvent per
  // file, each in its own short write transaction after the read (the read itself holds no write lock). A file
  // whose bytes differ, or cannot be read (a damaged page), is a failed event, never an error of the run; the run
  // fails only when the library cannot be read or written at all. Nothing is repaired.
  Result<VerifyReport> verify_originals(const VerifyOptions& options);
  Result<std::vector<FixityEvent>> fixity_events(int64_t take_id) const;  // oldest first
  Result<FixityStatus> fixity_status() const;
  // When every dance and take last changed or was deleted, by time (db/library_fields.cpp).
  Result<std::vector<RecordStamp>> record_stamps() const;

  // Body models (db/bodies.cpp). Names are unique, case-insensitively; the bytes are stored as given.
  Result<int64_t> add_body(const BodySpec& body);
  Result<std::vector<BodyRecord>> list_bodies() const;  // by name
  Result<BodyRecord> get_body(std::string_view name) const;
  // The GLB, verified against its recorded SHA-256 (damaged bytes are an error, never handed out).
  Result<std::string> body_glb(std::string_view name) const;

  // Verifies the whole file: SQLite's integrity and foreign-key checks, every text value UTF-8, every original's
  // SHA-256 and each take's dedup key, every skeleton and motion decoding with sizes matching its take, every clip
  // inside its take, the search index in step with the records, every score, every body's GLB against its SHA-256,
  // and every composition's pinned scores and references: a pinned source whose take is gone or whose frames no
  // longer hash to the pin (changed), an unpinned step naming a clip or take that is gone (dangling); and every
  // performance's members (a take or performance that is gone, an offset that is negative or not finite).
  // An empty list means the library is sound; an error means the check itself could not run.
  Result<std::vector<CheckProblem>> check() const;

  // Every table's rows as text, in a deterministic order (blobs longer than 32 bytes as size and SHA-256). Two
  // dumps are equal exactly when the stored content is.
  Result<std::string> dump() const;

 private:
  struct Impl;
  explicit Library(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The hash a composition pins for what a step read (CompositionSource::motion_sha256): the SHA-256 of the
// skeleton as the library encodes it (db/skeleton_json.h), a newline, and the frames' motion blob (db/motion_blob.h).
Result<std::string> motion_content_sha256(const Skeleton& skeleton, const Motion& motion);

// The one line that refuses a marker take where a skeleton motion is needed: "take 7 is a marker take (C3D, 55
// markers): solve it first: motionwave solve take 7".
std::string marker_take_refusal(int64_t take_id, std::string_view source_kind, int marker_count);

// The FTS5 query that search() runs for `text`: every word as a quoted string ("" for a quote inside),
// a trailing '*' kept outside the quotes as a prefix marker, control characters as separators. Empty when the
// text has no words.
std::string fts_query_from_text(std::string_view text);

}  // namespace mw

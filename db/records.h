// Catalogue records of the library file, as the Library API reads and writes them (docs/library-file.md).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "laban/score.h"
#include "motion/marker_capture.h"

namespace mw {

// A catalogue field beyond the fixed columns, on a dance or a take: one of the archive fields below, or a field
// the archive defines itself (a "local" field, e.g. a manifest column of its own). Names are lowercase ASCII
// letters, digits and '_', starting with a letter, at most 40 characters; values are non-empty UTF-8 text. A name
// may repeat (several relations); the order is kept.
struct RecordField {
  std::string name;
  std::string value;
  bool operator==(const RecordField&) const = default;
};

// The archive fields dance archives record (docs/archival.md maps each to Dublin Core). Any other name is local.
inline constexpr std::string_view kDanceArchiveFields[] = {
    "date",  // the dance's date: made or first performed ("", YYYY, YYYY-MM or YYYY-MM-DD)
    "music_title",   "music_composer", "music_recording",
    "production",     // the event or production the dance belongs to
    "rights_holder",  // who holds the rights (the licence says what may be done)
    "accession",      // the archive's accession number
    "provenance",     // free-form: where it came from, through whose hands
    "relation",       // another record: "take:12", "dance:3" or an address, optionally after a DCMI term
                      // ("isVersionOf dance:3")
};
inline constexpr std::string_view kTakeArchiveFields[] = {
    "roles",  // the dancers' roles, in the performers' order, separated by ';' ("Juliet; Romeo")
    "event",  // the event or production the session was part of
    "music_recording", "rights_holder", "accession", "provenance", "relation",
};

// Whether `name` is one of the archive fields of a dance (`of_dance`) or a take; any other name is local.
inline bool is_archive_field(bool of_dance, std::string_view name) {
  for (const std::string_view known : of_dance ? std::span<const std::string_view>(kDanceArchiveFields)
                                               : std::span<const std::string_view>(kTakeArchiveFields)) {
    if (known == name) return true;
  }
  return false;
}

// What an archivist says about a dance. A dance is identified by its title (case-insensitive for ASCII).
struct DanceInfo {
  std::string title;
  std::string genre;
  std::string choreographer;
  std::string tradition;  // tradition or school
  std::string notes;
  std::vector<std::string> tags;
  std::vector<RecordField> fields{};  // archive and local fields (RecordField)
};

struct DanceRecord {
  int64_t id = 0;
  DanceInfo info;
  int take_count = 0;
};

// The metadata given with a take at import. All text is UTF-8 and trimmed of surrounding white space.
// `dance.title` may be empty (a take of no particular dance); then the other dance fields must be empty too.
struct TakeMetadata {
  DanceInfo dance;
  std::vector<std::string> performers;  // in credit order; found or created by name
  std::string date;                     // "", "YYYY", "YYYY-MM" or "YYYY-MM-DD"
  std::string place;
  std::string capture_system;         // "Vicon MX, 12 cameras"
  std::string licence;                // licence and provenance, free text
  std::string notes;                  // about this session (the dance's notes are in `dance.notes`)
  std::vector<std::string> tags;      // the take's own tags (the dance's are in `dance.tags`)
  std::vector<RecordField> fields{};  // archive and local fields (RecordField)
  std::string source_path{};          // where the original came from at import: its path or address
};

// What a take holds: a skeleton and its motion (BVH, ASF/AMC, or solved from markers), or the labelled marker
// tracks of an optical capture (C3D, Qualisys TSV), which have no skeleton until they are solved.
enum class TakeKind { Skeleton, Marker };

struct TakeRecord {
  int64_t id = 0;
  TakeKind kind = TakeKind::Skeleton;
  std::optional<int64_t> dance_id;
  std::string dance_title;  // empty without a dance
  std::vector<std::string> performers;
  std::string date;
  std::string place;
  std::string capture_system;
  std::string licence;
  std::string notes;
  double frame_rate = 0.0;  // frames per second
  int frame_count = 0;
  int joint_count = 0;                       // 0 for a marker take
  int marker_count = 0;                      // a marker take's markers; 0 for a skeleton take
  std::string marker_source_kind;            // a marker take's kind of file ("C3D", "Qualisys TSV"); "" otherwise
  double height_m = 0.0;                     // standing height over the motion (estimate_standing_height); 0: markers
  std::string source_name;                   // the imported file's name
  std::string source_format;                 // "bvh", "asf", "c3d", "tsv"
  int64_t original_size = 0;                 // bytes
  std::string sha256;                        // of the original bytes, lowercase hex
  std::vector<std::string> companion_files;  // names of the other files kept with it (an AMC's ASF)
  std::vector<std::string> tags;             // the take's own tags (its dance's are in DanceRecord)
  double unit_scale = 1.0;                   // metres per unit of the source file
  std::string unit_source;                   // how the unit was decided ("inferred from height 1.71 m")
  std::string created_at;                    // UTC, "2025-01-31T12:00:00Z"
  int clip_count = 0;
  std::vector<RecordField> fields{};  // archive and local fields (RecordField)
  std::string source_path;            // where the original came from at import ("" before schema version 7)

  double duration_s() const { return frame_rate > 0 ? frame_count / frame_rate : 0.0; }
};

// Every set field must match (names compared case-insensitively for ASCII).
struct TakeFilter {
  std::optional<std::string> genre{};  // the dance's genre
  // One of the take's performers: the performer of this name (ASCII case-insensitively, as names compare) when
  // the library has one, else every performer whose name contains it (ASCII case-insensitively).
  std::optional<std::string> performer{};
  std::optional<std::string> dance{};  // the dance's title
};

// A file that the reader needed besides the imported one (the ASF skeleton of an AMC motion).
struct CompanionFile {
  std::string name;           // the file's name
  std::string_view bytes;     // its exact content; must stay alive during import_take
  std::string source_path{};  // where it came from ("" when not known)
};

struct StoredFile {
  std::string name;
  std::string bytes;
};

// A marker take to import (Library::import_marker_take): what kind of file it was read from and what gap filling
// did to its tracks.
struct MarkerImport {
  std::string source_kind;           // the format table's kind: "C3D", "Qualisys TSV"
  std::string gap_fill_json = "{}";  // a JSON object: the settings gap filling ran with and what it filled
};

// A marker take's tracks as stored (Library::load_markers).
struct StoredMarkers {
  MarkerCapture capture;    // names, descriptions, positions, samples (Filled ones as filled), residuals, events
  std::string source_kind;  // "C3D", "Qualisys TSV"
  std::string gap_fill_json;
};

// How one take was derived from another (Library::add_derived_take): a skeleton solved from a marker take.
inline constexpr std::string_view kMarkerSolveMethod = "marker-solve";
struct TakeDerivation {
  int64_t take_id = 0;          // the derived take
  int64_t source_take_id = 0;   // the take it was derived from
  std::string method;           // "marker-solve"
  std::string parameters_json;  // a JSON object: what it ran with
  std::string report_json;      // a JSON object: what it reported
  std::string created_at;       // UTC
};

struct ImportOptions {
  // Kept with the take, byte for byte, so that the archive holds everything the take was read from.
  std::vector<CompanionFile> companion_files;
  // Called between the stages of an import ("dance", "performers", "take", "original", "skeleton", "motion",
  // "index", "commit"); returning false cancels it and rolls everything back. For Ctrl-C handling and tests.
  std::function<bool(std::string_view stage)> keep_going;
  // The performance the take joins, by name (created when absent), in the import's transaction; empty for none.
  // A skipped import changes nothing: its caller may join the existing take with Library::join_performance.
  std::string performance;
  double performance_offset_s = 0.0;  // its start relative to the performance's start
};

enum class ImportOutcome { Imported, Skipped };

struct ImportResult {
  ImportOutcome outcome = ImportOutcome::Imported;
  int64_t take_id = 0;  // the new take, or the existing take with the same bytes when skipped
  std::string sha256;
  // Metadata that could not be applied, e.g. a genre that differs from the existing dance's.
  std::vector<std::string> warnings;
};

inline constexpr std::string_view kManualClipMethod = "manual";

// A clip to add: frames [begin_frame, end_frame) of its take.
struct ClipSpec {
  int begin_frame = 0;
  int end_frame = 0;
  std::string label{};
  std::string method = std::string(kManualClipMethod);  // "manual" or the segmenter's name
  std::string parameters_json = "{}";                   // the segmenter's parameters, a JSON object
  // The clip's score, written with the clip in the same transaction (Library::replace_clips_made_by), and where it
  // came from ("segmented from take 3"). The stored score's clip_id is the new clip's.
  std::optional<Score> score{};
  std::string score_source{};
};

struct ClipRecord {
  int64_t id = 0;
  int64_t take_id = 0;
  int begin_frame = 0;
  int end_frame = 0;
  std::string label;
  std::string method;
  std::string parameters_json;
  std::string notes;
  std::vector<std::string> tags;
  std::string created_at;
};

struct ClipFilter {
  std::optional<int64_t> take_id{};
  std::optional<std::string> method{};
  std::optional<std::string> label{};
};

struct SearchHit {
  enum class Kind { Dance, Take };
  Kind kind = Kind::Take;
  int64_t id = 0;           // dance id or take id
  std::string title;        // the dance's title (a take's dance; may be empty for a take)
  std::string source_name;  // takes only
  std::string snippet;      // matched text with the matches in [brackets]
  double rank = 0.0;        // FTS5 bm25: lower is a better match
};

// Whose score: a take's (the whole capture) or a clip's.
struct ScoreOwner {
  enum class Kind { Take, Clip };
  Kind kind = Kind::Take;
  int64_t id = 0;
};

struct StoredScore {
  int64_t id = 0;
  ScoreOwner owner;
  int64_t take_id = 0;  // the owner's take (a clip's take for a clip's score)
  std::string source;   // "generated", "imported: name.json", "segmented from take 3"
  Score score;
};

struct CompositionRecord {
  int64_t id = 0;
  std::string name;
  std::string recipe_json;
  std::string created_at;
};

// What one step of a stored composition read (the composition_source table): replaying it reads exactly this or
// refuses. A composition saved before schema version 4 has none (it is "unpinned": its references are resolved
// as the library is now).
struct CompositionSource {
  int position = 0;                  // the step's index in the recipe
  std::string ref;                   // the step's reference as written ("clip:7", "take:3:0-240")
  int64_t take_id = 0;               // the take it read
  std::optional<int64_t> clip_id{};  // the clip a clip:ID step named; it may since have been re-segmented
  int begin_frame = 0;               // the frames read, [begin, end) of the take
  int end_frame = 0;
  std::string motion_sha256;              // motion_content_sha256 of the skeleton and those frames
  std::optional<std::string> score_json;  // the score the step used, native JSON; nullopt when it had none
};

// A stored composition that names a clip or take: through its pin (which keeps it exact whatever happens to the
// clip) or, when unpinned, only through its recipe's reference (which a removed clip would orphan).
struct CompositionUse {
  int64_t composition_id = 0;
  std::string name;
  std::string ref;      // the step's reference
  bool pinned = false;  // has its sources pinned (schema 4 and later)
};

// A hand-made score of a clip that segmenting replaced: moved to the new clip of the same frames, or, when no new
// clip has them, kept with its clip (which becomes a manual clip, so that segmenting keeps it from then on).
struct ScoreMove {
  int64_t score_id = 0;  // the score's id after the move
  int64_t from_clip = 0;
  std::optional<int64_t> to_clip{};  // nullopt: kept on from_clip
  std::string source;
};

// What replace_clips_made_by did: the new clips' ids in order, how many clips it removed, the compositions that
// name a removed clip, and the hand-made scores of removed clips (moved or kept).
struct ClipReplacement {
  std::vector<int64_t> ids;
  int replaced = 0;
  std::vector<CompositionUse> compositions;
  std::vector<ScoreMove> scores;
};

// What a deletion removed (or, refused, would remove), one line per row: "clip 4 [0, 30) of take 1".
struct Deletion {
  std::vector<std::string> removed;
  std::vector<std::string> notes;  // what stays and why ("composition 2 (phrase) keeps its pin of clip 4")
};

// Changes to a take's catalogue fields; unset fields stay. Its files, skeleton and motion are never changed.
struct TakeEdit {
  std::optional<std::string> dance{};                    // the dance's title (found or created); "" for none
  std::optional<std::vector<std::string>> performers{};  // the whole list, in credit order
  std::optional<std::string> date{};
  std::optional<std::string> place{};
  std::optional<std::string> licence{};
  std::optional<std::string> notes{};
  std::vector<std::string> add_tags{};
  std::vector<std::string> remove_tags{};
  // Archive and local fields: each name given here has all its values replaced by the ones given (in order);
  // each name in `unset_fields` loses all its values.
  std::vector<RecordField> set_fields{};
  std::vector<std::string> unset_fields{};
};

// One fixity check of one original file (Library::verify_originals): its bytes read in full and hashed again.
struct FixityEvent {
  int64_t id = 0;
  int64_t take_id = 0;
  int position = 0;        // 0 for the imported file, 1, 2, ... for its companion files
  std::string name;        // the file's name
  std::string checked_at;  // UTC, "2026-12-25T10:00:00Z"
  std::string agent;       // who ran it: "cli:OSUSER" or "serve"
  bool passed = false;
  std::string expected_sha256;  // as recorded at import
  std::string found_sha256;     // of the bytes read now; "" when they could not be read
  std::string detail;           // why they could not be read, or the sizes when they differ; "" otherwise
};

struct VerifyOptions {
  std::vector<int64_t> take_ids{};  // empty: every take
  // Stop starting new files once this many seconds have passed (the file being read is finished); the
  // files are taken never-verified first, then oldest-verified first, so repeated runs cover the archive.
  std::optional<double> budget_s{};
  std::string agent = "cli";
  std::function<void(const FixityEvent&)> on_event{};  // after each file, for progress
};

struct VerifyReport {
  std::vector<FixityEvent> events;  // one per file read, in the order read
  int64_t not_reached = 0;          // files of the selection left for a later run by the budget
  int64_t bytes_read = 0;
};

// What check says about fixity: how many originals were never verified and the oldest last verification.
struct FixityStatus {
  int64_t files = 0;
  int64_t never_verified = 0;
  int64_t failing = 0;             // files whose last check failed
  std::string oldest_verified_at;  // the oldest of the files' last checks; "" when none has been checked
};

// When a dance or take record last changed, or was deleted (kept for harvesters: OAI-PMH's deleted records).
struct RecordStamp {
  enum class Kind { Dance, Take };
  Kind kind = Kind::Take;
  int64_t id = 0;
  std::string changed_at;  // UTC, "2026-12-25T10:00:00Z"
  bool deleted = false;
};

// Changes to a dance's catalogue fields; unset fields stay. A new title must not be another dance's.
struct DanceEdit {
  std::optional<std::string> title{};
  std::optional<std::string> genre{};
  std::optional<std::string> choreographer{};
  std::optional<std::string> tradition{};
  std::optional<std::string> notes{};
  std::vector<std::string> add_tags{};
  std::vector<std::string> remove_tags{};
  std::vector<RecordField> set_fields{};  // as TakeEdit's
  std::vector<std::string> unset_fields{};
};

// Changes to a clip's catalogue fields; unset fields stay. Its frames and method are never changed (segment and
// delete do that).
struct ClipEdit {
  std::optional<std::string> label{};
  std::optional<std::string> notes{};
  std::vector<std::string> add_tags{};
  std::vector<std::string> remove_tags{};
};

// A body model: a GLB whose skin carries the standard joint names (checked by body/ before it is stored).
struct BodySpec {
  std::string name;
  std::string glb;  // the file's bytes
  std::string licence;
  std::string credit;                    // the line to show wherever the body appears; empty when none is needed
  std::vector<std::string> joint_names;  // the skin's joints, in skin order
};

struct BodyRecord {
  int64_t id = 0;
  std::string name;
  std::string licence;
  std::string credit;
  std::vector<std::string> joint_names;
  int64_t size = 0;  // bytes of the GLB
  std::string sha256;
  bool shipped = false;  // added by init or the schema-3 migration from the shipped bodies
  std::string created_at;
};

// A score to save for its owner (Library::save_scores), with how it came ("imported: duet.lbn, staff 2").
struct OwnedScore {
  ScoreOwner owner;
  Score score;
  std::string source;
};

// A take of a performance (several takes recorded together, one dancer each) and when it starts, in seconds
// after the performance's start (>= 0). A take is in at most one performance.
struct PerformanceMember {
  int64_t take_id = 0;
  double offset_s = 0.0;
};

struct PerformanceSpec {
  std::string name;  // unique, case-insensitive for ASCII; not empty and not a whole number (that reads as an id)
  std::string notes;
  std::vector<PerformanceMember> members;  // in dancer order
};

struct PerformanceRecord {
  int64_t id = 0;
  std::string name;
  std::string notes;
  std::string created_at;
  std::vector<PerformanceMember> members;  // in dancer order
};

// Changes to a performance, applied in this order: removals, additions (at the end, in the order given), offsets,
// name, notes. Unset fields stay.
struct PerformanceEdit {
  std::optional<std::string> name{};
  std::optional<std::string> notes{};
  std::vector<PerformanceMember> add{};
  std::vector<int64_t> remove{};
  std::vector<PerformanceMember> offsets{};  // new offsets of members
};

struct CheckProblem {
  int64_t take_id = 0;  // 0 when the problem is not about one take
  std::string what;     // one line that begins by naming its subject: "take 3 (walk.bvh): ", "clip 7: ", "score 2: "
};

}  // namespace mw

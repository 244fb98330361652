#include "db/library.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <system_error>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/impl/migrations.h"
#include "db/impl/sqlite_util.h"
#include "db/motion_blob.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "laban/native_json.h"
#include "motion/text_scan.h"
#include "motion/units.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

using nlohmann::json;

// ---- read-only archives ------------------------------------------------------------------------------------

struct ReadOnlyAccess {
  bool file_read_only = false;    // the user cannot write the file
  bool folder_read_only = false;  // nor create the -wal and -shm beside it
  bool has_wal = false;           // a -wal is there (a library not closed cleanly, or open elsewhere)
};

ReadOnlyAccess read_only_access(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  ReadOnlyAccess access;
  access.file_read_only = ::access(path.c_str(), W_OK) != 0;
  access.folder_read_only = ::access(folder.c_str(), W_OK) != 0;
  std::error_code ec;
  access.has_wal = std::filesystem::exists(path.string() + "-wal", ec);
  return access;
}

// "file:/abs/path?immutable=1", percent-encoding what a URI path may not hold (docs: sqlite.org/uri.html).
std::string immutable_uri(const std::filesystem::path& path) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  std::string uri = "file:";
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (const unsigned char c : absolute) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c >= 0x7f) {
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 15];
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?immutable=1";
}

void bind_optional(Statement& statement, int index, const std::optional<std::string>& value) {
  if (value) {
    statement.bind(index, *value);
  } else {
    statement.bind_null(index);
  }
}

// ---- reading records ---------------------------------------------------------------------------------------

constexpr std::string_view kTakeColumns =
    "SELECT t.id, t.dance_id, ifnull(d.title, ''), t.date, t.place, t.capture_system, t.licence, t.notes, "
    "t.frame_rate, t.frame_count, t.joint_count, t.height_m, t.source_name, t.source_format, t.original_size, "
    "t.sha256, t.unit_scale, t.unit_source, t.created_at, (SELECT count(*) FROM clip c WHERE c.take_id = t.id), "
    "t.kind, ifnull(mt.marker_count, 0), ifnull(mt.source_kind, '') "
    "FROM take t LEFT JOIN dance d ON d.id = t.dance_id LEFT JOIN marker_track mt ON mt.take_id = t.id ";

Result<TakeRecord> take_from_row(sqlite3* db, const Statement& s) {
  TakeRecord take;
  take.id = s.int64(0);
  if (!s.is_null(1)) take.dance_id = s.int64(1);
  take.dance_title = s.text(2);
  take.date = s.text(3);
  take.place = s.text(4);
  take.capture_system = s.text(5);
  take.licence = s.text(6);
  take.notes = s.text(7);
  take.frame_rate = s.real(8);
  take.frame_count = static_cast<int>(s.int64(9));
  take.joint_count = static_cast<int>(s.int64(10));
  take.height_m = s.real(11);
  take.source_name = s.text(12);
  take.source_format = s.text(13);
  take.original_size = s.int64(14);
  take.sha256 = s.text(15);
  take.unit_scale = s.real(16);
  take.unit_source = s.text(17);
  take.created_at = s.text(18);
  take.clip_count = static_cast<int>(s.int64(19));
  take.kind = s.text(20) == "marker" ? TakeKind::Marker : TakeKind::Skeleton;
  take.marker_count = static_cast<int>(s.int64(21));
  take.marker_source_kind = s.text(22);
  auto performers = take_performers(db, take.id);
  if (!performers) return performers.error();
  take.performers = std::move(*performers);
  auto companions =
      string_column(db, "SELECT name FROM original WHERE take_id = ?1 AND position > 0 ORDER BY position", take.id);
  if (!companions) return companions.error();
  take.companion_files = std::move(*companions);
  auto tags = string_column(db, "SELECT tag FROM take_tag WHERE take_id = ?1 ORDER BY id", take.id);
  if (!tags) return tags.error();
  take.tags = std::move(*tags);
  MW_ASSIGN_OR_RETURN(take.fields, read_fields(db, "take", take.id));
  MW_ASSIGN_OR_RETURN(
      const std::vector<std::string> paths,
      string_column(db, "SELECT source_path FROM original WHERE take_id = ?1 AND position = 0", take.id));
  if (!paths.empty()) take.source_path = paths.front();
  return take;
}

constexpr std::string_view kDanceColumns =
    "SELECT d.id, d.title, d.genre, d.choreographer, d.tradition, d.notes, "
    "(SELECT count(*) FROM take t WHERE t.dance_id = d.id) FROM dance d ";

Result<DanceRecord> dance_from_row(sqlite3* db, const Statement& s) {
  DanceRecord dance;
  dance.id = s.int64(0);
  dance.info.title = s.text(1);
  dance.info.genre = s.text(2);
  dance.info.choreographer = s.text(3);
  dance.info.tradition = s.text(4);
  dance.info.notes = s.text(5);
  dance.take_count = static_cast<int>(s.int64(6));
  auto tags = dance_tags(db, dance.id);
  if (!tags) return tags.error();
  dance.info.tags = std::move(*tags);
  MW_ASSIGN_OR_RETURN(dance.info.fields, read_fields(db, "dance", dance.id));
  return dance;
}

constexpr std::string_view kClipColumns =
    "SELECT id, take_id, begin_frame, end_frame, label, method, parameters, created_at, notes FROM clip ";

Result<ClipRecord> clip_from_row(sqlite3* db, const Statement& s) {
  ClipRecord clip;
  clip.id = s.int64(0);
  clip.take_id = s.int64(1);
  clip.begin_frame = static_cast<int>(s.int64(2));
  clip.end_frame = static_cast<int>(s.int64(3));
  clip.label = s.text(4);
  clip.method = s.text(5);
  clip.parameters_json = s.text(6);
  clip.created_at = s.text(7);
  clip.notes = s.text(8);
  auto tags = string_column(db, "SELECT tag FROM clip_tag WHERE clip_id = ?1 ORDER BY id", clip.id);
  if (!tags) return tags.error();
  clip.tags = std::move(*tags);
  return clip;
}

// ---- opening ------------------------------------------------------------------------------------------------

// Whether the open file holds nothing: no schema, no version, no application id (what a failed create leaves).
bool holds_nothing(sqlite3* db) {
  for (const char* sql : {"PRAGMA application_id", "PRAGMA user_version", "SELECT count(*) FROM sqlite_schema"}) {
    auto value = query_int(db, sql);
    if (!value || *value != 0) return false;
  }
  return true;
}

// Removes the file and the -wal, -shm and -journal SQLite may have left beside it; false if any remains.
bool remove_library_files(const std::filesystem::path& path) {
  bool removed = true;
  for (const char* suffix : {"-wal", "-shm", "-journal", ""}) {
    std::error_code error;
    std::filesystem::remove(path.string() + suffix, error);
    if (error) removed = false;
  }
  return removed;
}

// Opens the connection: a missing file is created only by CreateIfMissing (`created` says it was). A read-only
// open of a file and folder the user may write is a read-write connection kept read-only by query_only, so that
// its close, as the last connection, checkpoints and removes the -wal and -shm (a SQLITE_OPEN_READONLY one cannot,
// and left them after every reading command).
// `immutable` says the file was opened with ?immutable=1.
Status open_connection(const std::filesystem::path& path, OpenMode mode, sqlite3*& db, bool& read_only, bool& immutable,
                       bool& created) {
  std::error_code error;
  const bool exists = std::filesystem::exists(path, error);
  // A symbolic link loop, a folder we may not enter: say so, rather than "no such file".
  if (error && error != std::errc::no_such_file_or_directory) return Error{"cannot reach it: " + error.message()};
  if (!exists && mode != OpenMode::CreateIfMissing) return Error{"no such library file"};
  if (exists && std::filesystem::is_directory(path, error)) return Error{"is a directory, not a library file"};
  if (!exists && !path.parent_path().empty() && !std::filesystem::is_directory(path.parent_path(), error)) {
    return Error{"cannot create the library: the directory " + path.parent_path().string() + " does not exist"};
  }
  const ReadOnlyAccess access = exists ? read_only_access(path) : ReadOnlyAccess{};
  // An archive on read-only media or a file the user cannot write is opened read-only: reading commands work
  // and every write is refused by require_writable with one line.
  const bool forced_read_only = access.file_read_only || access.folder_read_only;
  if (forced_read_only) read_only = true;
  int flags = SQLITE_OPEN_EXRESCODE;
  flags |= forced_read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (mode == OpenMode::CreateIfMissing && !read_only) flags |= SQLITE_OPEN_CREATE;
  std::string name = path.string();
  if (read_only && access.folder_read_only && !access.has_wal) {
    // WAL mode needs a -shm beside the file; in a folder nobody can write, a cleanly closed library (no -wal)
    // is opened immutable, which needs none.
    name = immutable_uri(path);
    flags |= SQLITE_OPEN_URI;
    immutable = true;
  }
  const int opened = sqlite3_open_v2(name.c_str(), &db, flags, nullptr);
  created = !exists && opened == SQLITE_OK;
  if (opened != SQLITE_OK) return impl::sqlite_error(db, "cannot open");
  sqlite3_busy_timeout(db, 5000);
  if (read_only && !forced_read_only) MW_TRY(exec(db, "PRAGMA query_only = ON"));
  return exec(db, "PRAGMA foreign_keys = ON");
}

// Opens the file, identifies it before changing anything in it, and (unless read-only) switches it to WAL and
// runs the migrations it lacks.
Status open_library_file(const std::filesystem::path& path, OpenMode mode, sqlite3*& db, bool& read_only,
                         bool& immutable, bool& created) {
  MW_TRY(open_connection(path, mode, db, read_only, immutable, created));
  auto application_id = query_int(db, "PRAGMA application_id");
  if (!application_id) return Error{"not a SQLite database (" + application_id.error().message + ")"};
  auto version = query_int(db, "PRAGMA user_version");
  if (!version) return version.error();
  auto objects = query_int(db, "SELECT count(*) FROM sqlite_schema");
  if (!objects) return objects.error();
  const bool empty = *application_id == 0 && *version == 0 && *objects == 0;
  if (!empty && *application_id != impl::kApplicationId) {
    return Error{"not a MotionWave library (another SQLite database)"};
  }
  if (empty && mode != OpenMode::CreateIfMissing) {
    return Error{"not a MotionWave library (an empty database); create it first"};
  }
  if (*version > kLibrarySchemaVersion) {
    return Error{"the library's schema version " + std::to_string(*version) +
                 " is newer than this MotionWave supports (" + std::to_string(kLibrarySchemaVersion) +
                 "); open it with a newer motionwave"};
  }
  if (read_only) {
    if (*version < kLibrarySchemaVersion) {
      return Error{"schema version " + std::to_string(*version) + " needs migrating to " +
                   std::to_string(kLibrarySchemaVersion) + "; open it once for writing"};
    }
    return {};
  }
  {
    auto journal = Statement::prepare(db, "PRAGMA journal_mode = WAL");
    if (!journal) return journal.error();
    auto row = journal->step();
    if (!row) return Error{"cannot switch to WAL: " + row.error().message};
    if (!*row || journal->text(0) != "wal") return Error{"cannot switch to WAL journal mode"};
  }  // the statement is finalised before the migrations begin their transactions
  return impl::run_migrations(db, impl::migrations());
}

}  // namespace

// ---- Library -----------------------------------------------------------------------------------------------

Library::Library(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Library::Library(Library&&) noexcept = default;

Library& Library::operator=(Library&&) noexcept = default;

Library::~Library() = default;

const std::filesystem::path& Library::path() const { return impl_->path; }
int Library::schema_version() const { return impl_->schema_version; }
bool Library::read_only() const { return impl_->read_only; }
bool Library::immutable() const { return impl_->immutable; }

Result<Library> Library::open(const std::filesystem::path& path, OpenMode mode) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->label = path.string();
  impl->read_only = mode == OpenMode::ReadOnly;
  Impl& state = *impl;
  auto opened = state.run([&]() -> Status {
    bool created = false;
    Status status = open_library_file(path, mode, state.db, state.read_only, state.immutable, created);
    if (status || !created) return status;
    // Nothing half made is left of a file this open created: it is removed when it holds nothing (a fresh file's
    // migrations are one transaction, so a failure leaves it empty; another process may have filled it meanwhile).
    const bool empty = holds_nothing(state.db);
    sqlite3_close_v2(state.db);
    state.db = nullptr;
    std::string kept = "; the empty file is left";
    if (empty && remove_library_files(path)) kept = "; nothing was kept";
    const bool full = status.error().kind == ErrorKind::NoSpace;
    return Error{
        "cannot create the library: " + status.error().message + kept + (full ? "; free some space and try again" : ""),
        status.error().kind};
  });
  if (!opened) return opened.error();
  impl->schema_version = kLibrarySchemaVersion;
  return Library(std::move(impl));
}

Result<int64_t> Library::generation() const {
  return impl_->run([&] { return query_int(impl_->db, "SELECT value FROM meta WHERE key = 'generation'"); });
}

Status Library::read_transaction(const std::function<Status()>& body) const {
  auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Read);
  if (!transaction) return Error{impl_->label + ": " + transaction.error().message};
  // The methods `body` calls name the file in their own errors; a caller's own error is passed on as it is.
  MW_TRY(body());
  if (auto committed = transaction->commit(); !committed) return Error{impl_->label + ": " + committed.error().message};
  return {};
}

Status Library::write_transaction(const std::function<Status()>& body) {
  if (auto writable = impl_->require_writable(); !writable) return writable;
  auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Write);
  if (!transaction) return Error{impl_->label + ": " + transaction.error().message};
  MW_TRY(body());  // on an error the transaction rolls back everything `body` wrote
  if (auto committed = transaction->commit(); !committed) return Error{impl_->label + ": " + committed.error().message};
  return {};
}

Result<std::vector<TakeRecord>> Library::list_takes(const TakeFilter& filter) const {
  return impl_->run([&]() -> Result<std::vector<TakeRecord>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    auto statement =
        Statement::prepare(db, std::string(kTakeColumns) +
                                   "WHERE (?1 IS NULL OR d.genre = ?1 COLLATE NOCASE) "
                                   // The performer named exactly, if there is one; else every performer whose
                                   // name holds the text, for a name remembered in part ("subject 86").
                                   "AND (?2 IS NULL OR EXISTS (SELECT 1 FROM take_performer tp JOIN performer p "
                                   "ON p.id = tp.performer_id WHERE tp.take_id = t.id AND CASE WHEN EXISTS "
                                   "(SELECT 1 FROM performer WHERE name = ?2) THEN p.name = ?2 "
                                   "ELSE instr(lower(p.name), lower(?2)) > 0 END)) "
                                   "AND (?3 IS NULL OR d.title = ?3) ORDER BY t.id");
    if (!statement) return statement.error();
    bind_optional(*statement, 1, filter.genre);
    bind_optional(*statement, 2, filter.performer);
    bind_optional(*statement, 3, filter.dance);
    return collect<TakeRecord>(*statement, [&](const Statement& s) { return take_from_row(db, s); });
  });
}

Result<std::vector<DanceRecord>> Library::list_dances() const {
  return impl_->run([&]() -> Result<std::vector<DanceRecord>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    auto statement = Statement::prepare(db, std::string(kDanceColumns) + "ORDER BY d.title, d.id");
    if (!statement) return statement.error();
    return collect<DanceRecord>(*statement, [&](const Statement& s) { return dance_from_row(db, s); });
  });
}

Result<std::vector<ClipRecord>> Library::list_clips(const ClipFilter& filter) const {
  return impl_->run([&]() -> Result<std::vector<ClipRecord>> {
    auto statement = Statement::prepare(impl_->db, std::string(kClipColumns) +
                                                       "WHERE (?1 IS NULL OR take_id = ?1) "
                                                       "AND (?2 IS NULL OR method = ?2) "
                                                       "AND (?3 IS NULL OR label = ?3) "
                                                       "ORDER BY take_id, begin_frame, id");
    if (!statement) return statement.error();
    if (filter.take_id) {
      statement->bind(1, *filter.take_id);
    } else {
      statement->bind_null(1);
    }
    bind_optional(*statement, 2, filter.method);
    bind_optional(*statement, 3, filter.label);
    return collect<ClipRecord>(*statement, [&](const Statement& s) { return clip_from_row(impl_->db, s); });
  });
}

Result<TakeRecord> impl::get_take_record(sqlite3* db, int64_t take_id) {
  return get_row<TakeRecord>(db, std::string(kTakeColumns) + "WHERE t.id = ?1", take_id, no_take_with_id(take_id),
                             [&](const Statement& row) { return take_from_row(db, row); });
}

Result<TakeRecord> Library::get_take(int64_t take_id) const {
  return impl_->run([&]() -> Result<TakeRecord> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    return get_take_record(db, take_id);
  });
}

Result<DanceRecord> impl::get_dance_record(sqlite3* db, int64_t dance_id) {
  return get_row<DanceRecord>(db, std::string(kDanceColumns) + "WHERE d.id = ?1", dance_id,
                              "no dance with id " + std::to_string(dance_id),
                              [&](const Statement& row) { return dance_from_row(db, row); });
}

Result<DanceRecord> Library::get_dance(int64_t dance_id) const {
  return impl_->run([&]() -> Result<DanceRecord> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    return get_dance_record(db, dance_id);
  });
}

Result<ClipRecord> Library::get_clip(int64_t clip_id) const {
  return impl_->run([&]() -> Result<ClipRecord> {
    return get_row<ClipRecord>(impl_->db, std::string(kClipColumns) + "WHERE id = ?1", clip_id,
                               "no clip with id " + std::to_string(clip_id),
                               [&](const Statement& row) { return clip_from_row(impl_->db, row); });
  });
}

Result<ParsedMotion> Library::load_motion(int64_t take_id) const {
  return impl_->run([&]() -> Result<ParsedMotion> {
    const std::string where = "take " + std::to_string(take_id) + ": ";
    const auto decode = [&](const Statement& row) -> Result<ParsedMotion> {
      if (row.text(6) == "marker") {
        return Error{marker_take_refusal(take_id, row.text(7), static_cast<int>(row.int64(8))), ErrorKind::Conflict};
      }
      if (row.is_null(4) || row.is_null(5)) return Error{where + "the skeleton or motion is missing"};
      ParsedMotion parsed;
      parsed.unit_source = row.text(3);
      auto skeleton = decode_skeleton(row.text(4));
      if (!skeleton) return Error{where + skeleton.error().message};
      auto motion = decode_motion(row.blob(5));
      if (!motion) return Error{where + motion.error().message};
      if (motion->frame_count != row.int64(0) || motion->joint_count != row.int64(1) ||
          skeleton->joint_count() != motion->joint_count || motion->frame_rate != row.real(2)) {
        return Error{where + "the motion's " + std::to_string(motion->frame_count) + " frames x " +
                     std::to_string(motion->joint_count) + " joints do not match the record"};
      }
      parsed.skeleton = std::move(*skeleton);
      parsed.motion = std::move(*motion);
      return parsed;
    };
    return get_row<ParsedMotion>(
        impl_->db,
        "SELECT t.frame_count, t.joint_count, t.frame_rate, t.unit_source, s.json, m.data, t.kind, "
        "ifnull(mt.source_kind, ''), ifnull(mt.marker_count, 0) FROM take t LEFT JOIN skeleton s ON s.take_id = t.id "
        "LEFT JOIN motion m ON m.take_id = t.id LEFT JOIN marker_track mt ON mt.take_id = t.id WHERE t.id = ?1",
        take_id, no_take_with_id(take_id), decode);
  });
}

Result<std::string> Library::original_bytes(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::string> {
    const std::string where = "take " + std::to_string(take_id) + ": ";
    const auto verified = [&](const Statement& row) -> Result<std::string> {
      if (row.is_null(1)) return Error{where + "the original bytes are missing"};
      std::string bytes(row.blob(1));
      // Never hand out damaged bytes as the original.
      MW_ASSIGN_OR_RETURN(const std::string hash, sha256_hex(bytes));
      if (hash != row.text(0)) return Error{where + "the original bytes do not match their SHA-256; run check"};
      return bytes;
    };
    return get_row<std::string>(
        impl_->db,
        "SELECT t.sha256, o.bytes FROM take t LEFT JOIN original o ON o.take_id = t.id AND o.position = 0 "
        "WHERE t.id = ?1",
        take_id, no_take_with_id(take_id), verified);
  });
}

Result<std::vector<StoredFile>> Library::companion_files(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::vector<StoredFile>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    if (auto frames = take_frame_count(db, take_id); !frames) return frames.error();  // the take exists
    auto statement = Statement::prepare(
        db, "SELECT name, sha256, bytes FROM original WHERE take_id = ?1 AND position > 0 ORDER BY position");
    if (!statement) return statement.error();
    statement->bind(1, take_id);
    return collect<StoredFile>(*statement, [&](const Statement& s) -> Result<StoredFile> {
      StoredFile file{s.text(0), std::string(s.blob(2))};
      auto hash = sha256_hex(file.bytes);
      if (!hash) return hash.error();
      if (*hash != s.text(1)) {
        return Error{"take " + std::to_string(take_id) + ": companion file " + file.name +
                     " does not match its SHA-256; run check"};
      }
      return file;
    });
  });
}

}  // namespace mw

// Internal to db/ (and its tests): the schema migrations of the library file.
//
// A migration takes a file from version N-1 to N. Opening a file of version V < latest runs migrations V+1 ...
// latest, each in its own write transaction that also sets PRAGMA user_version, so a failure leaves the file at
// the last version that completed. A fresh file (version 0) gets all of them in one transaction: a failure leaves
// it empty, never half made. Version 1 creates the schema on an empty file. To change the schema, append
// a migration (never edit a released one) and keep a fixture of the old version in tests/db/fixtures/.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

struct sqlite3;

namespace mw::impl {

// 'MWLB' in the file header's application_id, so that other SQLite files are told apart from libraries.
inline constexpr int kApplicationId = 0x4D574C42;

struct Migration {
  int version;  // the version the file has after it
  std::string_view summary;
  Status (*apply)(sqlite3* db);  // runs inside the migration's transaction
};

// The migrations of this build, versions 1, 2, ... in order.
std::span<const Migration> migrations();

// How the error of run_migrations begins when SQLite ran out of room (SQLITE_FULL: a full disk).
inline constexpr std::string_view kDiskFullPrefix = "the disk is full: ";

// Brings the file from its user_version up to the last of `list` (versions 1..n in order), one transaction per
// migration (all in one for a fresh file, version 0). Fails, changing nothing, when the file's version is newer
// than the last of `list`. A failure of an existing file's migration says the version the file stays at (and,
// the disk being full, to free some space and open it again).
Status run_migrations(sqlite3* db, std::span<const Migration> list);

// run_migrations without turning foreign keys off (they must already be: a rebuilt table's drop would cascade).
Status run_migrations_in_order(sqlite3* db, std::span<const Migration> list);

// A take's dedup key from the SHA-256 of every file it was read from, in position order (the imported file
// first): that hash itself for a single file, else the SHA-256 of the hashes, one per line.
Result<std::string> take_files_key(const std::vector<std::string>& file_sha256s);

}  // namespace mw::impl

#include "db/impl/migrations.h"

#include <cassert>
#include <string>

#include "db/impl/bodies_seed.h"
#include "db/impl/sqlite_util.h"

#ifndef MW_VERSION
#define MW_VERSION "unknown"
#endif

namespace mw::impl {
namespace {

// Version 1. STRICT tables so that a wrong type is an error, not a silently converted value. Text defaults to ''
// rather than NULL so that "unknown" has one spelling.
constexpr std::string_view kSchemaV1 = R"sql(
CREATE TABLE meta (
  key TEXT PRIMARY KEY NOT NULL,
  value ANY
) STRICT;

CREATE TABLE dance (
  id INTEGER PRIMARY KEY,
  title TEXT NOT NULL COLLATE NOCASE UNIQUE CHECK (title <> ''),
  genre TEXT NOT NULL DEFAULT '',
  choreographer TEXT NOT NULL DEFAULT '',
  tradition TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT ''
) STRICT;

CREATE TABLE dance_tag (
  id INTEGER PRIMARY KEY,
  dance_id INTEGER NOT NULL REFERENCES dance(id) ON DELETE CASCADE,
  tag TEXT NOT NULL COLLATE NOCASE CHECK (tag <> ''),
  UNIQUE (dance_id, tag)
) STRICT;

CREATE TABLE performer (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL COLLATE NOCASE UNIQUE CHECK (name <> '')
) STRICT;

CREATE TABLE take (
  id INTEGER PRIMARY KEY,
  dance_id INTEGER REFERENCES dance(id),
  date TEXT NOT NULL DEFAULT '',
  place TEXT NOT NULL DEFAULT '',
  capture_system TEXT NOT NULL DEFAULT '',
  licence TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT '',
  frame_rate REAL NOT NULL CHECK (frame_rate > 0),
  frame_count INTEGER NOT NULL CHECK (frame_count > 0),
  joint_count INTEGER NOT NULL CHECK (joint_count > 0),
  height_m REAL NOT NULL,
  source_name TEXT NOT NULL CHECK (source_name <> ''),
  source_format TEXT NOT NULL,
  original_size INTEGER NOT NULL CHECK (original_size >= 0),
  sha256 TEXT NOT NULL UNIQUE CHECK (length(sha256) = 64 AND sha256 NOT GLOB '*[^0-9a-f]*'),
  unit_scale REAL NOT NULL CHECK (unit_scale > 0),
  unit_source TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
CREATE INDEX take_by_dance ON take(dance_id);

CREATE TABLE take_performer (
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  performer_id INTEGER NOT NULL REFERENCES performer(id),
  position INTEGER NOT NULL,
  PRIMARY KEY (take_id, performer_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX take_performer_by_performer ON take_performer(performer_id);

-- The files a take was read from, byte for byte: position 0 is the imported file itself (its name and SHA-256
-- repeat take.source_name and take.sha256), positions 1, 2, ... the companion files its reader needed (the ASF
-- of an AMC motion).
CREATE TABLE original (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  name TEXT NOT NULL CHECK (name <> ''),
  size INTEGER NOT NULL CHECK (size >= 0),
  sha256 TEXT NOT NULL CHECK (length(sha256) = 64 AND sha256 NOT GLOB '*[^0-9a-f]*'),
  bytes BLOB NOT NULL,
  UNIQUE (take_id, position)
) STRICT;

CREATE TABLE skeleton (
  take_id INTEGER PRIMARY KEY REFERENCES take(id) ON DELETE CASCADE,
  encoding_version INTEGER NOT NULL,
  joint_count INTEGER NOT NULL,
  json TEXT NOT NULL
) STRICT;

CREATE TABLE motion (
  take_id INTEGER PRIMARY KEY REFERENCES take(id) ON DELETE CASCADE,
  format_version INTEGER NOT NULL,
  frame_count INTEGER NOT NULL,
  joint_count INTEGER NOT NULL,
  data BLOB NOT NULL
) STRICT;

CREATE TABLE clip (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  begin_frame INTEGER NOT NULL CHECK (begin_frame >= 0),
  end_frame INTEGER NOT NULL CHECK (end_frame > begin_frame),
  label TEXT NOT NULL DEFAULT '',
  method TEXT NOT NULL CHECK (method <> ''),
  parameters TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(parameters) AND json_type(parameters) = 'object'),
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
CREATE INDEX clip_by_take ON clip(take_id, method);

-- A clip lies inside its take; the C++ side checks first, this keeps raw SQL honest too.
CREATE TRIGGER clip_inside_take_insert BEFORE INSERT ON clip
WHEN NEW.end_frame > (SELECT frame_count FROM take WHERE id = NEW.take_id)
BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;
CREATE TRIGGER clip_inside_take_update BEFORE UPDATE OF take_id, begin_frame, end_frame ON clip
WHEN NEW.end_frame > (SELECT frame_count FROM take WHERE id = NEW.take_id)
BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;

-- Search text, rewritten by the C++ side in the same transaction as every change to the rows it comes from.
-- rowid = dance.id and take.id. A take's row repeats its dance's text so that one query can match words from
-- both (a dance title and a performer).
CREATE VIRTUAL TABLE dance_fts USING fts5(
  title, genre, choreographer, tradition, notes, tags,
  tokenize = 'unicode61 remove_diacritics 2');
CREATE VIRTUAL TABLE take_fts USING fts5(
  dance_title, genre, choreographer, tradition, dance_notes, tags,
  performers, place, capture_system, source_name, licence, notes,
  tokenize = 'unicode61 remove_diacritics 2');
)sql";

Status migrate_to_v1(sqlite3* db) {
  if (auto status = exec(db, kSchemaV1); !status) return status;
  auto insert = Statement::prepare(db,
                                   "INSERT INTO meta (key, value) VALUES ('generation', 0), ('created_by', ?1), "
                                   "('created_at', strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))");
  if (!insert) return insert.error();
  insert->bind(1, "MotionWave " MW_VERSION);
  if (auto status = insert->run(); !status) return status;
  return exec(db, "PRAGMA application_id = " + std::to_string(kApplicationId));
}

// Version 2: Labanotation scores of takes and clips (the native JSON document, and its symbols as rows that
// queries can filter by column, direction, level and time), and compositions (the recipe that reproduces one).
constexpr std::string_view kSchemaV2 = R"sql(
CREATE TABLE score (
  id INTEGER PRIMARY KEY,
  take_id INTEGER REFERENCES take(id) ON DELETE CASCADE,
  clip_id INTEGER REFERENCES clip(id) ON DELETE CASCADE,
  source TEXT NOT NULL DEFAULT '',
  document TEXT NOT NULL,
  symbol_count INTEGER NOT NULL CHECK (symbol_count >= 0),
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  CHECK ((take_id IS NULL) <> (clip_id IS NULL))
) STRICT;
CREATE UNIQUE INDEX score_of_take ON score(take_id) WHERE take_id IS NOT NULL;
CREATE UNIQUE INDEX score_of_clip ON score(clip_id) WHERE clip_id IS NOT NULL;

CREATE TABLE score_symbol (
  id INTEGER PRIMARY KEY,
  score_id INTEGER NOT NULL REFERENCES score(id) ON DELETE CASCADE,
  part TEXT NOT NULL,
  direction TEXT NOT NULL,
  level TEXT NOT NULL,
  start_s REAL NOT NULL CHECK (start_s >= 0),
  end_s REAL NOT NULL CHECK (end_s > start_s)
) STRICT;
CREATE INDEX score_symbol_by_sign ON score_symbol(part, direction, level, start_s);
CREATE INDEX score_symbol_by_score ON score_symbol(score_id);

CREATE TABLE composition (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL COLLATE NOCASE UNIQUE CHECK (name <> ''),
  recipe TEXT NOT NULL CHECK (json_valid(recipe)),
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
)sql";

Status migrate_to_v2(sqlite3* db) { return exec(db, kSchemaV2); }

// Version 3: body models (GLB bytes with their licence, credit line and skin joint names), starting with the
// shipped ones.
constexpr std::string_view kSchemaV3 = R"sql(
CREATE TABLE body (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL COLLATE NOCASE UNIQUE CHECK (name <> ''),
  licence TEXT NOT NULL CHECK (licence <> ''),
  credit TEXT NOT NULL DEFAULT '',
  joint_names TEXT NOT NULL CHECK (json_valid(joint_names) AND json_type(joint_names) = 'array'),
  size INTEGER NOT NULL CHECK (size > 0),
  sha256 TEXT NOT NULL CHECK (length(sha256) = 64 AND sha256 NOT GLOB '*[^0-9a-f]*'),
  glb BLOB NOT NULL,
  shipped INTEGER NOT NULL DEFAULT 0 CHECK (shipped IN (0, 1)),
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
)sql";

Status migrate_to_v3(sqlite3* db) {
  if (auto status = exec(db, kSchemaV3); !status) return status;
  return insert_shipped_bodies(db);
}

constexpr Migration kMigrations[] = {
    {1, "catalogue, originals, skeletons, motions, clips, search index", &migrate_to_v1},
    {2, "Labanotation scores and their symbols; compositions", &migrate_to_v2},
    {3, "body models, with the shipped ones", &migrate_to_v3},
};

}  // namespace

std::span<const Migration> migrations() { return kMigrations; }

Status run_migrations(sqlite3* db, std::span<const Migration> list) {
  const int latest = list.empty() ? 0 : list.back().version;
  for (size_t i = 0; i < list.size(); ++i) {
    assert(list[i].version == static_cast<int>(i) + 1);
    const Migration& migration = list[i];
    // Read the version inside the write transaction: another process may have migrated meanwhile.
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto version = query_int(db, "PRAGMA user_version");
    if (!version) return version.error();
    if (*version > latest) {
      return Error{"the library's schema version " + std::to_string(*version) +
                   " is newer than this MotionWave supports (" + std::to_string(latest) +
                   "); open it with a newer motionwave"};
    }
    if (*version >= migration.version) continue;  // the transaction rolls back: it changed nothing
    if (*version != migration.version - 1) {
      return Error{"schema version " + std::to_string(*version) + " has no migration path"};
    }
    if (auto status = migration.apply(db); !status) {
      return Error{"migrating to schema version " + std::to_string(migration.version) + " (" +
                   std::string(migration.summary) + "): " + status.error().message};
    }
    if (auto status = exec(db, "PRAGMA user_version = " + std::to_string(migration.version)); !status) {
      return status;
    }
    if (auto status = transaction->commit(); !status) return status;
  }
  return {};
}

}  // namespace mw::impl

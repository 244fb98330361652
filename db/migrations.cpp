#include "db/impl/migrations.h"

#include <cassert>
#include <string>
#include <vector>

#include "db/impl/bodies_seed.h"
#include "db/impl/library_internal.h"
#include "db/impl/sqlite_util.h"
#include "db/sha256.h"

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

// Version 4: saved work never silently changes.
// - take, clip and composition ids are never reused (AUTOINCREMENT): a clip:ID or take:ID written down stays the
//   one it named or names nothing. The tables are rebuilt (created anew, rows copied with their ids, the old ones
//   dropped, the new ones renamed) with foreign keys off, as SQLite's ALTER TABLE procedure prescribes. The clip
//   counter starts above every clip id a stored recipe names, so an id freed before this version is not handed out.
// - a take's dedup key, files_sha256, covers every file it was read from (an AMC with another ASF is another
//   take); take.sha256 (the imported file's own hash) is no longer unique.
// - tags and notes on takes and clips, as dances have them.
// - composition_source: what each step of a stored composition read (its take, frames, the hash of the skeleton
//   and motion it read, the score it used), so that replaying writes the same bytes or refuses by name.
constexpr std::string_view kSchemaV4 = R"sql(
DROP TRIGGER clip_inside_take_insert;
DROP TRIGGER clip_inside_take_update;

CREATE TABLE take_v4 (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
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
  sha256 TEXT NOT NULL CHECK (length(sha256) = 64 AND sha256 NOT GLOB '*[^0-9a-f]*'),
  files_sha256 TEXT NOT NULL UNIQUE CHECK (length(files_sha256) = 64 AND files_sha256 NOT GLOB '*[^0-9a-f]*'),
  unit_scale REAL NOT NULL CHECK (unit_scale > 0),
  unit_source TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
INSERT INTO take_v4 (id, dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count,
  joint_count, height_m, source_name, source_format, original_size, sha256, files_sha256, unit_scale,
  unit_source, created_at)
SELECT id, dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count, joint_count, height_m,
  source_name, source_format, original_size, sha256, sha256, unit_scale, unit_source, created_at FROM take;
DROP TABLE take;
ALTER TABLE take_v4 RENAME TO take;
CREATE INDEX take_by_dance ON take(dance_id);
CREATE INDEX take_by_sha256 ON take(sha256);

CREATE TABLE clip_v4 (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  begin_frame INTEGER NOT NULL CHECK (begin_frame >= 0),
  end_frame INTEGER NOT NULL CHECK (end_frame > begin_frame),
  label TEXT NOT NULL DEFAULT '',
  method TEXT NOT NULL CHECK (method <> ''),
  parameters TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(parameters) AND json_type(parameters) = 'object'),
  notes TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
INSERT INTO clip_v4 (id, take_id, begin_frame, end_frame, label, method, parameters, created_at)
SELECT id, take_id, begin_frame, end_frame, label, method, parameters, created_at FROM clip;
DROP TABLE clip;
ALTER TABLE clip_v4 RENAME TO clip;
CREATE INDEX clip_by_take ON clip(take_id, method);
CREATE TRIGGER clip_inside_take_insert BEFORE INSERT ON clip
WHEN NEW.end_frame > (SELECT frame_count FROM take WHERE id = NEW.take_id)
BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;
CREATE TRIGGER clip_inside_take_update BEFORE UPDATE OF take_id, begin_frame, end_frame ON clip
WHEN NEW.end_frame > (SELECT frame_count FROM take WHERE id = NEW.take_id)
BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;

CREATE TABLE composition_v4 (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL COLLATE NOCASE UNIQUE CHECK (name <> ''),
  recipe TEXT NOT NULL CHECK (json_valid(recipe)),
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;
INSERT INTO composition_v4 (id, name, recipe, created_at) SELECT id, name, recipe, created_at FROM composition;
DROP TABLE composition;
ALTER TABLE composition_v4 RENAME TO composition;

-- The highest clip id any stored recipe names: a clip deleted before this version keeps its id retired.
INSERT INTO sqlite_sequence (name, seq) SELECT 'clip', 0 WHERE NOT EXISTS
  (SELECT 1 FROM sqlite_sequence WHERE name = 'clip');
UPDATE sqlite_sequence SET seq = max(seq, ifnull((SELECT max(CAST(substr(json_extract(j.value, '$.ref'), 6) AS INTEGER))
  FROM composition c, json_each(c.recipe, '$.clips') j
  WHERE json_valid(c.recipe) AND json_extract(j.value, '$.ref') LIKE 'clip:%'), 0)) WHERE name = 'clip';

CREATE TABLE take_tag (
  id INTEGER PRIMARY KEY,
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  tag TEXT NOT NULL COLLATE NOCASE CHECK (tag <> ''),
  UNIQUE (take_id, tag)
) STRICT;

CREATE TABLE clip_tag (
  id INTEGER PRIMARY KEY,
  clip_id INTEGER NOT NULL REFERENCES clip(id) ON DELETE CASCADE,
  tag TEXT NOT NULL COLLATE NOCASE CHECK (tag <> ''),
  UNIQUE (clip_id, tag)
) STRICT;

-- One row per step of a stored composition: what it read. take_id has no cascade: a take a composition used is
-- not deleted under it. clip_id (the clip a clip:ID step named) is no foreign key: the clip may be re-segmented
-- away while the pin, and so the composition, stays exact.
CREATE TABLE composition_source (
  composition_id INTEGER NOT NULL REFERENCES composition(id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  ref TEXT NOT NULL CHECK (ref <> ''),
  take_id INTEGER NOT NULL REFERENCES take(id),
  clip_id INTEGER,
  begin_frame INTEGER NOT NULL CHECK (begin_frame >= 0),
  end_frame INTEGER NOT NULL CHECK (end_frame > begin_frame),
  motion_sha256 TEXT NOT NULL CHECK (length(motion_sha256) = 64 AND motion_sha256 NOT GLOB '*[^0-9a-f]*'),
  score TEXT CHECK (score IS NULL OR json_valid(score)),
  PRIMARY KEY (composition_id, position)
) STRICT, WITHOUT ROWID;
CREATE INDEX composition_source_by_take ON composition_source(take_id);
CREATE INDEX composition_source_by_clip ON composition_source(clip_id);
)sql";

// The dedup key of the takes read from more than one file, which the SQL above set to the first file's hash.
Status key_takes_by_all_their_files(sqlite3* db) {
  auto takes = Statement::prepare(db, "SELECT DISTINCT take_id FROM original WHERE position > 0 ORDER BY take_id");
  if (!takes) return takes.error();
  std::vector<int64_t> ids;
  for (;;) {
    auto row = takes->step();
    if (!row) return row.error();
    if (!*row) break;
    ids.push_back(takes->int64(0));
  }
  auto files = Statement::prepare(db, "SELECT sha256 FROM original WHERE take_id = ?1 ORDER BY position");
  auto update = Statement::prepare(db, "UPDATE take SET files_sha256 = ?1 WHERE id = ?2");
  if (!files) return files.error();
  if (!update) return update.error();
  for (const int64_t id : ids) {
    files->reset();
    files->bind(1, id);
    std::vector<std::string> hashes;
    for (;;) {
      auto row = files->step();
      if (!row) return row.error();
      if (!*row) break;
      hashes.push_back(files->text(0));
    }
    MW_ASSIGN_OR_RETURN(const std::string key, take_files_key(hashes));
    update->reset();
    update->bind(1, key).bind(2, id);
    MW_TRY(update->run());
  }
  return {};
}

Status migrate_to_v4(sqlite3* db) {
  // Dropping a table with foreign keys on would delete its children (ON DELETE CASCADE): run_migrations turns
  // them off; refuse rather than lose rows if they are on.
  MW_ASSIGN_OR_RETURN(const int64_t foreign_keys, query_int(db, "PRAGMA foreign_keys"));
  if (foreign_keys != 0) return Error{"rebuilding tables needs foreign keys off"};
  MW_TRY(exec(db, kSchemaV4));
  MW_TRY(key_takes_by_all_their_files(db));
  for (const char* table : {"take", "clip", "composition", "take_performer", "original", "skeleton", "motion", "score",
                            "clip_tag", "take_tag", "composition_source"}) {
    MW_ASSIGN_OR_RETURN(const int64_t broken,
                        query_int(db, std::string("SELECT count(*) FROM pragma_foreign_key_check('") + table + "')"));
    if (broken != 0) {
      return Error{std::to_string(broken) + " rows of " + table + " refer to missing rows after rebuilding"};
    }
  }
  return {};
}

// Version 5: a take's own tags are searchable. take_fts gains a last column, take_tags (FTS5 tables cannot gain
// columns, so it is made anew and every take's row written again, from the rows it indexes).
constexpr std::string_view kSchemaV5 = R"sql(
DROP TABLE take_fts;
CREATE VIRTUAL TABLE take_fts USING fts5(
  dance_title, genre, choreographer, tradition, dance_notes, tags,
  performers, place, capture_system, source_name, licence, notes, take_tags,
  tokenize = 'unicode61 remove_diacritics 2');
)sql";

// The rows are written by version 7, which makes the index anew with today's columns (index_take writes those).
Status migrate_to_v5(sqlite3* db) { return exec(db, kSchemaV5); }

// Version 6: performances, takes recorded together (one dancer each), with each take's start in seconds after the
// performance's. A take is in at most one performance (take_id is unique) and leaves it when it is deleted.
constexpr std::string_view kSchemaV6 = R"sql(
CREATE TABLE performance (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL COLLATE NOCASE UNIQUE CHECK (name <> ''),
  notes TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
) STRICT;

CREATE TABLE performance_take (
  performance_id INTEGER NOT NULL REFERENCES performance(id) ON DELETE CASCADE,
  take_id INTEGER NOT NULL UNIQUE REFERENCES take(id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  offset_s REAL NOT NULL DEFAULT 0 CHECK (offset_s >= 0),
  PRIMARY KEY (performance_id, position)
) STRICT, WITHOUT ROWID;
)sql";

Status migrate_to_v6(sqlite3* db) { return exec(db, kSchemaV6); }

// Version 7: the archive (docs/archival.md). Archive and local fields of dances and takes; where each original
// came from; fixity checks of the originals; when each dance and take record last changed or was deleted (kept
// by triggers, so that no write path can forget it: OAI-PMH harvesting reads it); and the search index anew,
// with the fields.
constexpr std::string_view kSchemaV7 = R"sql(
ALTER TABLE original ADD COLUMN source_path TEXT NOT NULL DEFAULT '';

CREATE TABLE dance_field (
  dance_id INTEGER NOT NULL REFERENCES dance(id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  name TEXT NOT NULL CHECK (length(name) BETWEEN 1 AND 40 AND name GLOB '[a-z]*' AND name NOT GLOB '*[^a-z0-9_]*'),
  value TEXT NOT NULL CHECK (value <> ''),
  PRIMARY KEY (dance_id, position)
) STRICT, WITHOUT ROWID;
CREATE TABLE take_field (
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  name TEXT NOT NULL CHECK (length(name) BETWEEN 1 AND 40 AND name GLOB '[a-z]*' AND name NOT GLOB '*[^a-z0-9_]*'),
  value TEXT NOT NULL CHECK (value <> ''),
  PRIMARY KEY (take_id, position)
) STRICT, WITHOUT ROWID;

CREATE TABLE fixity_event (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  name TEXT NOT NULL,
  checked_at TEXT NOT NULL,
  agent TEXT NOT NULL,
  outcome TEXT NOT NULL CHECK (outcome IN ('pass', 'fail')),
  expected_sha256 TEXT NOT NULL,
  found_sha256 TEXT NOT NULL,
  detail TEXT NOT NULL DEFAULT ''
) STRICT;
CREATE INDEX fixity_event_by_file ON fixity_event(take_id, position, id);

CREATE TABLE record_stamp (
  kind TEXT NOT NULL CHECK (kind IN ('dance', 'take')),
  record_id INTEGER NOT NULL,
  changed_at TEXT NOT NULL,
  deleted INTEGER NOT NULL DEFAULT 0 CHECK (deleted IN (0, 1)),
  PRIMARY KEY (kind, record_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX record_stamp_by_time ON record_stamp(changed_at, kind, record_id);
INSERT INTO record_stamp (kind, record_id, changed_at) SELECT 'take', id, created_at FROM take;
INSERT INTO record_stamp (kind, record_id, changed_at)
  SELECT 'dance', d.id, ifnull((SELECT min(t.created_at) FROM take t WHERE t.dance_id = d.id),
                               strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) FROM dance d;

CREATE TRIGGER take_stamp_insert AFTER INSERT ON take BEGIN
  INSERT INTO record_stamp (kind, record_id, changed_at) VALUES ('take', NEW.id, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
  ON CONFLICT DO UPDATE SET changed_at = excluded.changed_at, deleted = 0; END;
CREATE TRIGGER take_stamp_update AFTER UPDATE ON take BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE kind = 'take' AND record_id = NEW.id; END;
CREATE TRIGGER take_stamp_delete AFTER DELETE ON take BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), deleted = 1
  WHERE kind = 'take' AND record_id = OLD.id; END;
CREATE TRIGGER dance_stamp_insert AFTER INSERT ON dance BEGIN
  INSERT INTO record_stamp (kind, record_id, changed_at) VALUES ('dance', NEW.id, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
  ON CONFLICT DO UPDATE SET changed_at = excluded.changed_at, deleted = 0; END;
CREATE TRIGGER dance_stamp_update AFTER UPDATE ON dance BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE kind = 'dance' AND record_id = NEW.id; END;
CREATE TRIGGER dance_stamp_delete AFTER DELETE ON dance BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), deleted = 1
  WHERE kind = 'dance' AND record_id = OLD.id; END;
)sql";

// The rows a take's or a dance's tags, performers and fields live in: a change to any is a change of the record.
struct StampedChild {
  const char* table;
  const char* kind;
  const char* id_column;
};
constexpr StampedChild kStampedChildren[] = {
    {"take_tag", "take", "take_id"},    {"take_performer", "take", "take_id"}, {"take_field", "take", "take_id"},
    {"dance_tag", "dance", "dance_id"}, {"dance_field", "dance", "dance_id"},
};

Status stamp_children(sqlite3* db) {
  for (const StampedChild& child : kStampedChildren) {
    for (const char* event : {"INSERT", "UPDATE", "DELETE"}) {
      const std::string row = std::string_view(event) == "DELETE" ? "OLD." : "NEW.";
      const std::string sql =
          std::string("CREATE TRIGGER ") + child.table + "_stamp_" + event + " AFTER " + event + " ON " + child.table +
          " BEGIN UPDATE record_stamp SET changed_at = " + "strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE kind = '" +
          child.kind + "' AND record_id = " + row + child.id_column + "; END;";
      MW_TRY(exec(db, sql));
    }
  }
  return {};
}

constexpr std::string_view kSearchV7 = R"sql(
DROP TABLE dance_fts;
DROP TABLE take_fts;
CREATE VIRTUAL TABLE dance_fts USING fts5(
  title, genre, choreographer, tradition, notes, tags, fields,
  tokenize = 'unicode61 remove_diacritics 2');
CREATE VIRTUAL TABLE take_fts USING fts5(
  dance_title, genre, choreographer, tradition, dance_notes, tags, dance_fields,
  performers, place, capture_system, source_name, licence, notes, take_tags, take_fields,
  tokenize = 'unicode61 remove_diacritics 2');
)sql";

Status migrate_to_v7(sqlite3* db) {
  MW_TRY(exec(db, kSchemaV7));
  MW_TRY(stamp_children(db));
  MW_TRY(exec(db, kSearchV7));
  MW_ASSIGN_OR_RETURN(const std::vector<int64_t> dances,
                      id_column(db, "SELECT id FROM dance WHERE id > ?1 ORDER BY id", 0));
  for (const int64_t id : dances) MW_TRY(index_dance(db, id));  // and each dance's takes
  MW_ASSIGN_OR_RETURN(const std::vector<int64_t> takes,
                      id_column(db, "SELECT id FROM take WHERE id > ?1 AND dance_id IS NULL ORDER BY id", 0));
  for (const int64_t id : takes) MW_TRY(index_take(db, id));
  return {};
}

// Version 8: marker takes (issue 25). A take is a skeleton take (a skeleton and its motion) or a marker take (the
// labelled marker tracks of an optical capture, in marker_track, with no skeleton and joint_count 0), told by
// take.kind; a take derived from another (a skeleton solved from a marker take) is linked to its source in
// take_derivation. take is rebuilt (SQLite cannot change a CHECK in place) as version 4 rebuilt it: the clip
// triggers, which name take, are dropped and made again, the record_stamp triggers on take made again, and the
// AUTOINCREMENT counter kept, so that the id of a take deleted before this version is not handed out again.
constexpr std::string_view kSchemaV8 = R"sql(
DROP TRIGGER clip_inside_take_insert;
DROP TRIGGER clip_inside_take_update;

CREATE TABLE take_v8 (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  dance_id INTEGER REFERENCES dance(id),
  date TEXT NOT NULL DEFAULT '',
  place TEXT NOT NULL DEFAULT '',
  capture_system TEXT NOT NULL DEFAULT '',
  licence TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT '',
  frame_rate REAL NOT NULL CHECK (frame_rate > 0),
  frame_count INTEGER NOT NULL CHECK (frame_count > 0),
  joint_count INTEGER NOT NULL CHECK (joint_count >= 0),
  height_m REAL NOT NULL,
  source_name TEXT NOT NULL CHECK (source_name <> ''),
  source_format TEXT NOT NULL,
  original_size INTEGER NOT NULL CHECK (original_size >= 0),
  sha256 TEXT NOT NULL CHECK (length(sha256) = 64 AND sha256 NOT GLOB '*[^0-9a-f]*'),
  files_sha256 TEXT NOT NULL UNIQUE CHECK (length(files_sha256) = 64 AND files_sha256 NOT GLOB '*[^0-9a-f]*'),
  unit_scale REAL NOT NULL CHECK (unit_scale > 0),
  unit_source TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  kind TEXT NOT NULL DEFAULT 'skeleton' CHECK (kind IN ('skeleton', 'marker')),
  CHECK ((kind = 'skeleton') = (joint_count > 0))
) STRICT;
INSERT INTO take_v8 (id, dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count,
  joint_count, height_m, source_name, source_format, original_size, sha256, files_sha256, unit_scale,
  unit_source, created_at, kind)
SELECT id, dance_id, date, place, capture_system, licence, notes, frame_rate, frame_count, joint_count, height_m,
  source_name, source_format, original_size, sha256, files_sha256, unit_scale, unit_source, created_at, 'skeleton'
  FROM take;
-- The counter of the new table starts where the old one stood (above a deleted last take), not at the highest id.
INSERT INTO sqlite_sequence (name, seq) SELECT 'take_v8', 0 WHERE NOT EXISTS
  (SELECT 1 FROM sqlite_sequence WHERE name = 'take_v8');
UPDATE sqlite_sequence SET seq = max(seq, ifnull((SELECT seq FROM sqlite_sequence WHERE name = 'take'), 0))
  WHERE name = 'take_v8';
DROP TABLE take;
ALTER TABLE take_v8 RENAME TO take;
CREATE INDEX take_by_dance ON take(dance_id);
CREATE INDEX take_by_sha256 ON take(sha256);

CREATE TRIGGER clip_inside_take_insert BEFORE INSERT ON clip
WHEN NEW.end_frame > (SELECT frame_count FROM take WHERE id = NEW.take_id)
BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;
CREATE TRIGGER clip_inside_take_update BEFORE UPDATE OF take_id, begin_frame, end_frame ON clip
WHEN NEW.end_frame > (SELECT frame_count FROM take WHERE id = NEW.take_id)
BEGIN SELECT RAISE(ABORT, 'clip ends after the last frame of its take'); END;

CREATE TRIGGER take_stamp_insert AFTER INSERT ON take BEGIN
  INSERT INTO record_stamp (kind, record_id, changed_at) VALUES ('take', NEW.id, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
  ON CONFLICT DO UPDATE SET changed_at = excluded.changed_at, deleted = 0; END;
CREATE TRIGGER take_stamp_update AFTER UPDATE ON take BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE kind = 'take' AND record_id = NEW.id; END;
CREATE TRIGGER take_stamp_delete AFTER DELETE ON take BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), deleted = 1
  WHERE kind = 'take' AND record_id = OLD.id; END;

-- A marker take's tracks: one row per marker take. `markers` is a JSON array of {"name", "description"} in the
-- file's order; `data` the marker blob (positions, residuals, samples); `gap_fill` the settings gap filling ran
-- with at import and what it filled.
CREATE TABLE marker_track (
  take_id INTEGER PRIMARY KEY REFERENCES take(id) ON DELETE CASCADE,
  source_kind TEXT NOT NULL CHECK (source_kind <> ''),
  format_version INTEGER NOT NULL,
  frame_count INTEGER NOT NULL CHECK (frame_count > 0),
  marker_count INTEGER NOT NULL CHECK (marker_count > 0),
  markers TEXT NOT NULL CHECK (json_valid(markers) AND json_type(markers) = 'array'),
  data BLOB NOT NULL,
  events TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(events) AND json_type(events) = 'array'),
  gap_fill TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(gap_fill) AND json_type(gap_fill) = 'object'),
  system TEXT NOT NULL DEFAULT '',
  source_up_axis TEXT NOT NULL DEFAULT '',
  first_frame INTEGER NOT NULL DEFAULT 1,
  analog_channel_count INTEGER NOT NULL DEFAULT 0 CHECK (analog_channel_count >= 0)
) STRICT;

-- A take derived from another: a skeleton solved from a marker take ("marker-solve"), with the parameters it ran
-- with and its report. One source per derived take; a source may have several (solved again, other parameters).
CREATE TABLE take_derivation (
  take_id INTEGER PRIMARY KEY REFERENCES take(id) ON DELETE CASCADE,
  source_take_id INTEGER NOT NULL REFERENCES take(id) ON DELETE CASCADE,
  method TEXT NOT NULL CHECK (method <> ''),
  parameters TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(parameters) AND json_type(parameters) = 'object'),
  report TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(report) AND json_type(report) = 'object'),
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  CHECK (take_id <> source_take_id)
) STRICT;
CREATE INDEX take_derivation_by_source ON take_derivation(source_take_id, take_id);
-- A link made or removed changes both takes' records (each lists the other).
CREATE TRIGGER take_derivation_stamp_insert AFTER INSERT ON take_derivation BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now')
  WHERE kind = 'take' AND record_id IN (NEW.take_id, NEW.source_take_id); END;
CREATE TRIGGER take_derivation_stamp_delete AFTER DELETE ON take_derivation BEGIN
  UPDATE record_stamp SET changed_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now')
  WHERE kind = 'take' AND record_id IN (OLD.take_id, OLD.source_take_id); END;
)sql";

Status migrate_to_v8(sqlite3* db) {
  MW_ASSIGN_OR_RETURN(const int64_t foreign_keys, query_int(db, "PRAGMA foreign_keys"));
  if (foreign_keys != 0) return Error{"rebuilding tables needs foreign keys off"};
  MW_TRY(exec(db, kSchemaV8));
  for (const char* table : {"take", "take_performer", "original", "skeleton", "motion", "clip", "score", "take_tag",
                            "take_field", "fixity_event", "composition_source", "performance_take"}) {
    MW_ASSIGN_OR_RETURN(const int64_t broken,
                        query_int(db, std::string("SELECT count(*) FROM pragma_foreign_key_check('") + table + "')"));
    if (broken != 0) {
      return Error{std::to_string(broken) + " rows of " + table + " refer to missing rows after rebuilding"};
    }
  }
  return {};
}

constexpr Migration kMigrations[] = {
    {1, "catalogue, originals, skeletons, motions, clips, search index", &migrate_to_v1},
    {2, "Labanotation scores and their symbols; compositions", &migrate_to_v2},
    {3, "body models, with the shipped ones", &migrate_to_v3},
    {4, "ids never reused, dedup over all files, take and clip tags, composition pins", &migrate_to_v4},
    {5, "a take's own tags in the search index", &migrate_to_v5},
    {6, "performances: takes recorded together, with each one's start", &migrate_to_v6},
    {7, "the archive: archive and local fields, sources, fixity checks, record change dates", &migrate_to_v7},
    {8, "marker takes: take kinds, marker tracks, takes derived from takes", &migrate_to_v8},
};

}  // namespace

Result<std::string> take_files_key(const std::vector<std::string>& file_sha256s) {
  if (file_sha256s.empty()) return Error{"a take is read from at least one file"};
  if (file_sha256s.size() == 1) return file_sha256s.front();
  std::string list;
  for (const std::string& hash : file_sha256s) list += hash + "\n";
  return sha256_hex(list);
}

std::span<const Migration> migrations() { return kMigrations; }

Status run_migrations(sqlite3* db, std::span<const Migration> list) {
  // Foreign keys are off while migrating (a rebuilt table is dropped and renamed; each migration checks what it
  // rebuilt), and back as they were after, whatever happens. The pragma is a no-op inside a transaction.
  auto foreign_keys = query_int(db, "PRAGMA foreign_keys");
  if (!foreign_keys) return foreign_keys.error();
  MW_TRY(exec(db, "PRAGMA foreign_keys = OFF"));
  Status status = run_migrations_in_order(db, list);
  if (*foreign_keys != 0) {
    if (auto restored = exec(db, "PRAGMA foreign_keys = ON"); !restored && status) return restored;
  }
  return status;
}

namespace {

// Whether SQLite ran out of room: SQLITE_FULL, from a full disk (ENOSPC) or the file's page limit (the kind
// sqlite_error and exec set, kept by every context added since).
bool out_of_room(sqlite3* db, const Error& error) {
  return error.kind == ErrorKind::NoSpace || (sqlite3_extended_errcode(db) & 0xff) == SQLITE_FULL;
}

// The error of a migration batch that failed, its transaction not yet rolled back: a full disk is named first; an
// existing file says the version it keeps (a fresh one keeps nothing: Library::open says so).
Error migration_failed(sqlite3* db, Error error, int64_t kept_version) {
  const bool full = out_of_room(db, error);
  if (full) {
    error.message = std::string(kDiskFullPrefix) + error.message;
    error.kind = ErrorKind::NoSpace;
  }
  if (kept_version > 0) {
    error.message += "; the library stays at schema version " + std::to_string(kept_version);
    if (full) error.message += "; free some space and open it again";
  }
  return error;
}

// Runs migrations `from` + 1 ... `to` of `list` inside the caller's transaction, and sets user_version to `to`.
Status apply_migrations(sqlite3* db, std::span<const Migration> list, int64_t from, int64_t to) {
  for (int64_t version = from + 1; version <= to; ++version) {
    const Migration& migration = list[static_cast<size_t>(version - 1)];
    if (auto status = migration.apply(db); !status) {
      return Error{"migrating to schema version " + std::to_string(migration.version) + " (" +
                       std::string(migration.summary) + "): " + status.error().message,
                   status.error().kind};
    }
  }
  return exec(db, "PRAGMA user_version = " + std::to_string(to));
}

}  // namespace

Status run_migrations_in_order(sqlite3* db, std::span<const Migration> list) {
  for (size_t i = 0; i < list.size(); ++i) assert(list[i].version == static_cast<int>(i) + 1);
  const int latest = list.empty() ? 0 : list.back().version;
  for (;;) {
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
    if (*version == latest) return {};  // the transaction rolls back: it changed nothing
    if (*version < 0) return Error{"schema version " + std::to_string(*version) + " has no migration path"};
    // A fresh file gets every migration in this one transaction, so that a failure (a full disk) leaves it empty,
    // never a library at an intermediate version; an existing file gets one migration a transaction.
    const int64_t target = *version == 0 ? latest : *version + 1;
    if (auto status = apply_migrations(db, list, *version, target); !status) {
      return migration_failed(db, status.error(), *version);
    }
    if (auto status = transaction->commit(); !status) return migration_failed(db, status.error(), *version);
  }
}

}  // namespace mw::impl

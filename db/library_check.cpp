// Library::check: the whole file verified, one function per concern (SQLite's own checks, the text of every
// table, each take's files, skeleton, motion and search row, clips, dances' search rows, scores, body models,
// compositions' references and pinned scores).
#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/impl/migrations.h"
#include "db/library.h"
#include "db/marker_blob.h"
#include "db/motion_blob.h"
#include "db/sha256.h"
#include "db/skeleton_json.h"
#include "laban/native_json.h"
#include "motion/motion_ops.h"
#include "motion/utf8.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

struct Problems {
  std::vector<CheckProblem> list;
  void add(int64_t take_id, std::string what) { list.push_back({take_id, std::move(what)}); }
};

// Steps `statement` to the end, calling `row` for each row.
template <class Row>
Status for_each_row(Statement& statement, Row&& row) {
  for (;;) {
    MW_ASSIGN_OR_RETURN(const bool more, statement.step());
    if (!more) return {};
    row(statement);
  }
}

Status for_each_row(sqlite3* db, std::string_view sql, const std::function<void(const Statement&)>& row) {
  MW_ASSIGN_OR_RETURN(Statement statement, Statement::prepare(db, sql));
  return for_each_row(statement, row);
}

// SQLite's integrity and foreign-key checks, the generation counter, FTS5's own integrity check.
Status check_sqlite(sqlite3* db, bool read_only, Problems& problems) {
  MW_TRY(for_each_row(db, "PRAGMA integrity_check", [&](const Statement& s) {
    if (const std::string line = s.text(0); line != "ok") problems.add(0, "SQLite integrity: " + line);
  }));
  MW_TRY(for_each_row(db, "PRAGMA foreign_key_check", [&](const Statement& s) {
    problems.add(0, "foreign key: row " + s.text(1) + " of " + s.text(0) + " refers to a missing row of " + s.text(2));
  }));
  if (auto generation = query_int(db, "SELECT value FROM meta WHERE key = 'generation'"); !generation) {
    problems.add(0, "meta: no generation counter (" + generation.error().message + ")");
  }
  if (read_only) return {};
  for (const char* table : {"dance_fts", "take_fts"}) {
    const std::string sql = std::string("INSERT INTO ") + table + "(" + table + ") VALUES ('integrity-check')";
    if (auto status = exec(db, sql); !status) problems.add(0, std::string(table) + ": " + status.error().message);
  }
  return {};
}

// A table's columns that may hold text (TEXT or ANY), the columns that name a row (its primary key, else the rowid),
// and whether it has a take_id column (so that a problem names its take).
struct TextColumns {
  std::vector<std::string> text;
  std::vector<std::string> key;
  bool has_take_id = false;
};

std::string quoted_identifier(std::string_view name) {
  std::string quoted = "\"";
  for (char c : name) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

Result<TextColumns> text_columns(sqlite3* db, const std::string& table) {
  TextColumns columns;
  std::vector<std::pair<int64_t, std::string>> key;
  MW_ASSIGN_OR_RETURN(Statement info,
                      Statement::prepare(db, "SELECT name, upper(type), pk FROM pragma_table_info(?1)"));
  info.bind(1, table);
  MW_TRY(for_each_row(info, [&](const Statement& s) {
    const std::string name = s.text(0);
    if (s.text(1) == "TEXT" || s.text(1) == "ANY") columns.text.push_back(name);
    if (s.int64(2) > 0) key.emplace_back(s.int64(2), name);
    if (name == "take_id") columns.has_take_id = true;
  }));
  std::sort(key.begin(), key.end());
  for (const auto& [position, name] : key) columns.key.push_back(name);
  if (columns.key.empty()) columns.key.push_back("rowid");
  return columns;
}

// Every text value of `table` that is not UTF-8, named by table, row and column ("take 3: place is not UTF-8 at
// byte 4"); the values themselves are not quoted.
Status check_table_text(sqlite3* db, const std::string& table, Problems& problems) {
  MW_ASSIGN_OR_RETURN(const TextColumns columns, text_columns(db, table));
  if (columns.text.empty()) return {};
  std::string select = "SELECT ";
  std::string order;
  for (const std::string& key : columns.key) {
    select += quoted_identifier(key) + ", ";
    order += (order.empty() ? "" : ", ") + quoted_identifier(key);
  }
  select += table == "take" ? "id" : columns.has_take_id ? "take_id" : "0";
  for (const std::string& column : columns.text) select += ", " + quoted_identifier(column);
  select += " FROM " + quoted_identifier(table) + " ORDER BY " + order;
  const size_t keys = columns.key.size();
  return for_each_row(db, select, [&](const Statement& s) {
    for (size_t i = 0; i < columns.text.size(); ++i) {
      const int column = static_cast<int>(keys + 1 + i);
      if (s.column_type(column) != SQLITE_TEXT) continue;
      const std::optional<size_t> bad = first_invalid_utf8(s.text(column));
      if (!bad) continue;
      std::string row;
      if (keys == 1 && (columns.key[0] == "id" || columns.key[0] == "rowid")) {
        row = s.text(0);
      } else {
        for (size_t k = 0; k < keys; ++k) row += (k ? ", " : "(") + columns.key[k] + " " + s.text(static_cast<int>(k));
        row += ")";
      }
      problems.add(s.int64(static_cast<int>(keys)), table + " " + row + ": " + columns.text[i] +
                                                        " is not valid UTF-8 (byte " + std::to_string(*bad) + ")");
    }
  });
}

// The text of every table (the search index's own tables aside: they repeat the records' text, which is checked).
Status check_text_encoding(sqlite3* db, Problems& problems) {
  std::vector<std::string> tables;
  MW_TRY(for_each_row(db,
                      "SELECT name FROM pragma_table_list WHERE schema = 'main' AND type = 'table' AND name NOT "
                      "LIKE 'sqlite%' ORDER BY name",
                      [&](const Statement& s) { tables.push_back(s.text(0)); }));
  for (const std::string& table : tables) MW_TRY(check_table_text(db, table, problems));
  return {};
}

struct TakeRow {
  int64_t id = 0;
  int64_t frames = 0;
  int64_t joints = 0;
  double frame_rate = 0.0;
  double unit_scale = 0.0;
  std::string sha256;
  std::string files_sha256;
  int64_t size = 0;
  std::string source_name;
  std::string where;    // "take 3 (walk.bvh): "
  bool marker = false;  // a marker take: marker tracks, no skeleton or motion
};

// The take's original files: each one's bytes against its SHA-256 and size, the first against the take's record,
// and the take's dedup key against all of them.
Status check_take_files(sqlite3* db, const TakeRow& take, Problems& problems) {
  MW_ASSIGN_OR_RETURN(Statement originals,
                      Statement::prepare(db,
                                         "SELECT position, name, size, sha256, bytes FROM original WHERE take_id = ?1 "
                                         "ORDER BY position"));
  originals.bind(1, take.id);
  bool has_main = false;
  std::vector<std::string> hashes;
  Status hashing;
  MW_TRY(for_each_row(originals, [&](const Statement& s) {
    const int64_t position = s.int64(0);
    const std::string file = s.text(1);
    const std::string what = position == 0 ? "the original" : "companion file " + file;
    auto hash = sha256_hex(s.blob(4));
    if (!hash) {
      hashing = hash.error();
      return;
    }
    hashes.push_back(s.text(3));
    // The imported file is checked against the take's record, a companion against its own row.
    const std::string expected_hash = position == 0 ? take.sha256 : s.text(3);
    const int64_t expected_size = position == 0 ? take.size : s.int64(2);
    if (*hash != expected_hash) {
      problems.add(take.id, take.where + what + " bytes hash to " + *hash + ", the record says " + expected_hash);
    }
    if (static_cast<int64_t>(s.blob(4).size()) != expected_size) {
      problems.add(take.id, take.where + what + " is " + std::to_string(s.blob(4).size()) + " bytes, the record says " +
                                std::to_string(expected_size));
    }
    if (position == 0) {
      has_main = true;
      if (s.text(3) != take.sha256 || s.int64(2) != take.size || file != take.source_name) {
        problems.add(take.id, take.where + "the original's row disagrees with the take's name, size or SHA-256");
      }
    }
  }));
  MW_TRY(hashing);
  if (!has_main) problems.add(take.id, take.where + "the original bytes are missing");
  if (!hashes.empty()) {
    MW_ASSIGN_OR_RETURN(const std::string key, take_files_key(hashes));
    if (key != take.files_sha256) {
      problems.add(take.id, take.where + "the dedup key " + take.files_sha256 + " is not that of its files, " + key);
    }
  }
  return {};
}

// Where a decoded motion holds a value that is not finite (a blob written with a valid CRC by anything but the
// readers, which refuse such values), or nullopt.
std::optional<std::string> first_non_finite(const Motion& motion) {
  struct Track {
    const std::vector<float>& values;
    size_t per_frame;
    const char* name;
  };
  const Track tracks[] = {{motion.root_positions, 3, "root position"},
                          {motion.local_rotations, size_t(motion.joint_count) * 4, "joint rotation"},
                          {motion.joint_translations, motion.translated_joints.size() * 3, "joint translation"}};
  for (const Track& track : tracks) {
    for (size_t i = 0; i < track.values.size(); ++i) {
      if (std::isfinite(track.values[i])) continue;
      return "the motion's " + std::string(track.name) + " at frame " + std::to_string(i / track.per_frame) + " is " +
             (std::isnan(track.values[i]) ? "NaN" : "infinite");
    }
  }
  return std::nullopt;
}

// The take's skeleton and motion decode, with sizes matching its record; every value of the motion is finite.
Status check_take_motion(sqlite3* db, const TakeRow& take, Problems& problems) {
  MW_ASSIGN_OR_RETURN(
      Statement skeleton,
      Statement::prepare(db, "SELECT encoding_version, joint_count, json FROM skeleton WHERE take_id = ?1"));
  skeleton.bind(1, take.id);
  MW_ASSIGN_OR_RETURN(const bool has_skeleton, skeleton.step());
  if (!has_skeleton) {
    problems.add(take.id, take.where + "the skeleton is missing");
  } else if (auto decoded = decode_skeleton(skeleton.text(2)); !decoded) {
    problems.add(take.id, take.where + decoded.error().message);
  } else {
    const int joints = decoded->joint_count();
    if (joints != take.joints || skeleton.int64(1) != take.joints) {
      problems.add(take.id, take.where + "the skeleton has " + std::to_string(joints) + " joints, the record says " +
                                std::to_string(take.joints));
    }
    if (skeleton.int64(0) != kSkeletonEncodingVersion)
      problems.add(take.id, take.where + "skeleton encoding_version is wrong");
    if (decoded->unit_scale != take.unit_scale) {
      problems.add(take.id, take.where + "the skeleton's unit scale differs from the record");
    }
  }
  MW_ASSIGN_OR_RETURN(Statement motion,
                      Statement::prepare(db,
                                         "SELECT format_version, frame_count, joint_count, data FROM motion WHERE "
                                         "take_id = ?1"));
  motion.bind(1, take.id);
  MW_ASSIGN_OR_RETURN(const bool has_motion, motion.step());
  if (!has_motion) {
    problems.add(take.id, take.where + "the motion is missing");
  } else if (auto decoded = decode_motion(motion.blob(3)); !decoded) {
    problems.add(take.id, take.where + decoded.error().message);
  } else if (decoded->frame_count != take.frames || decoded->joint_count != take.joints ||
             motion.int64(1) != take.frames || motion.int64(2) != take.joints ||
             decoded->frame_rate != take.frame_rate || motion.int64(0) != kMotionBlobVersion) {
    problems.add(take.id, take.where + "the motion blob's " + std::to_string(decoded->frame_count) + " frames x " +
                              std::to_string(decoded->joint_count) + " joints at " +
                              std::to_string(decoded->frame_rate) + " fps do not match the record's " +
                              std::to_string(take.frames) + " x " + std::to_string(take.joints));
  } else if (const std::optional<std::string> bad = first_non_finite(*decoded)) {
    problems.add(take.id, take.where + *bad);
  }
  return {};
}

// A marker take's tracks: the row is there, its blob decodes (CRC, sizes against its counts, sample values) with the
// take's frame count and rate, its names are one per marker, and every present sample is a finite position.
Status check_marker_track(sqlite3* db, const TakeRow& take, Problems& problems) {
  MW_ASSIGN_OR_RETURN(Statement track,
                      Statement::prepare(db,
                                         "SELECT format_version, frame_count, marker_count, markers, data FROM "
                                         "marker_track WHERE take_id = ?1"));
  track.bind(1, take.id);
  MW_ASSIGN_OR_RETURN(const bool has_track, track.step());
  if (!has_track) {
    problems.add(take.id, take.where + "the marker tracks are missing");
    return {};
  }
  auto decoded = decode_marker_blob(track.blob(4));
  if (!decoded) {
    problems.add(take.id, take.where + decoded.error().message);
    return {};
  }
  const auto names = nlohmann::json::parse(track.text(3), nullptr, /*allow_exceptions=*/false);
  if (decoded->frame_count != take.frames || track.int64(1) != take.frames || decoded->frame_rate != take.frame_rate ||
      decoded->marker_count != track.int64(2) || track.int64(0) != kMarkerBlobVersion || !names.is_array() ||
      static_cast<int64_t>(names.size()) != track.int64(2)) {
    problems.add(take.id, take.where + "the marker blob's " + std::to_string(decoded->frame_count) + " frames x " +
                              std::to_string(decoded->marker_count) + " markers at " +
                              std::to_string(decoded->frame_rate) + " fps do not match the record's " +
                              std::to_string(take.frames) + " x " + track.text(2) + " (" +
                              std::to_string(names.size()) + " names)");
    return {};
  }
  for (size_t i = 0; i < decoded->samples.size(); ++i) {
    if (decoded->samples[i] == MarkerSample::Missing) continue;
    const float* p = &decoded->positions[3 * i];
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) continue;
    problems.add(take.id, take.where + "marker " + std::to_string(i % decoded->marker_count) + " at frame " +
                              std::to_string(i / decoded->marker_count) + " is not a finite position");
    break;
  }
  return {};
}

// A marker take has no skeleton or motion, a skeleton take no marker tracks.
Status check_tracks_of_its_kind(sqlite3* db, const TakeRow& take, Problems& problems) {
  const std::string id = std::to_string(take.id);
  MW_ASSIGN_OR_RETURN(const int64_t skeleton_rows,
                      query_int(db, "SELECT (SELECT count(*) FROM skeleton WHERE take_id = " + id +
                                        ") + (SELECT count(*) FROM motion WHERE take_id = " + id + ")"));
  MW_ASSIGN_OR_RETURN(const int64_t marker_rows,
                      query_int(db, "SELECT count(*) FROM marker_track WHERE take_id = " + id));
  if (take.marker && skeleton_rows > 0) problems.add(take.id, take.where + "a marker take has a skeleton or motion");
  if (!take.marker && marker_rows > 0) problems.add(take.id, take.where + "a skeleton take has marker tracks");
  return {};
}

Status check_takes(sqlite3* db, Problems& problems) {
  std::vector<TakeRow> takes;
  MW_TRY(for_each_row(db,
                      "SELECT id, frame_count, joint_count, frame_rate, unit_scale, sha256, original_size, "
                      "source_name, files_sha256, kind FROM take ORDER BY id",
                      [&](const Statement& s) {
                        takes.push_back({s.int64(0), s.int64(1), s.int64(2), s.real(3), s.real(4), s.text(5), s.text(8),
                                         s.int64(6), s.text(7),
                                         "take " + s.text(0) + " (" + s.text(7) + "): ", s.text(9) == "marker"});
                      }));
  for (const TakeRow& take : takes) {
    MW_TRY(check_take_files(db, take, problems));
    MW_TRY(check_tracks_of_its_kind(db, take, problems));
    MW_TRY(take.marker ? check_marker_track(db, take, problems) : check_take_motion(db, take, problems));
    MW_ASSIGN_OR_RETURN(const std::vector<std::string> expected, take_fts_values(db, take.id));
    MW_ASSIGN_OR_RETURN(const auto stored, stored_fts_row(db, "take_fts", take.id));
    if (!stored || *stored != expected)
      problems.add(take.id, take.where + "the search index is out of step with the record");
  }
  return {};
}

Status check_clips(sqlite3* db, Problems& problems) {
  return for_each_row(db,
                      "SELECT c.id, c.take_id, c.begin_frame, c.end_frame, t.frame_count FROM clip c JOIN take t "
                      "ON t.id = c.take_id WHERE c.begin_frame < 0 OR c.end_frame <= c.begin_frame OR "
                      "c.end_frame > t.frame_count ORDER BY c.id",
                      [&](const Statement& s) {
                        problems.add(s.int64(1), "clip " + s.text(0) + ": frames [" + s.text(2) + ", " + s.text(3) +
                                                     ") are not inside its take's " + s.text(4));
                      });
}

// Every dance's search row, and no search row without its dance or take.
Status check_search_rows(sqlite3* db, Problems& problems) {
  std::vector<std::pair<int64_t, std::string>> dances;
  MW_TRY(for_each_row(db, "SELECT id, title FROM dance ORDER BY id",
                      [&](const Statement& s) { dances.emplace_back(s.int64(0), s.text(1)); }));
  for (const auto& [id, title] : dances) {
    MW_ASSIGN_OR_RETURN(const std::vector<std::string> expected, dance_fts_values(db, id));
    MW_ASSIGN_OR_RETURN(const auto stored, stored_fts_row(db, "dance_fts", id));
    if (!stored || *stored != expected) {
      problems.add(0, "dance " + std::to_string(id) + " (" + title + "): the search index is out of step");
    }
  }
  for (const auto& [table, records] : {std::pair{"dance_fts", "dance"}, std::pair{"take_fts", "take"}}) {
    MW_TRY(for_each_row(db,
                        std::string("SELECT rowid FROM ") + table + " WHERE rowid NOT IN (SELECT id FROM " + records +
                            ") ORDER BY rowid",
                        [&, table = table, records = records](const Statement& s) {
                          problems.add(0, std::string(table) + ": row " + s.text(0) + " has no " + records);
                        }));
  }
  return {};
}

// Every score decodes (read_native_json validates it too), its symbol rows are the document's symbols, and its owner
// exists.
Status check_scores(sqlite3* db, Problems& problems) {
  MW_TRY(for_each_row(
      db,
      "SELECT s.id, coalesce(s.take_id, c.take_id, 0), s.document, s.symbol_count, (SELECT count(*) FROM "
      "score_symbol y WHERE y.score_id = s.id) FROM score s LEFT JOIN clip c ON c.id = s.clip_id ORDER BY s.id",
      [&](const Statement& s) {
        const std::string label = "score " + s.text(0);
        auto score = read_native_json(s.text(2), label);
        if (!score) {
          problems.add(s.int64(1), label + " does not decode: " + score.error().message);
          return;
        }
        const int64_t symbols = static_cast<int64_t>(score->symbols.size());
        if (symbols != s.int64(3) || symbols != s.int64(4)) {
          problems.add(s.int64(1), label + ": " + std::to_string(symbols) + " symbols in the document, " + s.text(3) +
                                       " recorded, " + s.text(4) + " rows");
        }
      }));
  return for_each_row(db,
                      "SELECT s.id, s.clip_id FROM score s WHERE s.clip_id IS NOT NULL AND s.clip_id NOT IN "
                      "(SELECT id FROM clip) UNION ALL SELECT s.id, s.take_id FROM score s WHERE s.take_id IS NOT "
                      "NULL AND s.take_id NOT IN (SELECT id FROM take) ORDER BY 1",
                      [&](const Statement& s) {
                        problems.add(0,
                                     "score " + s.text(0) + ": the clip or take " + s.text(1) + " it notates is gone");
                      });
}

// Every body model's GLB against the size and SHA-256 recorded when it was stored.
Status check_bodies(sqlite3* db, Problems& problems) {
  Status hashing;
  MW_TRY(for_each_row(db, "SELECT name, size, sha256, glb FROM body ORDER BY id", [&](const Statement& s) {
    auto hash = sha256_hex(s.blob(3));
    if (!hash) {
      hashing = hash.error();
      return;
    }
    const std::string where = "body " + s.text(0) + ": the GLB ";
    if (*hash != s.text(2)) problems.add(0, where + "bytes hash to " + *hash + ", the record says " + s.text(2));
    if (static_cast<int64_t>(s.blob(3).size()) != s.int64(1)) {
      problems.add(0, where + "is " + std::to_string(s.blob(3).size()) + " bytes, the record says " + s.text(1));
    }
  }));
  return hashing;
}

// A pinned step's score (what replaying the composition reads) decodes (read_native_json validates it too).
void check_pinned_score(const CompositionSource& source, const std::string& where, Problems& problems) {
  if (!source.score_json) return;
  if (auto score = read_native_json(*source.score_json, "the pinned score"); !score) {
    problems.add(source.take_id, where + score.error().message);
  }
}

// Stored compositions' references: a pinned step whose score does not decode, whose take is gone, whose frames are
// outside it or no longer hash to the pin (changed); an unpinned step naming a clip or take that is gone (dangling).
Status check_composition_references(const Library& library, sqlite3* db, Problems& problems) {
  struct Stored {
    int64_t id;
    std::string label;
    std::string recipe;
  };
  std::vector<Stored> compositions;
  MW_TRY(for_each_row(db, "SELECT id, name, recipe FROM composition ORDER BY id", [&](const Statement& s) {
    compositions.push_back({s.int64(0), composition_label(s.int64(0), s.text(1)), s.text(2)});
  }));
  const auto exists = [&](std::string_view table, int64_t id) -> Result<bool> {
    MW_ASSIGN_OR_RETURN(const int64_t count, query_int(db, "SELECT count(*) FROM " + std::string(table) +
                                                               " WHERE id = " + std::to_string(id)));
    return count > 0;
  };
  for (const Stored& composition : compositions) {
    MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> sources, read_composition_sources(db, composition.id));
    for (const CompositionSource& source : sources) {
      const std::string where =
          composition.label + ", step " + std::to_string(source.position + 1) + " (" + source.ref + "): ";
      check_pinned_score(source, where, problems);
      MW_ASSIGN_OR_RETURN(const bool has_take, exists("take", source.take_id));
      if (!has_take) {
        problems.add(0, where + "take " + std::to_string(source.take_id) + " it read is gone");
        continue;
      }
      auto parsed = library.load_motion(source.take_id);
      auto frames = parsed ? extract_frames(parsed->motion, source.begin_frame, source.end_frame)
                           : Result<Motion>(parsed.error());
      auto hash = frames ? motion_content_sha256(parsed->skeleton, *frames) : Result<std::string>(frames.error());
      if (!hash) {
        problems.add(source.take_id, where + "cannot read what it pinned: " + hash.error().message);
      } else if (*hash != source.motion_sha256) {
        problems.add(source.take_id, where + "frames " + std::to_string(source.begin_frame) + "-" +
                                         std::to_string(source.end_frame) + " of take " +
                                         std::to_string(source.take_id) + " changed since it was saved");
      }
    }
    if (!sources.empty()) continue;
    for (const std::string& ref : recipe_refs(composition.recipe)) {
      const std::optional<ScoreOwner> named = parse_library_ref(ref);
      if (!named) continue;
      const bool is_clip = named->kind == ScoreOwner::Kind::Clip;
      MW_ASSIGN_OR_RETURN(const bool found, exists(is_clip ? "clip" : "take", named->id));
      if (!found) {
        problems.add(0, composition.label + " names " + ref + ", which is gone (it was saved without a pin)");
      }
    }
  }
  return {};
}

// Every performance's members: a take or performance that is gone (foreign keys off when it went), an offset that is
// negative or not finite (a NaN is stored as NULL, which NOT NULL refuses; an infinity is not).
Status check_performances(sqlite3* db, Problems& problems) {
  MW_TRY(for_each_row(db,
                      "SELECT m.performance_id, ifnull(p.name, ''), m.take_id, p.id IS NULL, t.id IS NULL FROM "
                      "performance_take m LEFT JOIN performance p ON p.id = m.performance_id LEFT JOIN take t ON "
                      "t.id = m.take_id WHERE p.id IS NULL OR t.id IS NULL ORDER BY m.performance_id, m.position",
                      [&](const Statement& s) {
                        const std::string take = "take " + s.text(2);
                        if (s.int64(3) != 0) {
                          problems.add(0, "performance " + s.text(0) + " is gone but still lists " + take);
                        } else {
                          problems.add(0,
                                       performance_label(s.int64(0), s.text(1)) + " lists " + take + ", which is gone");
                        }
                      }));
  return for_each_row(db,
                      "SELECT p.id, p.name, m.take_id, m.offset_s FROM performance_take m JOIN performance p ON p.id "
                      "= m.performance_id ORDER BY p.id, m.position",
                      [&](const Statement& s) {
                        const double offset = s.real(3);
                        if (std::isfinite(offset) && offset >= 0.0) return;
                        problems.add(s.int64(2), performance_label(s.int64(0), s.text(1)) + ": take " + s.text(2) +
                                                     " starts at " + s.text(3) +
                                                     " s, not a time from the performance's start");
                      });
}

}  // namespace

Result<std::vector<CheckProblem>> Library::check() const {
  return impl_->run([&]() -> Result<std::vector<CheckProblem>> {
    sqlite3* db = impl_->db;
    Problems problems;
    // A write transaction (never committed) when possible, for FTS5's own integrity check, which is an INSERT.
    auto transaction = Transaction::begin(db, impl_->read_only ? Transaction::Kind::Read : Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_TRY(check_sqlite(db, impl_->read_only, problems));
    MW_TRY(check_text_encoding(db, problems));
    MW_TRY(check_takes(db, problems));
    MW_TRY(check_clips(db, problems));
    MW_TRY(check_search_rows(db, problems));
    MW_TRY(check_scores(db, problems));
    MW_TRY(check_bodies(db, problems));
    MW_TRY(check_composition_references(*this, db, problems));
    MW_TRY(check_performances(db, problems));
    return problems.list;
  });
}

}  // namespace mw

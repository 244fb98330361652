// Internal to db/: what every path that adds a take shares (library_import.cpp): a take's files, metadata and
// row prepared before the transaction, then written in one, skipped when a take of the same files exists. A
// skeleton take (import_take), a marker take (import_marker_take) and a derived take (add_derived_take) differ only
// in the row's columns and in the tracks written after the originals.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/records.h"
#include "motion/parsed_motion.h"
#include "motion/result.h"

namespace mw::impl {

// An original file to store, with its digest.
struct StoredOriginal {
  std::string name;
  std::string_view bytes;
  std::string sha256;
  std::string source_path;  // where it came from ("" when not known)
};

// Cancels the import when it returns an error (ImportOptions::keep_going), called before each stage.
using ImportStage = std::function<Status(std::string_view stage)>;

// Everything an import writes, checked and computed before the transaction, so that inside it only rows are
// written. Views point into the caller's bytes.
struct PreparedTake {
  TakeMetadata meta;
  std::vector<StoredOriginal> originals;  // the source file first, then its companions
  std::string files_key;                  // the dedup key over every original's digest
  // The take row's columns that come from what was read.
  TakeKind kind = TakeKind::Skeleton;
  double frame_rate = 0.0;
  int frame_count = 0;
  int joint_count = 0;  // 0 for a marker take
  double height_m = 0.0;
  std::string source_format;
  double unit_scale = 1.0;
  std::string unit_source;
  // Writes the take's tracks (skeleton and motion, or marker tracks) inside the transaction, after the originals.
  std::function<Status(sqlite3* db, int64_t take_id, const ImportStage& stage)> write_tracks;
};

// The checks that need no reading of the tracks: metadata, the originals' names and digests, the files key.
Result<PreparedTake> prepare_files(const TakeMetadata& metadata, const std::string& name,
                                   std::string_view original_bytes, const ImportOptions& options);

// A skeleton take's columns and tracks from what its reader made (the encodings, the standing height); `parsed`
// must outlive the import.
Status prepare_skeleton_take(const ParsedMotion& parsed, PreparedTake& take);

// Adds `take` in one write transaction and returns what happened: skipped (nothing written) when a take of the same
// files exists, checked before and again inside the transaction. `encode` runs only for files the library does not
// hold, before the write lock (the costly encodings); `after` writes in the same transaction once the take is in.
// Errors are not prefixed: the caller names the file.
Result<ImportResult> import_prepared(sqlite3* db, PreparedTake& take, const ImportOptions& options,
                                     const std::function<Status(PreparedTake&)>& encode,
                                     const std::function<Status(int64_t take_id)>& after = {});

}  // namespace mw::impl

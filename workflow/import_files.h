// Importing motion files into the library with their originals: what `motionwave import` does, for any caller.
// A request (paths, a manifest, catalogue fields) is planned into one item per file; each item is then imported
// in its own transaction, with the ASF of an AMC kept beside it, and optionally segmented.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/library.h"
#include "motion/motion_file.h"
#include "motion/result.h"
#include "segment/segment.h"
#include "workflow/marker_import.h"

namespace mw::workflow {

// Catalogue fields by manifest column name (workflow/manifest.h lists them), e.g. "dance", "genre", "unit", "asf".
using CatalogueFields = std::map<std::string, std::string>;

struct ImportRequest {
  std::vector<std::filesystem::path> paths;  // files or folders (recursive: .bvh, .amc, .c3d, .tsv)
  std::filesystem::path manifest;            // a CSV with a `path` column, or empty
  CatalogueFields fields;                    // for every file; a manifest row's own values override them
  std::vector<std::string> performers;
  std::vector<std::string> tags;       // the dance's
  std::vector<std::string> take_tags;  // each take's own
};

// One file to import, with the catalogue fields that apply to it.
struct ImportItem {
  std::filesystem::path path;
  CatalogueFields fields;
  std::vector<std::string> performers;
  std::vector<std::string> tags;       // the dance's
  std::vector<std::string> take_tags;  // the take's own
  std::string origin;                  // "manifest.csv:4", where the item came from, or empty
};

struct ImportFailure {
  std::string path;
  std::string message;  // starts with the item's origin when it has one
};

struct ImportPlan {
  std::vector<ImportItem> items;        // in order: the paths (folders expanded in name order), then the manifest's
  std::vector<ImportFailure> failures;  // paths that do not exist
};

// Expands folders and reads the manifest. Fails only when the manifest cannot be read (its error names the file
// and line); missing files are listed in the plan's failures and the rest is still planned.
Result<ImportPlan> plan_import(const ImportRequest& request);

// The catalogue data of an item as the library stores it.
TakeMetadata import_metadata(const ImportItem& item);

struct ImportFileOptions {
  ReadOptions read;                                  // the length unit for every file (an item's "unit" overrides)
  std::optional<std::filesystem::path> asf;          // the ASF for every .amc (else the item's "asf", else beside it)
  std::optional<SegmentMethod> segment;              // segment each imported skeleton take with the method's defaults
  MarkerImportOptions markers;                       // gap filling of each marker take (C3D, Qualisys TSV)
  std::function<bool(std::string_view)> keep_going;  // ImportOptions::keep_going
};

struct ImportedFile {
  ImportOutcome outcome = ImportOutcome::Imported;
  int64_t take_id = 0;  // the new take, or the take that already holds the same bytes
  std::string name;     // the file's name
  int frames = 0;       // imported only
  double frame_rate = 0.0;
  int joints = 0;
  std::string unit;            // how the unit was decided
  bool unit_in_doubt = false;  // ParsedMotion::unit_in_doubt
  std::vector<std::string> warnings;
  std::optional<size_t> clips;  // segmented: the clips written
  std::string segment_error;    // segmenting failed (the take stays imported without clips)
  // A marker take (imported only): its kind of file, markers and what gap filling did; joints and unit are unset.
  std::string marker_kind;  // "C3D", "Qualisys TSV"; "" for a skeleton take
  int markers = 0;
  std::optional<MarkerFill> fill;
};

// Imports one item in one transaction: reads its bytes, skips it without parsing when the same bytes are in the
// library, reads it (.bvh, or .amc with its ASF, which is archived too) and imports it; then segments the take
// when asked, in a second transaction. A marker file (.c3d, .tsv) is gap-filled as options.markers says and stored
// as a marker take (never segmented: it has no skeleton). An error leaves the library as it was.
Result<ImportedFile> import_file(Library& library, const ImportItem& item, const ImportFileOptions& options);

}  // namespace mw::workflow

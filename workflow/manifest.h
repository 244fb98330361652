// The import manifest: a CSV with a `path` column and a column per catalogue field, for archivists who keep
// their catalogue in a spreadsheet (docs/cli.md lists the columns).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw::workflow {

struct ManifestRow {
  int line = 0;                               // 1-based line in the CSV where the row starts
  std::filesystem::path path;                 // resolved against the manifest's folder
  std::map<std::string, std::string> fields;  // column name -> value, empty values left out
};

// The columns a manifest may have besides `path`, the archive columns among them. Any other column whose name
// is not within two letters of one of these is the archive's own: kept as a local field of each take, named by
// the column (lowercase, other characters than letters and digits as '_': "Collection Code" -> collection_code).
const std::vector<std::string>& manifest_columns();

// The archive columns (docs/archival.md): each sets one archive field (db/records.h) of the row's dance or take.
struct ArchiveColumn {
  std::string_view column;
  bool of_dance = false;   // the dance's field, else the take's
  std::string_view field;  // RecordField::name
  bool list = false;       // several values separated by ';' (relations)
};
const std::vector<ArchiveColumn>& archive_columns();

// "a; b ;c" -> {"a", "b", "c"}: the list columns' values (performer, tags, relation), empty items left out.
std::vector<std::string> split_list(std::string_view text);

// The field name a column the archive defines becomes; "" when nothing of it is usable.
std::string local_field_name(std::string_view column);

// Parses RFC 4180 CSV (quoted fields, "" inside quotes, CRLF or LF). Errors name the file and line: a column
// that looks like a misspelt known one ("licnce"), a missing `path` column, a row with a different number of fields, an
// unterminated quote. A UTF-8 byte order mark before the header is skipped, and header names match in any case ("Path",
// "DANCE").
Result<std::vector<ManifestRow>> read_manifest(const std::filesystem::path& file);

// The same over manifest text already read; `name` is used in messages, relative paths resolve against `folder`.
Result<std::vector<ManifestRow>> parse_manifest(std::string_view text, const std::string& name,
                                                const std::filesystem::path& folder);

}  // namespace mw::workflow

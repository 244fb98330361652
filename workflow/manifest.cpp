#include "workflow/manifest.h"

#include <algorithm>
#include <cctype>

#include "motion/file_io.h"
#include "motion/motion_file.h"
#include "motion/text_scan.h"

namespace mw::workflow {
namespace {

struct CsvRecord {
  int line = 0;
  std::vector<std::string> fields;
};

Result<std::vector<CsvRecord>> parse_csv(std::string_view text, const std::string& name) {
  std::vector<CsvRecord> records;
  CsvRecord record{1, {}};
  std::string field;
  bool in_quotes = false;
  bool field_started = false;
  int line = 1;
  int quote_line = 0;
  auto end_record = [&] {
    record.fields.push_back(std::move(field));
    field.clear();
    // A line with nothing on it is not a record.
    if (!(record.fields.size() == 1 && record.fields[0].empty())) records.push_back(std::move(record));
    record = CsvRecord{line, {}};
    field_started = false;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && !field_started) {
      in_quotes = true;
      field_started = true;
      quote_line = line;
    } else if (c == ',') {
      record.fields.push_back(std::move(field));
      field.clear();
      field_started = false;
    } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      continue;
    } else if (c == '\n') {
      ++line;
      end_record();
    } else {
      field += c;
      field_started = true;
    }
  }
  if (in_quotes) return parse_error(name, quote_line, 0, "unterminated quoted field: expected a closing '\"'");
  if (field_started || !record.fields.empty()) end_record();
  return records;
}

}  // namespace

const std::vector<std::string>& manifest_columns() {
  static const std::vector<std::string> columns = {
      "dance",     "genre", "choreographer", "tradition",      "dance_notes",       "tags",
      "performer", "date",  "place",         "capture_system", "licence",           "notes",
      "take_tags", "unit",  "asf",           "performance",    "performance_offset"};
  return columns;
}

Result<std::vector<ManifestRow>> read_manifest(const std::filesystem::path& file) {
  auto bytes = read_file_bytes(file, kMaxTextFileBytes);
  if (!bytes) return bytes.error();
  return parse_manifest(*bytes, file.string(), file.parent_path());
}

Result<std::vector<ManifestRow>> parse_manifest(std::string_view text, const std::string& name,
                                                const std::filesystem::path& folder) {
  // Spreadsheets save CSV as "UTF-8 with BOM": the mark is not part of the first column's name.
  constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
  if (text.starts_with(kUtf8Bom)) text.remove_prefix(kUtf8Bom.size());
  auto records = parse_csv(text, name);
  if (!records) return records.error();
  if (records->empty()) return parse_error(name, 1, 0, "empty manifest: expected a header row with a 'path' column");
  std::vector<std::string> header;
  // Header names in any case: "Path", "DANCE" and "path", "dance" are the same columns.
  for (std::string& column : records->front().fields)
    header.push_back(to_lower_ascii(trim(column)));  // header names in any case: "Path", "DANCE"
  const auto& known = manifest_columns();
  int path_column = -1;
  for (size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "path") {
      path_column = static_cast<int>(c);
    } else if (std::find(known.begin(), known.end(), header[c]) == known.end()) {
      std::string list = "path";
      for (const std::string& k : known) list += ", " + k;
      return parse_error(name, 1, 0, "unknown column '" + header[c] + "': expected one of " + list);
    }
  }
  if (path_column < 0) return parse_error(name, 1, 0, "no 'path' column in the header row");
  std::vector<ManifestRow> rows;
  for (size_t r = 1; r < records->size(); ++r) {
    const CsvRecord& record = (*records)[r];
    if (record.fields.size() != header.size()) {
      return parse_error(
          name, record.line, 0,
          "row has " + std::to_string(record.fields.size()) + " fields, the header " + std::to_string(header.size()));
    }
    ManifestRow row;
    row.line = record.line;
    const std::string path = trim(record.fields[path_column]);
    if (path.empty()) return parse_error(name, record.line, 0, "empty 'path': expected a file or folder");
    row.path = std::filesystem::path(path).is_absolute() ? std::filesystem::path(path) : folder / path;
    for (size_t c = 0; c < header.size(); ++c) {
      if (static_cast<int>(c) == path_column) continue;
      std::string value = trim(record.fields[c]);
      if (!value.empty()) row.fields[header[c]] = std::move(value);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace mw::workflow

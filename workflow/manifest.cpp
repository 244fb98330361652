#include "workflow/manifest.h"

#include <algorithm>
#include <cctype>
#include <optional>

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

const std::vector<ArchiveColumn>& archive_columns() {
  static const std::vector<ArchiveColumn> columns = {
      {"dance_date", true, "date"},
      {"music_title", true, "music_title"},
      {"music_composer", true, "music_composer"},
      {"music_recording", true, "music_recording"},
      {"production", true, "production"},
      {"dance_accession", true, "accession"},
      {"dance_rights_holder", true, "rights_holder"},
      {"dance_provenance", true, "provenance"},
      {"dance_relation", true, "relation", true},
      {"roles", false, "roles"},
      {"event", false, "event"},
      {"rights_holder", false, "rights_holder"},
      {"accession", false, "accession"},
      {"provenance", false, "provenance"},
      {"relation", false, "relation", true},
  };
  return columns;
}

const std::vector<std::string>& manifest_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> list = {
        "dance", "genre",       "choreographer",      "tradition", "dance_notes", "tags",      "performer",
        "date",  "place",       "capture_system",     "licence",   "notes",       "take_tags", "unit",
        "asf",   "performance", "performance_offset", "source"};
    for (const ArchiveColumn& column : archive_columns()) list.emplace_back(column.column);
    return list;
  }();
  return columns;
}

// "a; b ;c" -> {"a", "b", "c"}: a manifest's list columns (performer, tags).
std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(';', start), text.size());
    std::string item = trim(text.substr(start, end - start));
    if (!item.empty()) items.push_back(std::move(item));
    start = end + 1;
  }
  return items;
}

std::string local_field_name(std::string_view column) {
  std::string name;
  for (const char c : column) {
    const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool keep = (lower >= 'a' && lower <= 'z') || (lower >= '0' && lower <= '9');
    if (keep) {
      name += lower;
    } else if (!name.empty() && name.back() != '_') {
      name += '_';
    }
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  while (!name.empty() && !(name[0] >= 'a' && name[0] <= 'z')) name.erase(0, 1);
  return name.substr(0, 40);
}

namespace {

// Levenshtein distance, for telling a misspelt column from one the archive defines.
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The known column `column` is probably a misspelling of, if any.
std::optional<std::string> misspelt(const std::string& column) {
  for (const std::string& known : manifest_columns()) {
    if (known.size() > 3 && edit_distance(column, known) <= 2) return known;
  }
  return std::nullopt;
}

}  // namespace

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
      if (const auto meant = misspelt(header[c])) {
        return parse_error(name, 1, 0,
                           "unknown column '" + header[c] + "': did you mean '" + *meant +
                               "'? (a column of the archive's own must differ from every known column by more "
                               "than two letters)");
      }
      const std::string local = local_field_name(header[c]);
      if (local.empty()) {
        return parse_error(name, 1, 0, "column '" + header[c] + "': a local field's name needs a letter");
      }
      header[c] = local;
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

#include "workflow/catalogue_export.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "motion/text_scan.h"
#include "motion/units.h"
#include "workflow/json_records.h"
#include "workflow/manifest.h"

namespace mw::workflow {
namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string joined_values(const std::vector<RecordField>& fields, std::string_view name) {
  std::vector<std::string> values;
  for (const RecordField& field : fields) {
    if (field.name == name) values.push_back(field.value);
  }
  return join_text(values, "; ");
}

// The unit a take was imported with when it was given (an inferred one is inferred again on import).
std::string given_unit(const TakeRecord& take) {
  if (!take.unit_source.starts_with("given")) return {};
  for (const std::string_view name : {"m", "cm", "mm", "inch", "cmu"}) {
    const auto unit = parse_length_unit(name);
    if (unit && std::abs(metres_per_unit(*unit) - take.unit_scale) < 1e-9 * take.unit_scale) return std::string(name);
  }
  return {};
}

struct Membership {
  std::string performance;
  double offset_s = 0;
};

// The row of a take, column by column name.
std::map<std::string, std::string> take_row(const TakeRecord& take, const DanceRecord* dance,
                                            const Membership* membership) {
  std::map<std::string, std::string> row;
  row["path"] = take.source_path.empty() ? take.source_name : take.source_path;
  if (dance) {
    row["dance"] = dance->info.title;
    row["genre"] = dance->info.genre;
    row["choreographer"] = dance->info.choreographer;
    row["tradition"] = dance->info.tradition;
    row["dance_notes"] = dance->info.notes;
    row["tags"] = join_text(dance->info.tags, "; ");
  }
  row["performer"] = join_text(take.performers, "; ");
  row["date"] = take.date;
  row["place"] = take.place;
  row["capture_system"] = take.capture_system;
  row["licence"] = take.licence;
  row["notes"] = take.notes;
  row["take_tags"] = join_text(take.tags, "; ");
  row["unit"] = given_unit(take);
  if (membership) {
    row["performance"] = membership->performance;
    char text[32];
    const auto written = std::to_chars(text, text + sizeof text, membership->offset_s);  // shortest exact form
    row["performance_offset"] = std::string(text, written.ptr) + "s";
  }
  for (const ArchiveColumn& column : archive_columns()) {
    const std::vector<RecordField>* fields = column.of_dance ? (dance ? &dance->info.fields : nullptr) : &take.fields;
    if (fields) row[std::string(column.column)] = joined_values(*fields, column.field);
  }
  for (const RecordField& field : take.fields) {
    if (!is_archive_field(false, field.name)) row[field.name] = joined_values(take.fields, field.name);
  }
  return row;
}

}  // namespace

Result<std::string> catalogue_csv(const Library& library) {
  std::vector<std::map<std::string, std::string>> rows;
  const auto read = [&]() -> Status {
    MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes());
    MW_ASSIGN_OR_RETURN(const std::vector<DanceRecord> dances, library.list_dances());
    MW_ASSIGN_OR_RETURN(const std::vector<PerformanceRecord> performances, library.list_performances());
    std::map<int64_t, const DanceRecord*> dance_by_id;
    for (const DanceRecord& dance : dances) dance_by_id[dance.id] = &dance;
    std::map<int64_t, Membership> member_of;
    for (const PerformanceRecord& performance : performances) {
      for (const PerformanceMember& member : performance.members) {
        member_of[member.take_id] = {performance.name, member.offset_s};
      }
    }
    for (const TakeRecord& take : takes) {
      const auto member = member_of.find(take.id);
      rows.push_back(take_row(take, take.dance_id ? dance_by_id[*take.dance_id] : nullptr,
                              member == member_of.end() ? nullptr : &member->second));
    }
    return {};
  };
  MW_TRY(library.read_transaction(read));
  // The manifest's columns any row fills, in the manifest's order, then the local fields by name.
  std::vector<std::string> header = {"path"};
  const auto filled = [&](const std::string& column) {
    return std::any_of(rows.begin(), rows.end(), [&](const auto& row) {
      const auto found = row.find(column);
      return found != row.end() && !found->second.empty();
    });
  };
  std::set<std::string> known(manifest_columns().begin(), manifest_columns().end());
  for (const std::string& column : manifest_columns()) {
    if (filled(column)) header.push_back(column);
  }
  std::set<std::string> local;
  for (const auto& row : rows) {
    for (const auto& [column, value] : row) {
      if (column != "path" && !known.count(column) && !value.empty()) local.insert(column);
    }
  }
  header.insert(header.end(), local.begin(), local.end());
  std::string csv;
  for (size_t c = 0; c < header.size(); ++c) csv += (c ? "," : "") + csv_field(header[c]);
  csv += "\r\n";
  for (const auto& row : rows) {
    for (size_t c = 0; c < header.size(); ++c) {
      const auto found = row.find(header[c]);
      csv += (c ? "," : "") + csv_field(found == row.end() ? std::string() : found->second);
    }
    csv += "\r\n";
  }
  return csv;
}

Result<std::string> catalogue_json(const Library& library) {
  nlohmann::ordered_json document = {{"dances", nlohmann::ordered_json::array()},
                                     {"takes", nlohmann::ordered_json::array()}};
  const auto read = [&]() -> Status {
    MW_ASSIGN_OR_RETURN(std::vector<DanceRecord> dances, library.list_dances());
    std::sort(dances.begin(), dances.end(), [](const DanceRecord& a, const DanceRecord& b) { return a.id < b.id; });
    for (const DanceRecord& dance : dances) document["dances"].push_back(to_json(dance));
    MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes());
    for (const TakeRecord& take : takes) document["takes"].push_back(to_json(take));
    return {};
  };
  MW_TRY(library.read_transaction(read));
  return document.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

Result<std::string> catalogue_dc_xml(const Library& library, const DcOptions& options) {
  MW_ASSIGN_OR_RETURN(const std::vector<DcRecord> records, dublin_core_catalogue(library, options));
  return dc_xml(records);
}

}  // namespace mw::workflow

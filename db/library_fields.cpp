// Archive and local fields of dances and takes (RecordField; schema version 7), editing a dance, and the record
// stamps that say when each dance and take last changed (kept by the schema's triggers).
#include <algorithm>
#include <set>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"
#include "motion/text_scan.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace impl {

namespace {

constexpr size_t kMaxFieldName = 40;

bool valid_field_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxFieldName || name[0] < 'a' || name[0] > 'z') return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

std::string in_quotes(std::string_view text) { return "\"" + std::string(text) + "\""; }

}  // namespace

Result<std::vector<RecordField>> normalise_fields(std::string_view where, const std::vector<RecordField>& fields) {
  std::vector<RecordField> out;
  for (const RecordField& given : fields) {
    RecordField field{trim(given.name), trim(given.value)};
    const std::string label = std::string(where) + " field " + in_quotes(field.name);
    if (!valid_field_name(field.name)) {
      return Error{label + ": a field name is lowercase letters, digits and '_', starting with a letter, at most " +
                       std::to_string(kMaxFieldName) + " characters",
                   ErrorKind::Invalid};
    }
    MW_TRY(check_text(label, field.value));
    if (field.value.empty()) return Error{label + ": empty value", ErrorKind::Invalid};
    if (field.name == "date") MW_TRY(check_date(field.value));
    // A value given twice under one name is kept once.
    if (std::find(out.begin(), out.end(), field) == out.end()) out.push_back(std::move(field));
  }
  return out;
}

Result<std::vector<RecordField>> read_fields(sqlite3* db, std::string_view owner, int64_t id) {
  const std::string sql = "SELECT name, value FROM " + std::string(owner) + "_field WHERE " + std::string(owner) +
                          "_id = ?1 ORDER BY position";
  MW_ASSIGN_OR_RETURN(Statement statement, Statement::prepare(db, sql));
  statement.bind(1, id);
  return collect<RecordField>(statement, [](const Statement& s) -> Result<RecordField> {
    return RecordField{s.text(0), s.text(1)};
  });
}

Status write_fields(sqlite3* db, std::string_view owner, int64_t id, const std::vector<RecordField>& fields) {
  const std::string table = std::string(owner) + "_field";
  MW_ASSIGN_OR_RETURN(Statement remove,
                      Statement::prepare(db, "DELETE FROM " + table + " WHERE " + std::string(owner) + "_id = ?1"));
  remove.bind(1, id);
  MW_TRY(remove.run());
  MW_ASSIGN_OR_RETURN(Statement insert,
                      Statement::prepare(db, "INSERT INTO " + table + " (" + std::string(owner) +
                                                 "_id, position, name, value) VALUES (?1, ?2, ?3, ?4)"));
  for (size_t i = 0; i < fields.size(); ++i) {
    insert.reset();
    insert.bind(1, id).bind(2, static_cast<int64_t>(i)).bind(3, fields[i].name).bind(4, fields[i].value);
    MW_TRY(insert.run());
  }
  return {};
}

std::vector<RecordField> edited_fields(const std::vector<RecordField>& fields, const std::vector<RecordField>& set,
                                       const std::vector<std::string>& unset, std::vector<std::string>& changes) {
  std::set<std::string> replaced(unset.begin(), unset.end());
  for (const RecordField& field : set) replaced.insert(field.name);
  const auto values_of = [](const std::vector<RecordField>& list, const std::string& name) {
    std::vector<std::string> values;
    for (const RecordField& field : list) {
      if (field.name == name) values.push_back(field.value);
    }
    return values;
  };
  std::vector<RecordField> out;
  for (const RecordField& field : fields) {
    if (!replaced.count(field.name)) out.push_back(field);
  }
  for (const std::string& name : replaced) {
    for (const std::string& value : values_of(set, name)) out.push_back({name, value});
    const std::vector<std::string> before = values_of(fields, name), after = values_of(out, name);
    if (before != after) {
      changes.push_back(name + ": " + in_quotes(join_text(before, "; ")) + " -> " + in_quotes(join_text(after, "; ")));
    }
  }
  return out;
}

}  // namespace impl

Result<std::vector<RecordStamp>> Library::record_stamps() const {
  return impl_->run([&]() -> Result<std::vector<RecordStamp>> {
    MW_ASSIGN_OR_RETURN(
        Statement statement,
        Statement::prepare(impl_->db,
                           "SELECT kind, record_id, changed_at, deleted FROM record_stamp ORDER BY changed_at, kind, "
                           "record_id"));
    return collect<RecordStamp>(statement, [](const Statement& s) -> Result<RecordStamp> {
      const RecordStamp::Kind kind = s.text(0) == "dance" ? RecordStamp::Kind::Dance : RecordStamp::Kind::Take;
      return RecordStamp{kind, s.int64(1), s.text(2), s.int64(3) != 0};
    });
  });
}

}  // namespace mw

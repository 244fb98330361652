// Performances: takes recorded together, one dancer each, with each take's start in seconds after the
// performance's (the performance and performance_take tables, schema version 6). Every write is one transaction.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"
#include "motion/text_scan.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

constexpr std::string_view kPerformanceColumns = "SELECT id, name, notes, created_at FROM performance ";

// "0.5 s", "12.25 s": seconds as the change lines print them.
std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g s", seconds);
  return buffer;
}

std::string in_quotes(std::string_view text) { return "\"" + std::string(text) + "\""; }

Result<std::vector<PerformanceMember>> read_members(sqlite3* db, int64_t performance_id) {
  MW_ASSIGN_OR_RETURN(Statement statement,
                      Statement::prepare(db,
                                         "SELECT take_id, offset_s FROM performance_take WHERE performance_id = ?1 "
                                         "ORDER BY position"));
  statement.bind(1, performance_id);
  return collect<PerformanceMember>(statement, [](const Statement& s) -> Result<PerformanceMember> {
    return PerformanceMember{s.int64(0), s.real(1)};
  });
}

Result<PerformanceRecord> with_members(sqlite3* db, PerformanceRecord record) {
  MW_ASSIGN_OR_RETURN(record.members, read_members(db, record.id));
  return record;
}

PerformanceRecord performance_from_row(const Statement& row) {
  return PerformanceRecord{row.int64(0), row.text(1), row.text(2), row.text(3), {}};
}

Result<PerformanceRecord> read_performance(sqlite3* db, int64_t performance_id) {
  MW_ASSIGN_OR_RETURN(
      PerformanceRecord record,
      get_row<PerformanceRecord>(db, std::string(kPerformanceColumns) + "WHERE id = ?1", performance_id,
                                 "no performance with id " + std::to_string(performance_id), performance_from_row));
  return with_members(db, std::move(record));
}

Result<std::optional<PerformanceRecord>> read_performance_named(sqlite3* db, std::string_view name) {
  auto found = get_row<PerformanceRecord>(db, std::string(kPerformanceColumns) + "WHERE name = ?1", name, "",
                                          performance_from_row);
  if (!found) {
    if (found.error().kind == ErrorKind::NotFound) return std::optional<PerformanceRecord>();
    return found.error();
  }
  MW_ASSIGN_OR_RETURN(PerformanceRecord record, with_members(db, std::move(*found)));
  return std::optional<PerformanceRecord>(std::move(record));
}

// The name trimmed, or why it cannot name a performance.
Result<std::string> checked_name(std::string_view given) {
  const std::string name = trim(given);
  MW_TRY(check_text("performance name", name));
  if (name.empty()) return Error{"a performance's name is empty; give it a name, e.g. \"trio\"", ErrorKind::Invalid};
  if (std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return Error{"a performance's name cannot be a whole number (" + name + " would read as an id)",
                 ErrorKind::Invalid};
  }
  return name;
}

// Conflict when another performance than `except` has the name (compared as the schema does, NOCASE).
Status check_name_free(sqlite3* db, std::string_view name, int64_t except) {
  MW_ASSIGN_OR_RETURN(const std::optional<PerformanceRecord> other, read_performance_named(db, name));
  if (other && other->id != except) {
    return Error{"the name " + in_quotes(name) + " is taken by " + performance_label(other->id, other->name),
                 ErrorKind::Conflict};
  }
  return {};
}

Status check_offset(const PerformanceMember& member) {
  if (!std::isfinite(member.offset_s) || member.offset_s < 0.0) {
    return Error{"take " + std::to_string(member.take_id) + ": the offset " + seconds_text(member.offset_s) +
                     " is not a time from the performance's start (0 s or later)",
                 ErrorKind::Invalid};
  }
  return {};
}

// Every member exists, is listed once, has a sound offset and is in no performance but `performance_id`.
Status check_members(sqlite3* db, int64_t performance_id, const std::vector<PerformanceMember>& members) {
  std::set<int64_t> seen;
  MW_ASSIGN_OR_RETURN(Statement elsewhere,
                      Statement::prepare(db,
                                         "SELECT p.id, p.name FROM performance_take m JOIN performance p ON p.id = "
                                         "m.performance_id WHERE m.take_id = ?1 AND m.performance_id <> ?2"));
  for (const PerformanceMember& member : members) {
    if (!seen.insert(member.take_id).second) {
      return Error{"take " + std::to_string(member.take_id) + " is listed twice; a dancer is one take",
                   ErrorKind::Invalid};
    }
    MW_TRY(check_offset(member));
    MW_TRY(take_frame_count(db, member.take_id));  // "no take with id 9" (NotFound)
    elsewhere.reset();
    elsewhere.bind(1, member.take_id).bind(2, performance_id);
    MW_ASSIGN_OR_RETURN(const bool row, elsewhere.step());
    if (row) {
      return Error{"take " + std::to_string(member.take_id) + " is already in " +
                       performance_label(elsewhere.int64(0), elsewhere.text(1)) +
                       " (a take is in at most one performance; remove it there first)",
                   ErrorKind::Conflict};
    }
  }
  return {};
}

// Replaces the performance's members with `members`, at positions 0, 1, ...
Status write_members(sqlite3* db, int64_t performance_id, const std::vector<PerformanceMember>& members) {
  MW_ASSIGN_OR_RETURN(Statement remove,
                      Statement::prepare(db, "DELETE FROM performance_take WHERE performance_id = ?1"));
  remove.bind(1, performance_id);
  MW_TRY(remove.run());
  MW_ASSIGN_OR_RETURN(Statement insert,
                      Statement::prepare(db,
                                         "INSERT INTO performance_take (performance_id, take_id, position, offset_s) "
                                         "VALUES (?1, ?2, ?3, ?4)"));
  for (size_t position = 0; position < members.size(); ++position) {
    insert.reset();
    insert.bind(1, performance_id)
        .bind(2, members[position].take_id)
        .bind(3, static_cast<int64_t>(position))
        .bind(4, members[position].offset_s);
    MW_TRY(insert.run());
  }
  return {};
}

Result<int64_t> insert_performance(sqlite3* db, const PerformanceSpec& spec) {
  MW_ASSIGN_OR_RETURN(const std::string name, checked_name(spec.name));
  const std::string notes = trim(spec.notes);
  MW_TRY(check_text("notes", notes));
  MW_TRY(check_name_free(db, name, 0));
  MW_TRY(check_members(db, 0, spec.members));
  MW_ASSIGN_OR_RETURN(Statement insert,
                      Statement::prepare(db, "INSERT INTO performance (name, notes) VALUES (?1, ?2)"));
  insert.bind(1, name).bind(2, notes);
  MW_TRY(insert.run());
  const int64_t id = sqlite3_last_insert_rowid(db);
  MW_TRY(write_members(db, id, spec.members));
  return id;
}

std::vector<PerformanceMember>::iterator find_member(std::vector<PerformanceMember>& members, int64_t take_id) {
  return std::find_if(members.begin(), members.end(),
                      [&](const PerformanceMember& member) { return member.take_id == take_id; });
}

// The edit's changes to the members, in the order PerformanceEdit says, with a line for each.
Status apply_member_changes(const PerformanceRecord& record, const PerformanceEdit& edit,
                            std::vector<PerformanceMember>& members, std::vector<std::string>& changes) {
  const std::string label = performance_label(record.id, record.name);
  for (const int64_t take_id : edit.remove) {
    const auto at = find_member(members, take_id);
    if (at == members.end()) {
      return Error{"take " + std::to_string(take_id) + " is not in " + label + " (nothing to remove)",
                   ErrorKind::Invalid};
    }
    members.erase(at);
    changes.push_back("removed take " + std::to_string(take_id));
  }
  for (const PerformanceMember& member : edit.add) {
    if (find_member(members, member.take_id) != members.end()) {
      return Error{"take " + std::to_string(member.take_id) + " is in " + label + " already", ErrorKind::Invalid};
    }
    members.push_back(member);
    changes.push_back("added take " + std::to_string(member.take_id) + " at " + seconds_text(member.offset_s));
  }
  for (const PerformanceMember& offset : edit.offsets) {
    const auto at = find_member(members, offset.take_id);
    if (at == members.end()) {
      return Error{"take " + std::to_string(offset.take_id) + " is not in " + label + "; add it with its offset",
                   ErrorKind::Invalid};
    }
    MW_TRY(check_offset(offset));
    if (at->offset_s == offset.offset_s) continue;
    changes.push_back("take " + std::to_string(offset.take_id) + " offset: " + seconds_text(at->offset_s) + " -> " +
                      seconds_text(offset.offset_s));
    at->offset_s = offset.offset_s;
  }
  return {};
}

Result<std::vector<std::string>> apply_edit(sqlite3* db, int64_t performance_id, const PerformanceEdit& edit) {
  MW_ASSIGN_OR_RETURN(const PerformanceRecord record, read_performance(db, performance_id));
  std::vector<std::string> changes;
  std::vector<PerformanceMember> members = record.members;
  MW_TRY(apply_member_changes(record, edit, members, changes));
  MW_TRY(check_members(db, performance_id, members));
  std::string name = record.name;
  if (edit.name) {
    MW_ASSIGN_OR_RETURN(name, checked_name(*edit.name));
    MW_TRY(check_name_free(db, name, performance_id));
    if (name != record.name) changes.push_back("name: " + in_quotes(record.name) + " -> " + in_quotes(name));
  }
  std::string notes = record.notes;
  if (edit.notes) {
    notes = trim(*edit.notes);
    MW_TRY(check_text("notes", notes));
    if (notes != record.notes) changes.push_back("notes: " + in_quotes(record.notes) + " -> " + in_quotes(notes));
  }
  MW_ASSIGN_OR_RETURN(Statement update,
                      Statement::prepare(db, "UPDATE performance SET name = ?1, notes = ?2 WHERE id = ?3"));
  update.bind(1, name).bind(2, notes).bind(3, performance_id);
  MW_TRY(update.run());
  MW_TRY(write_members(db, performance_id, members));
  return changes;
}

}  // namespace

namespace impl {

std::string performance_label(int64_t id, std::string_view name) {
  return "performance " + std::to_string(id) + " (" + std::string(name) + ")";
}

Result<bool> join_performance_named(sqlite3* db, std::string_view name, const PerformanceMember& member) {
  MW_ASSIGN_OR_RETURN(const std::string checked, checked_name(name));
  MW_ASSIGN_OR_RETURN(const std::optional<PerformanceRecord> existing, read_performance_named(db, checked));
  if (!existing) {
    MW_TRY(insert_performance(db, PerformanceSpec{checked, "", {member}}));
    return true;
  }
  std::vector<PerformanceMember> members = existing->members;
  if (find_member(members, member.take_id) != members.end()) return false;
  members.push_back(member);
  MW_TRY(check_members(db, existing->id, members));
  MW_TRY(write_members(db, existing->id, members));
  return true;
}

}  // namespace impl

Result<int64_t> Library::create_performance(const PerformanceSpec& spec) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_TRY(impl_->require_writable());
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const int64_t id, insert_performance(impl_->db, spec));
    MW_TRY(transaction->commit());
    return id;
  });
}

Result<std::vector<PerformanceRecord>> Library::list_performances() const {
  return impl_->run([&]() -> Result<std::vector<PerformanceRecord>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(Statement statement, Statement::prepare(db, std::string(kPerformanceColumns) + "ORDER BY id"));
    return collect<PerformanceRecord>(statement, [&](const Statement& s) -> Result<PerformanceRecord> {
      return with_members(db, performance_from_row(s));
    });
  });
}

Result<PerformanceRecord> Library::get_performance(int64_t performance_id) const {
  return impl_->run([&]() -> Result<PerformanceRecord> {
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    return read_performance(impl_->db, performance_id);
  });
}

Result<PerformanceRecord> Library::find_performance(std::string_view name) const {
  return impl_->run([&]() -> Result<PerformanceRecord> {
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(std::optional<PerformanceRecord> found, read_performance_named(impl_->db, trim(name)));
    if (!found) return Error{"no performance named " + in_quotes(trim(name)), ErrorKind::NotFound};
    return std::move(*found);
  });
}

Result<std::optional<PerformanceRecord>> Library::performance_of_take(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::optional<PerformanceRecord>> {
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Read);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const std::vector<int64_t> ids,
                        id_column(db, "SELECT performance_id FROM performance_take WHERE take_id = ?1", take_id));
    if (ids.empty()) return std::optional<PerformanceRecord>();
    MW_ASSIGN_OR_RETURN(PerformanceRecord record, read_performance(db, ids.front()));
    return std::optional<PerformanceRecord>(std::move(record));
  });
}

Result<std::vector<std::string>> Library::edit_performance(int64_t performance_id, const PerformanceEdit& edit) {
  return impl_->run([&]() -> Result<std::vector<std::string>> {
    MW_TRY(impl_->require_writable());
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(std::vector<std::string> changes, apply_edit(impl_->db, performance_id, edit));
    MW_TRY(transaction->commit());
    return changes;
  });
}

Result<bool> Library::join_performance(std::string_view name, const PerformanceMember& member) {
  return impl_->run([&]() -> Result<bool> {
    MW_TRY(impl_->require_writable());
    auto transaction = Transaction::begin(impl_->db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const bool joined, join_performance_named(impl_->db, name, member));
    MW_TRY(transaction->commit());
    return joined;
  });
}

Result<Deletion> Library::delete_performance(int64_t performance_id) {
  return impl_->run([&]() -> Result<Deletion> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const PerformanceRecord record, read_performance(db, performance_id));
    MW_ASSIGN_OR_RETURN(Statement remove, Statement::prepare(db, "DELETE FROM performance WHERE id = ?1"));
    remove.bind(1, performance_id);
    MW_TRY(remove.run());  // its members' rows go with it (ON DELETE CASCADE)
    Deletion deletion;
    deletion.removed.push_back(performance_label(record.id, record.name));
    for (const PerformanceMember& member : record.members) {
      deletion.notes.push_back("take " + std::to_string(member.take_id) + " stays in the library");
    }
    MW_TRY(transaction->commit());
    return deletion;
  });
}

}  // namespace mw

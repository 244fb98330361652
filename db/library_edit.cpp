// Editing a take's catalogue fields (its dance, performers, date, place, licence, notes and tags) and a clip's
// (label, notes, tags). One transaction each; the take's original files, skeleton and motion are never touched.
#include <algorithm>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"
#include "motion/text_scan.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

std::string in_quotes(std::string_view text) { return "\"" + std::string(text) + "\""; }

// Trimmed, valid, non-empty tags, without repeats (compared case-insensitively, as the schema's NOCASE does).
Result<std::vector<std::string>> normalise_tags(std::string_view field, const std::vector<std::string>& tags) {
  std::vector<std::string> out;
  for (size_t i = 0; i < tags.size(); ++i) {
    const std::string name = std::string(field) + "[" + std::to_string(i) + "]";
    std::string tag = trim(tags[i]);
    MW_TRY(check_text(name, tag));
    if (tag.empty()) return Error{name + ": empty"};
    if (std::none_of(out.begin(), out.end(), [&](const std::string& kept) { return iequals(kept, tag); })) {
      out.push_back(std::move(tag));
    }
  }
  return out;
}

Status set_take_text(sqlite3* db, int64_t take_id, const char* column, const std::string& value) {
  auto update = Statement::prepare(db, std::string("UPDATE take SET ") + column + " = ?1 WHERE id = ?2");
  if (!update) return update.error();
  update->bind(1, value).bind(2, take_id);
  return update->run();
}

// The take's dance set to `title` (found or created; "" for none). Returns the dance whose search rows must be
// rewritten, if any.
Result<std::optional<int64_t>> set_take_dance(sqlite3* db, int64_t take_id, const std::string& title) {
  std::optional<int64_t> dance_id;
  bool changed = false;
  if (!title.empty()) {
    std::vector<std::string> warnings;  // only a title is given: nothing to disagree with
    DanceInfo dance;
    dance.title = title;
    MW_ASSIGN_OR_RETURN(dance_id, find_or_create_dance(db, dance, warnings, changed));
  }
  auto update = Statement::prepare(db, "UPDATE take SET dance_id = ?1 WHERE id = ?2");
  if (!update) return update.error();
  if (dance_id) {
    update->bind(1, *dance_id);
  } else {
    update->bind_null(1);
  }
  update->bind(2, take_id);
  MW_TRY(update->run());
  return changed ? dance_id : std::nullopt;
}

Status set_take_performers(sqlite3* db, int64_t take_id, const std::vector<std::string>& performers) {
  auto remove = Statement::prepare(db, "DELETE FROM take_performer WHERE take_id = ?1");
  if (!remove) return remove.error();
  remove->bind(1, take_id);
  MW_TRY(remove->run());
  auto link =
      Statement::prepare(db, "INSERT INTO take_performer (take_id, performer_id, position) VALUES (?1, ?2, ?3)");
  if (!link) return link.error();
  for (size_t i = 0; i < performers.size(); ++i) {
    MW_ASSIGN_OR_RETURN(const int64_t performer_id, find_or_create_performer(db, performers[i]));
    link->reset();
    link->bind(1, take_id).bind(2, performer_id).bind(3, static_cast<int64_t>(i));
    MW_TRY(link->run());
  }
  return {};
}

// Adds and removes the tags of a take or a clip (`owner` "take" or "clip": the table is OWNER_tag).
Status change_tags(sqlite3* db, std::string_view owner, int64_t owner_id, const std::vector<std::string>& add_tags,
                   const std::vector<std::string>& remove_tags, std::vector<std::string>& changes) {
  MW_ASSIGN_OR_RETURN(const std::vector<std::string> add, normalise_tags("tags", add_tags));
  MW_ASSIGN_OR_RETURN(const std::vector<std::string> remove, normalise_tags("untag", remove_tags));
  const std::string table = std::string(owner) + "_tag";
  const std::string column = std::string(owner) + "_id";
  auto insert =
      Statement::prepare(db, "INSERT INTO " + table + " (" + column + ", tag) VALUES (?1, ?2) ON CONFLICT DO NOTHING");
  auto erase = Statement::prepare(db, "DELETE FROM " + table + " WHERE " + column + " = ?1 AND tag = ?2");
  if (!insert) return insert.error();
  if (!erase) return erase.error();
  for (const std::string& tag : remove) {
    erase->reset();
    erase->bind(1, owner_id).bind(2, tag);
    MW_TRY(erase->run());
    if (sqlite3_changes(db) == 0) {
      return Error{std::string(owner) + " " + std::to_string(owner_id) + " has no tag " + in_quotes(tag)};
    }
    changes.push_back("tag removed: " + tag);
  }
  for (const std::string& tag : add) {
    insert->reset();
    insert->bind(1, owner_id).bind(2, tag);
    MW_TRY(insert->run());
    if (sqlite3_changes(db) > 0) changes.push_back("tag added: " + tag);
  }
  return {};
}

// Sets and unsets archive and local fields of a dance or take (`owner`), whose fields are now `fields`.
Status edit_fields(sqlite3* db, std::string_view owner, int64_t id, const std::vector<RecordField>& fields,
                   const std::vector<RecordField>& set, const std::vector<std::string>& unset,
                   std::vector<std::string>& changes) {
  const std::string where = std::string(owner) + " " + std::to_string(id);
  MW_ASSIGN_OR_RETURN(const std::vector<RecordField> given, normalise_fields(where, set));
  std::vector<std::string> names;
  for (const std::string& given_name : unset) {
    const std::string name = trim(given_name);
    if (std::none_of(fields.begin(), fields.end(), [&](const RecordField& f) { return f.name == name; })) {
      return Error{where + " has no field " + in_quotes(name), ErrorKind::NotFound};
    }
    names.push_back(name);
  }
  const size_t before = changes.size();
  const std::vector<RecordField> after = edited_fields(fields, given, names, changes);
  if (changes.size() == before) return {};
  return write_fields(db, owner, id, after);
}

// The dance's new title: non-empty, valid, and no other dance's (titles compare case-insensitively).
Status check_dance_title(sqlite3* db, int64_t dance_id, const std::string& title) {
  if (title.empty()) return Error{"title: a dance's title cannot be empty", ErrorKind::Invalid};
  MW_TRY(check_text("title", title));
  MW_ASSIGN_OR_RETURN(Statement other, Statement::prepare(db, "SELECT id FROM dance WHERE title = ?1 AND id <> ?2"));
  other.bind(1, title).bind(2, dance_id);
  MW_ASSIGN_OR_RETURN(const bool taken, other.step());
  if (taken) {
    return Error{"title " + in_quotes(title) + " is dance " + std::to_string(other.int64(0)) + "'s",
                 ErrorKind::Conflict};
  }
  return {};
}

}  // namespace

Result<std::vector<std::string>> Library::edit_dance(int64_t dance_id, const DanceEdit& edit) {
  return impl_->run([&]() -> Result<std::vector<std::string>> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Write));
    MW_ASSIGN_OR_RETURN(const DanceRecord dance, get_dance_record(db, dance_id));
    const struct {
      const char* column;
      const std::string& before;
      const std::optional<std::string>& given;
    } texts[] = {{"title", dance.info.title, edit.title},
                 {"genre", dance.info.genre, edit.genre},
                 {"choreographer", dance.info.choreographer, edit.choreographer},
                 {"tradition", dance.info.tradition, edit.tradition},
                 {"notes", dance.info.notes, edit.notes}};
    std::vector<std::string> changes;
    for (const auto& text : texts) {
      if (!text.given) continue;
      const std::string after = trim(*text.given);
      MW_TRY(check_text(text.column, after));
      if (std::string_view(text.column) == "title") MW_TRY(check_dance_title(db, dance_id, after));
      if (after == text.before) continue;
      MW_ASSIGN_OR_RETURN(Statement update, Statement::prepare(db, std::string("UPDATE dance SET ") + text.column +
                                                                       " = ?1 WHERE id = ?2"));
      update.bind(1, after).bind(2, dance_id);
      MW_TRY(update.run());
      changes.push_back(std::string(text.column) + ": " + in_quotes(text.before) + " -> " + in_quotes(after));
    }
    MW_TRY(change_tags(db, "dance", dance_id, edit.add_tags, edit.remove_tags, changes));
    MW_TRY(edit_fields(db, "dance", dance_id, dance.info.fields, edit.set_fields, edit.unset_fields, changes));
    MW_TRY(index_dance(db, dance_id));
    MW_TRY(transaction.commit());
    return changes;
  });
}

Result<std::vector<std::string>> Library::edit_take(int64_t take_id, const TakeEdit& edit) {
  return impl_->run([&]() -> Result<std::vector<std::string>> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    MW_ASSIGN_OR_RETURN(const TakeRecord take, get_take_record(db, take_id));
    TakeMetadata given;
    given.dance.title = edit.dance.value_or(take.dance_title);
    given.performers = edit.performers.value_or(take.performers);
    given.date = edit.date.value_or(take.date);
    given.place = edit.place.value_or(take.place);
    given.licence = edit.licence.value_or(take.licence);
    given.notes = edit.notes.value_or(take.notes);
    MW_ASSIGN_OR_RETURN(const TakeMetadata m, normalise(given));
    std::vector<std::string> changes;
    std::optional<int64_t> reindexed_dance;
    if (m.dance.title != take.dance_title) {
      MW_ASSIGN_OR_RETURN(reindexed_dance, set_take_dance(db, take_id, m.dance.title));
      changes.push_back("dance: " + in_quotes(take.dance_title) + " -> " + in_quotes(m.dance.title));
    }
    if (m.performers != take.performers) {
      MW_TRY(set_take_performers(db, take_id, m.performers));
      changes.push_back("performers: " + in_quotes(join_text(take.performers, ", ")) + " -> " +
                        in_quotes(join_text(m.performers, ", ")));
    }
    const struct {
      const char* column;
      const std::string& before;
      const std::string& after;
    } fields[] = {{"date", take.date, m.date},
                  {"place", take.place, m.place},
                  {"licence", take.licence, m.licence},
                  {"notes", take.notes, m.notes}};
    for (const auto& field : fields) {
      if (field.before == field.after) continue;
      MW_TRY(set_take_text(db, take_id, field.column, field.after));
      changes.push_back(std::string(field.column) + ": " + in_quotes(field.before) + " -> " + in_quotes(field.after));
    }
    MW_TRY(change_tags(db, "take", take_id, edit.add_tags, edit.remove_tags, changes));
    MW_TRY(edit_fields(db, "take", take_id, take.fields, edit.set_fields, edit.unset_fields, changes));
    if (reindexed_dance) MW_TRY(index_dance(db, *reindexed_dance));
    MW_TRY(index_take(db, take_id));
    MW_TRY(transaction->commit());
    return changes;
  });
}

Result<std::vector<std::string>> Library::edit_clip(int64_t clip_id, const ClipEdit& edit) {
  return impl_->run([&]() -> Result<std::vector<std::string>> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto current = Statement::prepare(db, "SELECT label, notes FROM clip WHERE id = ?1");
    if (!current) return current.error();
    current->bind(1, clip_id);
    MW_ASSIGN_OR_RETURN(const bool found, current->step());
    if (!found) return Error{"no clip with id " + std::to_string(clip_id), ErrorKind::NotFound};
    const struct {
      const char* column;
      std::string before;
      std::optional<std::string> given;
    } fields[] = {{"label", current->text(0), edit.label}, {"notes", current->text(1), edit.notes}};
    std::vector<std::string> changes;
    for (const auto& field : fields) {
      if (!field.given) continue;
      const std::string after = trim(*field.given);
      MW_TRY(check_text(field.column, after));
      if (after == field.before) continue;
      auto update = Statement::prepare(db, std::string("UPDATE clip SET ") + field.column + " = ?1 WHERE id = ?2");
      if (!update) return update.error();
      update->bind(1, after).bind(2, clip_id);
      MW_TRY(update->run());
      changes.push_back(std::string(field.column) + ": " + in_quotes(field.before) + " -> " + in_quotes(after));
    }
    MW_TRY(change_tags(db, "clip", clip_id, edit.add_tags, edit.remove_tags, changes));
    MW_TRY(transaction->commit());
    return changes;
  });
}

}  // namespace mw

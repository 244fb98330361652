// Fixity audits (OAIS's fixity information, recorded as PREMIS-like events): every original read again in full,
// hashed, and the outcome recorded, one event per file. Nothing is ever repaired: a file that differs is reported
// with both digests, and stays as it is for an archivist to decide.
#include <openssl/evp.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <set>

#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/library.h"
#include "db/sha256.h"

namespace mw {

using namespace impl;  // the helpers shared by the files of Library (db/impl/library_internal.h)

namespace {

constexpr int kChunkBytes = 1 << 20;  // read a blob a MiB at a time: memory stays flat on hour-long takes

struct FileToCheck {
  int64_t original_id = 0;
  int64_t take_id = 0;
  int position = 0;
  std::string name;
  std::string sha256;
  int64_t size = 0;
};

// Every original of the selection, never-verified first, then by the date of its last check, oldest first.
Result<std::vector<FileToCheck>> files_to_check(sqlite3* db, const std::vector<int64_t>& take_ids) {
  for (const int64_t id : take_ids) MW_TRY(take_frame_count(db, id));  // NotFound for a take that is not there
  MW_ASSIGN_OR_RETURN(
      Statement statement,
      Statement::prepare(db,
                         "SELECT o.id, o.take_id, o.position, o.name, o.sha256, o.size, "
                         "(SELECT f.checked_at FROM fixity_event f WHERE f.take_id = o.take_id AND f.position = "
                         "o.position ORDER BY f.id DESC LIMIT 1) AS last FROM original o "
                         "ORDER BY last IS NOT NULL, last, o.take_id, o.position"));
  MW_ASSIGN_OR_RETURN(
      std::vector<FileToCheck> files, collect<FileToCheck>(statement, [](const Statement& s) -> Result<FileToCheck> {
        return FileToCheck{s.int64(0), s.int64(1), static_cast<int>(s.int64(2)), s.text(3), s.text(4), s.int64(5)};
      }));
  if (take_ids.empty()) return files;
  const std::set<int64_t> wanted(take_ids.begin(), take_ids.end());
  std::erase_if(files, [&](const FileToCheck& file) { return !wanted.count(file.take_id); });
  return files;
}

// The SHA-256 of the stored bytes, read incrementally in one read transaction; `bytes_read` counts what was read.
// What stops the read (a damaged page) comes back as the error's message, for the event's detail.
Result<std::string> hash_stored_bytes(sqlite3* db, int64_t original_id, int64_t& bytes_read) {
  MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Read));
  sqlite3_blob* raw = nullptr;
  if (sqlite3_blob_open(db, "main", "original", "bytes", original_id, 0, &raw) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_blob_close(raw);
    return Error{"the stored bytes could not be opened: " + message};
  }
  const std::unique_ptr<sqlite3_blob, int (*)(sqlite3_blob*)> blob(raw, &sqlite3_blob_close);
  const std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> context(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1) {
    return Error{"SHA-256: OpenSSL could not start a digest"};
  }
  const int size = sqlite3_blob_bytes(blob.get());
  std::string chunk(static_cast<size_t>(std::min(size, kChunkBytes)), '\0');
  for (int offset = 0; offset < size; offset += kChunkBytes) {
    const int count = std::min(kChunkBytes, size - offset);
    if (sqlite3_blob_read(blob.get(), chunk.data(), count, offset) != SQLITE_OK) {
      return Error{"the stored bytes could not be read at byte " + std::to_string(offset) + ": " + sqlite3_errmsg(db)};
    }
    if (EVP_DigestUpdate(context.get(), chunk.data(), static_cast<size_t>(count)) != 1) {
      return Error{"SHA-256: OpenSSL could not hash the bytes"};
    }
    bytes_read += count;
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int digest_size = 0;
  if (EVP_DigestFinal_ex(context.get(), digest, &digest_size) != 1) return Error{"SHA-256: OpenSSL failed"};
  return lowercase_hex(digest, digest_size);
}

// Checks one file and records its event in a short write transaction of its own.
Result<FixityEvent> check_file(sqlite3* db, const FileToCheck& file, const std::string& agent, int64_t& bytes_read) {
  FixityEvent event;
  event.take_id = file.take_id;
  event.position = file.position;
  event.name = file.name;
  event.agent = agent;
  event.expected_sha256 = file.sha256;
  const int64_t before = bytes_read;
  auto found = hash_stored_bytes(db, file.original_id, bytes_read);
  if (found) {
    event.found_sha256 = *found;
    event.passed = *found == file.sha256;
    if (bytes_read - before != file.size) {
      event.passed = false;
      event.detail =
          std::to_string(bytes_read - before) + " bytes stored, " + std::to_string(file.size) + " recorded at import";
    }
  } else {
    event.detail = found.error().message;
  }
  MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Write));
  MW_ASSIGN_OR_RETURN(
      Statement insert,
      Statement::prepare(db,
                         "INSERT INTO fixity_event (take_id, position, name, checked_at, agent, outcome, "
                         "expected_sha256, found_sha256, detail) VALUES (?1, ?2, ?3, "
                         "strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), ?4, ?5, ?6, ?7, ?8) RETURNING id, checked_at"));
  insert.bind(1, event.take_id).bind(2, static_cast<int64_t>(event.position)).bind(3, event.name);
  insert.bind(4, event.agent).bind(5, event.passed ? "pass" : "fail").bind(6, event.expected_sha256);
  insert.bind(7, event.found_sha256).bind(8, event.detail);
  MW_ASSIGN_OR_RETURN(const bool row, insert.step());
  if (!row) return Error{"fixity event: nothing returned"};
  event.id = insert.int64(0);
  event.checked_at = insert.text(1);
  insert.reset();
  MW_TRY(transaction.commit());
  return event;
}

FixityEvent event_from_row(const Statement& s) {
  FixityEvent event;
  event.id = s.int64(0);
  event.take_id = s.int64(1);
  event.position = static_cast<int>(s.int64(2));
  event.name = s.text(3);
  event.checked_at = s.text(4);
  event.agent = s.text(5);
  event.passed = s.text(6) == "pass";
  event.expected_sha256 = s.text(7);
  event.found_sha256 = s.text(8);
  event.detail = s.text(9);
  return event;
}

}  // namespace

Result<VerifyReport> Library::verify_originals(const VerifyOptions& options) {
  return impl_->run([&]() -> Result<VerifyReport> {
    MW_TRY(impl_->require_writable());
    sqlite3* db = impl_->db;
    std::vector<FileToCheck> files;
    {
      MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Read));
      MW_ASSIGN_OR_RETURN(files, files_to_check(db, options.take_ids));
    }
    const auto start = std::chrono::steady_clock::now();
    VerifyReport report;
    for (size_t i = 0; i < files.size(); ++i) {
      const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
      if (options.budget_s && i > 0 && elapsed.count() >= *options.budget_s) {
        report.not_reached = static_cast<int64_t>(files.size() - i);
        break;
      }
      MW_ASSIGN_OR_RETURN(FixityEvent event, check_file(db, files[i], options.agent, report.bytes_read));
      if (options.on_event) options.on_event(event);
      report.events.push_back(std::move(event));
    }
    return report;
  });
}

Result<std::vector<FixityEvent>> Library::fixity_events(int64_t take_id) const {
  return impl_->run([&]() -> Result<std::vector<FixityEvent>> {
    sqlite3* db = impl_->db;
    MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Read));
    MW_TRY(take_frame_count(db, take_id));
    MW_ASSIGN_OR_RETURN(Statement statement,
                        Statement::prepare(db,
                                           "SELECT id, take_id, position, name, checked_at, agent, outcome, "
                                           "expected_sha256, found_sha256, detail FROM fixity_event WHERE take_id = "
                                           "?1 ORDER BY id"));
    statement.bind(1, take_id);
    return collect<FixityEvent>(statement, [](const Statement& s) -> Result<FixityEvent> { return event_from_row(s); });
  });
}

Result<FixityStatus> Library::fixity_status() const {
  return impl_->run([&]() -> Result<FixityStatus> {
    sqlite3* db = impl_->db;
    MW_ASSIGN_OR_RETURN(Transaction transaction, Transaction::begin(db, Transaction::Kind::Read));
    // Each file's last check (its event of the highest id), or NULL when it has none.
    MW_ASSIGN_OR_RETURN(
        Statement statement,
        Statement::prepare(db,
                           "WITH last AS (SELECT o.id, (SELECT f.id FROM fixity_event f WHERE f.take_id = o.take_id "
                           "AND f.position = o.position ORDER BY f.id DESC LIMIT 1) AS event FROM original o) "
                           "SELECT count(*), count(*) - count(l.event), ifnull(sum(f.outcome = 'fail'), 0), "
                           "ifnull(min(f.checked_at), '') FROM last l LEFT JOIN fixity_event f ON f.id = l.event"));
    MW_ASSIGN_OR_RETURN(const bool row, statement.step());
    if (!row) return Error{"fixity status: no row"};
    return FixityStatus{statement.int64(0), statement.int64(1), statement.int64(2), statement.text(3)};
  });
}

}  // namespace mw

// Storage of body models: the `body` table (schema version 3) and the shipped bodies it starts with.
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "db/impl/bodies_seed.h"
#include "db/impl/library_impl.h"
#include "db/impl/library_internal.h"
#include "db/impl/sqlite_util.h"
#include "db/sha256.h"
#include "db/shipped_bodies.h"

#ifndef MW_BODIES_DIR
#define MW_BODIES_DIR ""
#endif

namespace mw {

using impl::Statement;
using impl::Transaction;

namespace {

constexpr std::string_view kBodyColumns = "id, name, licence, credit, joint_names, size, sha256, shipped, created_at";

BodyRecord body_from_row(const Statement& row) {
  BodyRecord body;
  body.id = row.int64(0);
  body.name = row.text(1);
  body.licence = row.text(2);
  body.credit = row.text(3);
  const auto names = nlohmann::json::parse(row.text(4), nullptr, false);
  if (names.is_array()) {
    for (const auto& name : names) {
      if (name.is_string()) body.joint_names.push_back(name.get<std::string>());
    }
  }
  body.size = row.int64(5);
  body.sha256 = row.text(6);
  body.shipped = row.int64(7) != 0;
  body.created_at = row.text(8);
  return body;
}

Status insert_body(sqlite3* db, const BodySpec& body, bool shipped) {
  auto digest = sha256_hex(body.glb);
  if (!digest) return digest.error();
  auto insert = Statement::prepare(db,
                                   "INSERT INTO body (name, licence, credit, joint_names, size, sha256, glb, shipped) "
                                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  if (!insert) return insert.error();
  insert->bind(1, body.name)
      .bind(2, body.licence)
      .bind(3, body.credit)
      .bind(4, nlohmann::json(body.joint_names).dump())
      .bind(5, static_cast<int64_t>(body.glb.size()))
      .bind(6, *digest)
      .bind_blob_static(7, body.glb)
      .bind(8, shipped ? 1 : 0);
  return insert->run();
}

std::string no_body_named(std::string_view name) {
  return "no body named \"" + std::string(name) + "\" (motionwave body list shows them)";
}

// The skin joint names of a GLB, from its JSON chunk (the shipped files are known good; no full parse needed).
std::vector<std::string> glb_skin_joint_names(std::string_view glb) {
  std::vector<std::string> names;
  if (glb.size() < 20 || glb.substr(0, 4) != "glTF") return names;
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  if (glb.substr(16, 4) != "JSON" || 20 + size_t(json_length) > glb.size()) return names;
  const auto document = nlohmann::json::parse(glb.substr(20, json_length), nullptr, false);
  if (!document.is_object() || !document.contains("skins") || !document["skins"].is_array() ||
      document["skins"].empty() || !document.contains("nodes")) {
    return names;
  }
  const auto& nodes = document["nodes"];
  for (const auto& joint : document["skins"][0].value("joints", nlohmann::json::array())) {
    if (joint.is_number_unsigned() && joint.get<size_t>() < nodes.size()) {
      names.push_back(nodes[joint.get<size_t>()].value("name", ""));
    }
  }
  return names;
}

}  // namespace

std::filesystem::path shipped_bodies_dir() {
  if (const char* dir = std::getenv("MOTIONWAVE_BODIES_DIR"); dir != nullptr && *dir != '\0') return dir;
  return MW_BODIES_DIR;
}

Result<std::vector<ShippedBody>> read_shipped_bodies(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "bodies.json";
  std::ifstream file(path);
  if (!file) return std::vector<ShippedBody>{};  // no shipped bodies on this machine: a library starts without
  const auto manifest = nlohmann::json::parse(file, nullptr, /*allow_exceptions=*/false);
  const Error bad{
      path.string() + ": expected an object with a \"bodies\" array of objects, each with a name and a file",
      ErrorKind::Invalid};
  if (!manifest.is_object() || !manifest.contains("bodies") || !manifest["bodies"].is_array()) return bad;
  std::vector<ShippedBody> bodies;
  for (const auto& entry : manifest["bodies"]) {
    if (!entry.is_object()) return bad;
    const auto text = [&](const char* key) {
      const auto found = entry.find(key);
      return found != entry.end() && found->is_string() ? found->get<std::string>() : std::string();
    };
    ShippedBody body{text("name"), text("file"), text("licence"), text("credit")};
    if (body.name.empty() || body.file.empty()) return bad;
    bodies.push_back(std::move(body));
  }
  return bodies;
}

namespace impl {

Status insert_shipped_bodies(sqlite3* db) {
  const std::filesystem::path dir = shipped_bodies_dir();
  MW_ASSIGN_OR_RETURN(const std::vector<ShippedBody> shipped, read_shipped_bodies(dir));
  for (const ShippedBody& entry : shipped) {
    BodySpec body;
    body.name = entry.name;
    body.licence = entry.licence;
    body.credit = entry.credit;
    const std::filesystem::path file = dir / entry.file;
    std::ifstream in(file, std::ios::binary);
    if (!in) return Error{file.string() + ": cannot read the shipped body"};
    std::ostringstream bytes;
    bytes << in.rdbuf();
    body.glb = bytes.str();
    body.joint_names = glb_skin_joint_names(body.glb);
    if (body.joint_names.empty()) return Error{file.string() + ": the shipped body has no skin"};
    auto existing = Statement::prepare(db, "SELECT count(*) FROM body WHERE name = ?1");
    if (!existing) return existing.error();
    existing->bind(1, body.name);
    auto row = existing->step();
    if (!row) return row.error();
    if (existing->int64(0) > 0) continue;
    MW_TRY(insert_body(db, body, true));
  }
  return {};
}

}  // namespace impl

Result<int64_t> Library::add_body(const BodySpec& body) {
  return impl_->run([&]() -> Result<int64_t> {
    MW_TRY(impl_->require_writable());
    if (body.name.empty()) return Error{"a body needs a name"};
    if (body.licence.empty()) return Error{"body " + body.name + ": a licence is required"};
    if (body.glb.empty()) return Error{"body " + body.name + ": the GLB is empty"};
    sqlite3* db = impl_->db;
    auto transaction = Transaction::begin(db, Transaction::Kind::Write);
    if (!transaction) return transaction.error();
    auto existing = Statement::prepare(db, "SELECT id FROM body WHERE name = ?1");
    if (!existing) return existing.error();
    existing->bind(1, body.name);
    auto row = existing->step();
    if (!row) return row.error();
    if (*row) return Error{"a body named \"" + body.name + "\" exists: choose another name"};
    MW_TRY(insert_body(db, body, false));
    const int64_t id = sqlite3_last_insert_rowid(db);
    MW_TRY(transaction->commit());
    return id;
  });
}

Result<std::vector<BodyRecord>> Library::list_bodies() const {
  return impl_->run([&]() -> Result<std::vector<BodyRecord>> {
    MW_ASSIGN_OR_RETURN(Statement select, Statement::prepare(impl_->db, "SELECT " + std::string(kBodyColumns) +
                                                                            " FROM body ORDER BY name"));
    return impl::collect<BodyRecord>(select, body_from_row);
  });
}

Result<BodyRecord> Library::get_body(std::string_view name) const {
  return impl_->run([&]() -> Result<BodyRecord> {
    return impl::get_row<BodyRecord>(impl_->db, "SELECT " + std::string(kBodyColumns) + " FROM body WHERE name = ?1",
                                     name, no_body_named(name), body_from_row);
  });
}

Result<std::string> Library::body_glb(std::string_view name) const {
  return impl_->run([&]() -> Result<std::string> {
    // Never hand out damaged bytes as the body.
    const auto verified = [&](const Statement& row) -> Result<std::string> {
      std::string glb(row.blob(0));
      MW_ASSIGN_OR_RETURN(const std::string hash, sha256_hex(glb));
      if (hash != row.text(1)) {
        return Error{"body " + row.text(2) + ": the GLB bytes do not match their SHA-256; run check"};
      }
      return glb;
    };
    return impl::get_row<std::string>(impl_->db, "SELECT glb, sha256, name FROM body WHERE name = ?1", name,
                                      no_body_named(name), verified);
  });
}

}  // namespace mw

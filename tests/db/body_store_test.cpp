// Body models in the library: the shipped four in a new file and in a migrated one, adding, reading, refusing.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>

#include "db/impl/migrations.h"
#include "db/library.h"
#include "db/sha256.h"
#include "db/shipped_bodies.h"
#include "db_test_support.h"

namespace mw {
namespace {

using test::temp_library_path;

const std::filesystem::path kFixtureV1 = std::filesystem::path(MW_TESTS_DIR) / "db/fixtures/library-v1.sqlite";
const std::filesystem::path kBodies = std::filesystem::path(MW_DATA_DIR) / "bodies";

void expect_shipped_bodies(const Library& library) {
  auto bodies = library.list_bodies();
  ASSERT_TRUE(bodies.ok()) << bodies.error().message;
  ASSERT_EQ(bodies->size(), 4u);
  EXPECT_EQ((*bodies)[0].name, "female");
  EXPECT_EQ((*bodies)[1].name, "mascot");
  EXPECT_EQ((*bodies)[2].name, "skeleton");
  EXPECT_EQ((*bodies)[3].name, "stick");
  for (const BodyRecord& body : *bodies) {
    EXPECT_TRUE(body.shipped);
    EXPECT_EQ(body.joint_names.size(), 31u) << body.name;
    EXPECT_EQ(body.joint_names.front(), "Hips");
  }
  EXPECT_EQ((*bodies)[2].licence, "CC BY 3.0");
  EXPECT_NE((*bodies)[2].credit.find("OpenSim"), std::string::npos);
  EXPECT_EQ((*bodies)[0].credit, "");
  // The stored bytes are the shipped file's, byte for byte.
  auto glb = library.body_glb("stick");
  ASSERT_TRUE(glb.ok());
  const std::string file = test::read_bytes(kBodies / "stickfigure_cmu31_tpose.glb");
  EXPECT_EQ(*glb, file);
  EXPECT_EQ((*bodies)[3].sha256, *sha256_hex(file));
  EXPECT_EQ((*bodies)[3].size, static_cast<int64_t>(file.size()));
}

// The manifest, read in one place for db/ and the body tests: the real one, an absent one, damaged ones.
TEST(ShippedBodies, TheManifestListsTheFourBodiesAndDamageIsRefusedNamingTheFile) {
  auto shipped = read_shipped_bodies(kBodies);
  ASSERT_TRUE(shipped.ok()) << shipped.error().message;
  ASSERT_EQ(shipped->size(), 4u);
  EXPECT_EQ((*shipped)[3].name, "stick");
  EXPECT_EQ((*shipped)[3].file, "stickfigure_cmu31_tpose.glb");
  EXPECT_EQ((*shipped)[2].licence, "CC BY 3.0");
  EXPECT_TRUE(std::filesystem::exists(kBodies / (*shipped)[3].file));

  const auto dir = temp_library_path().parent_path() / "manifests";
  std::filesystem::create_directories(dir);
  auto absent = read_shipped_bodies(dir / "none");
  ASSERT_TRUE(absent.ok()) << absent.error().message;
  EXPECT_TRUE(absent->empty());
  for (const char* damaged :
       {"not json", "[]", "{\"bodies\": {}}", "{\"bodies\": [3]}", "{\"bodies\": [{\"name\": \"a\"}]}",
        "{\"bodies\": [{\"name\": 1, \"file\": \"a.glb\"}]}"}) {
    std::ofstream(dir / "bodies.json") << damaged;
    auto read = read_shipped_bodies(dir);
    ASSERT_FALSE(read.ok()) << damaged;
    EXPECT_EQ(read.error().kind, ErrorKind::Invalid) << damaged;
    EXPECT_EQ(read.error().message.rfind((dir / "bodies.json").string() + ": expected an object", 0), 0u)
        << read.error().message;
  }
}

TEST(BodyStore, ANewLibraryHasTheShippedBodies) {
  const auto path = temp_library_path();
  Library library = test::create_library(path);
  expect_shipped_bodies(library);
}

// A version-2 library (the version-1 fixture brought to version 2 by the released migrations) gets the body
// table and the shipped bodies when it is opened, and keeps its takes.
TEST(BodyStore, AVersion2LibraryIsMigratedWithTheShippedBodies) {
  const auto path = temp_library_path();
  std::filesystem::copy_file(kFixtureV1, path);
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.string().c_str(), &db), SQLITE_OK);
    const Status status = impl::run_migrations(db, impl::migrations().first(2));
    sqlite3_close(db);
    ASSERT_TRUE(status) << status.error().message;
  }
  EXPECT_NE(test::raw_sql_error(path, "SELECT * FROM body"), "");  // no body table at version 2
  auto library = Library::open(path, OpenMode::MustExist);
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(library->schema_version(), kLibrarySchemaVersion);
  expect_shipped_bodies(*library);
  auto takes = library->list_takes();
  ASSERT_TRUE(takes.ok());
  EXPECT_EQ(takes->size(), 3u);
}

TEST(BodyStore, AddAndRefuse) {
  const auto path = temp_library_path();
  Library library = test::create_library(path);
  BodySpec body{"mine", test::read_bytes(kBodies / "mascot_procedural_cmu31_tpose.glb"), "CC0 1.0", "", {"Hips"}};
  auto id = library.add_body(body);
  ASSERT_TRUE(id.ok()) << id.error().message;
  auto record = library.get_body("MINE");  // names compare case-insensitively
  ASSERT_TRUE(record.ok());
  EXPECT_FALSE(record->shipped);
  EXPECT_EQ(record->joint_names, std::vector<std::string>{"Hips"});

  const auto before = library.dump();
  auto duplicate = library.add_body(body);
  ASSERT_FALSE(duplicate.ok());
  EXPECT_NE(duplicate.error().message.find("a body named \"mine\" exists"), std::string::npos);
  body.name = "other";
  body.licence = "";
  EXPECT_FALSE(library.add_body(body).ok());
  EXPECT_EQ(*library.dump(), *before);  // refused adds change nothing

  auto missing = library.get_body("nobody");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no body named \"nobody\""), std::string::npos);
}

}  // namespace
}  // namespace mw

#include "workflow/manifest.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/test_data.h"

namespace mw::workflow {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = mw::testing::scratch_dir("manifest") / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(Manifest, ReadsQuotedFieldsAndResolvesPathsAgainstItsFolder) {
  const auto file = write(
      "m.csv", "path,dance,notes\r\ntakes/a.bvh,\"Swan Lake, Act 2\",\"said \"\"bravo\"\"\"\r\n\r\n/abs/b.bvh,,\n");
  auto rows = read_manifest(file);
  ASSERT_TRUE(rows.ok()) << rows.error().message;
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0].path, file.parent_path() / "takes/a.bvh");
  EXPECT_EQ((*rows)[0].fields.at("dance"), "Swan Lake, Act 2");
  EXPECT_EQ((*rows)[0].fields.at("notes"), "said \"bravo\"");
  EXPECT_EQ((*rows)[1].path, "/abs/b.bvh");
  EXPECT_EQ((*rows)[1].fields.count("dance"), 0u);
  EXPECT_EQ((*rows)[1].line, 4);
}

TEST(Manifest, ErrorsNameTheFileAndLine) {
  auto ragged = read_manifest(write("r.csv", "path,dance\na.bvh,x\nb.bvh\n"));
  ASSERT_FALSE(ragged.ok());
  EXPECT_NE(ragged.error().message.find("r.csv:3: row has 1 fields, the header 2"), std::string::npos)
      << ragged.error().message;
  auto no_path = read_manifest(write("n.csv", "dance\nx\n"));
  ASSERT_FALSE(no_path.ok());
  EXPECT_NE(no_path.error().message.find("no 'path' column"), std::string::npos);
  auto open_quote = read_manifest(write("q.csv", "path,dance\na.bvh,\"never closed\n"));
  ASSERT_FALSE(open_quote.ok());
  EXPECT_NE(open_quote.error().message.find("q.csv:2: unterminated"), std::string::npos) << open_quote.error().message;
  EXPECT_FALSE(read_manifest(write("e.csv", "")).ok());
}

}  // namespace
}  // namespace mw::workflow

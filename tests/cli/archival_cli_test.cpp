// The archive on the command line (issue 24): archive and local fields through import flags and the manifest,
// edit dance and edit --set, the fixity audit (verify, check, show), and the catalogue exported as Dublin Core
// XML, JSON and a manifest that re-imports into the same catalogue.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "common/test_data.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::RunResult;
using nlohmann::json;

class ArchivalCli : public mw::testing::LibraryCliTest {
 protected:
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name, std::ios::binary) << text; }
  std::string read(const std::string& name) {
    std::ifstream in(dir_ / name, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // A manifest of three real takes, with archive columns and a column of the archive's own.
  void import_manifest() {
    write("catalogue.csv",
          "path,dance,choreographer,music_title,music_composer,performer,roles,rights_holder,accession,licence,"
          "relation,Collection Code\n" +
              data_path("bvh/cmu05/005_02.bvh").string() +
              ",Modern study,\"Ann Lee; Bo Chan\",Bolero,Maurice Ravel,CMU subject 5,soloist,CMU,A-1,CMU terms,"
              "\"isVersionOf dance:9; https://example.org/x\",G-1\n" +
              data_path("bvh/cmu05/005_06.bvh").string() + ",Modern study,,,,CMU subject 5,,,A-2,CMU terms,,G-2\n" +
              data_path("bvh/wspr/walk.bvh").string() + ",,,,,,,,,,,\n");
    const RunResult imported = run({"import", "--manifest", (dir_ / "catalogue.csv").string()});
    ASSERT_EQ(imported.status, 0) << imported.err;
  }
};

TEST_F(ArchivalCli, ManifestArchiveColumnsAndLocalColumnsBecomeFieldsShownInJson) {
  import_manifest();
  const json take = run_json({"show", "take", "1"});
  const json expected = json::array({{{"name", "roles"}, {"value", "soloist"}, {"local", false}},
                                     {{"name", "rights_holder"}, {"value", "CMU"}, {"local", false}},
                                     {{"name", "accession"}, {"value", "A-1"}, {"local", false}},
                                     {{"name", "relation"}, {"value", "isVersionOf dance:9"}, {"local", false}},
                                     {{"name", "relation"}, {"value", "https://example.org/x"}, {"local", false}},
                                     {{"name", "collection_code"}, {"value", "G-1"}, {"local", true}}});
  EXPECT_EQ(take["fields"], expected);
  EXPECT_EQ(take["source_path"], data_path("bvh/cmu05/005_02.bvh").string());
  const json dance = run_json({"show", "dance", "1"});
  EXPECT_EQ(dance["fields"][0]["name"], "music_title");
  EXPECT_EQ(dance["choreographer"], "Ann Lee; Bo Chan");
  const json hits = run_json({"search", "G-2"});
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0]["id"], 2);
}

TEST_F(ArchivalCli, AMisspeltColumnIsRefusedWithTheColumnItResembles) {
  write("bad.csv", "path,licnce\n" + data_path("bvh/wspr/walk.bvh").string() + ",CC0\n");
  const RunResult refused = run({"import", "--manifest", (dir_ / "bad.csv").string()});
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("bad.csv:1: unknown column 'licnce': did you mean 'licence'?"), std::string::npos)
      << refused.err;
}

TEST_F(ArchivalCli, EditDanceAndEditSetPrintEachChange) {
  import_manifest();
  const RunResult edited = run({"edit", "dance", "1", "--title", "Modern Study", "--set", "production=Spring 98"});
  ASSERT_EQ(edited.status, 0) << edited.err;
  EXPECT_NE(edited.out.find("dance 1: title: \"Modern study\" -> \"Modern Study\""), std::string::npos) << edited.out;
  EXPECT_NE(edited.out.find("dance 1: production: \"\" -> \"Spring 98\""), std::string::npos) << edited.out;
  const RunResult set = run({"edit", "take", "3", "--set", "accession=W-1", "--set", "relation=take:1"});
  ASSERT_EQ(set.status, 0) << set.err;
  EXPECT_EQ(run_json({"show", "take", "3"})["fields"].size(), 2u);
  const RunResult bad = run({"edit", "take", "3", "--set", "accession"});
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("expected NAME=VALUE"), std::string::npos) << bad.err;
  const RunResult misplaced = run({"edit", "take", "3", "--title", "x"});
  EXPECT_NE(misplaced.err.find("--title applies to dances only"), std::string::npos) << misplaced.err;
  // A mistyped dance left behind can be deleted once no take is of it.
  ASSERT_EQ(run({"edit", "take", "3", "--dance", "Modren"}).status, 0);
  ASSERT_EQ(run({"edit", "take", "3", "--dance", ""}).status, 0);
  const json dances = run_json({"list", "dances"});
  int64_t typo = 0;
  for (const json& d : dances) {
    if (d["title"] == "Modren") typo = d["id"];
  }
  ASSERT_GT(typo, 0);
  ASSERT_EQ(run({"delete", "dance", std::to_string(typo)}).status, 0);
  const RunResult referenced = run({"delete", "dance", "1"});
  EXPECT_NE(referenced.status, 0);
  EXPECT_NE(referenced.err.find("still has 2 takes"), std::string::npos) << referenced.err;
}

TEST_F(ArchivalCli, VerifyRecordsEventsAndNamesADamagedOriginalWithBothDigests) {
  import_manifest();
  const RunResult unverified = run({"check"});
  EXPECT_NE(unverified.out.find("fixity: 3 original files, 3 never verified"), std::string::npos) << unverified.out;
  const json report = run_json({"verify", "--all"});
  EXPECT_EQ(report["ok"], true);
  EXPECT_EQ(report["files"], 3);
  EXPECT_EQ(run_json({"show", "take", "2"})["fixity"][0]["outcome"], "pass");
  const RunResult checked = run({"check"});
  EXPECT_NE(checked.out.find("0 never verified, oldest verification 20"), std::string::npos) << checked.out;

  mw::testing::raw_sql(library_, "UPDATE original SET bytes = substr(bytes, 1, 5000) WHERE take_id = 2");
  const RunResult failed = run({"verify", "take", "2", "3"});
  EXPECT_EQ(failed.status, 1);
  EXPECT_NE(failed.out.find("FAILED take 2: 005_06.bvh: SHA-256 is "), std::string::npos) << failed.out;
  EXPECT_NE(failed.out.find(run_json({"show", "take", "2"})["sha256"].get<std::string>() + " was recorded at import"),
            std::string::npos)
      << failed.out;
  EXPECT_NE(failed.out.find("1 intact, 1 failed"), std::string::npos) << failed.out;
  const RunResult usage = run({"verify"});
  EXPECT_EQ(usage.status, 2);
  EXPECT_NE(usage.err.find("--all"), std::string::npos);
  EXPECT_EQ(run({"verify", "--all", "--budget", "soon"}).status, 2);
}

TEST_F(ArchivalCli, TheCatalogueExportsAsDublinCoreAndItsManifestReimportsToTheSameCatalogue) {
  import_manifest();
  ASSERT_EQ(run({"edit", "dance", "1", "--set", "production=Spring 98", "--genre", "modern"}).status, 0);
  const RunResult xml = run({"export", "catalogue", "--format", "dc-xml", "--out", "-", "--publisher", "Test Archive"});
  ASSERT_EQ(xml.status, 0) << xml.err;
  for (const char* part :
       {"<record identifier=\"take:1\">", "<dc:title>Modern study: take 1 (005_02.bvh)</dc:title>",
        "<dc:creator>CMU subject 5 (soloist)</dc:creator>", "<dc:contributor>Ann Lee (choreographer)</dc:contributor>",
        "<dc:contributor>Maurice Ravel (composer)</dc:contributor>", "<dc:language>zxx</dc:language>",
        "<dc:publisher>Test Archive</dc:publisher>", "<dcterms:rightsHolder>CMU</dcterms:rightsHolder>",
        "<dc:relation>take:2</dc:relation>", "<dcterms:isPartOf>dance:1</dcterms:isPartOf>",
        "<dc:rights>CMU terms</dc:rights>", "<record identifier=\"dance:1\">", "<dc:creator>Bo Chan</dc:creator>",
        "<dc:coverage>Spring 98</dc:coverage>"}) {
    EXPECT_NE(xml.out.find(part), std::string::npos) << part;
  }
  ASSERT_EQ(run({"export", "catalogue", "--format", "csv", "--out", "exported.csv"}).status, 0);
  const json before = json::parse(run({"export", "catalogue", "--format", "json", "--out", "-"}).out);

  const std::string second = (dir_ / "second.db").string();
  ASSERT_EQ(mw::testing::run_motionwave({"--library", second, "init"}, dir_).status, 0);
  const RunResult reimported = mw::testing::run_motionwave(
      {"--library", second, "import", "--manifest", (dir_ / "exported.csv").string()}, dir_);
  ASSERT_EQ(reimported.status, 0) << reimported.err;
  json after = json::parse(
      mw::testing::run_motionwave({"--library", second, "export", "catalogue", "--format", "json", "--out", "-"}, dir_)
          .out);
  json expected = before;
  for (json* document : {&expected, &after}) {
    for (json& take : (*document)["takes"]) take.erase("created_at");
  }
  EXPECT_EQ(after, expected) << after.dump(1) << "\n---\n" << expected.dump(1);
}

// An independent check of a bag: tests/cli/bag_check.sh (coreutils: sha256sum -c, sha512sum -c, find, stat).
RunResult bag_check(const std::filesystem::path& bag) {
  const std::filesystem::path script = MW_BAG_CHECK;
  const std::string command =
      "bash " + mw::testing::shell_quote(script.string()) + " " + mw::testing::shell_quote(bag.string()) + " 2>&1";
  RunResult result;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) result.out += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

class BagCli : public ArchivalCli {
 protected:
  void SetUp() override {
    ArchivalCli::SetUp();
    import_manifest();
    ASSERT_EQ(run({"laban", "generate", "take", "1", "--save"}).status, 0);
    const RunResult segmented = run({"segment", "take", "2"});
    ASSERT_EQ(segmented.status, 0) << segmented.err;
    ASSERT_EQ(run({"edit", "clip", "1", "--notes", "first phrase", "--tag", "opening"}).status, 0);
    const RunResult composed = run({"compose", "take:1:0-240", "take:2:0-240", "--save", "duet"});
    ASSERT_EQ(composed.status, 0) << composed.err;
  }
  RunResult in_second(std::vector<std::string> args) {
    args.insert(args.begin(), {"--library", (dir_ / "second.db").string()});
    return mw::testing::run_motionwave(args, dir_);
  }
};

TEST_F(BagCli, ADanceBagIsValidToAnIndependentCheckAndListsEveryPayloadFileOnce) {
  const RunResult exported = run({"export", "bag", "dance", "1", "--out", "bolero-bag", "--publisher", "Test"});
  ASSERT_EQ(exported.status, 0) << exported.err;
  const std::filesystem::path bag = dir_ / "bolero-bag";
  const RunResult checked = bag_check(bag);
  EXPECT_EQ(checked.status, 0) << checked.out;
  EXPECT_EQ(read("bolero-bag/bagit.txt"), "BagIt-Version: 1.0\nTag-File-Character-Encoding: UTF-8\n");
  // The payload: both takes' originals under their own names, byte for byte, the records, the score, the
  // composition made of the dance's takes.
  EXPECT_EQ(read("bolero-bag/data/takes/1/005_02.bvh"), mw::testing::read_data_file("bvh/cmu05/005_02.bvh"));
  EXPECT_EQ(read("bolero-bag/data/takes/2/005_06.bvh"), mw::testing::read_data_file("bvh/cmu05/005_06.bvh"));
  EXPECT_FALSE(std::filesystem::exists(bag / "data/takes/3"));
  for (const char* file : {"catalogue.json", "catalogue.xml", "scores/take-1.json",
                           "scores/take-1.labanotationsuite.json", "compositions/1.json"}) {
    EXPECT_TRUE(std::filesystem::exists(bag / "data" / file)) << file;
  }
  const std::string info = read("bolero-bag/bag-info.txt");
  for (const char* line : {"Source-Organization: Test\n", "DC-Title: Modern study\n",
                           "DC-Creator: CMU subject 5 (soloist)\n", "DC-Rights: CMU terms\n", "Payload-Oxum: "}) {
    EXPECT_NE(info.find(line), std::string::npos) << line << " in\n" << info;
  }
  EXPECT_NE(run({"export", "bag", "dance", "1", "--out", "bolero-bag"}).status, 0);  // never over a bag
}

TEST_F(BagCli, ABagRestoresIntoAnotherLibraryThatExportsTheSameBytes) {
  ASSERT_EQ(run({"export", "bag", "--all", "--out", "all"}).status, 0);
  ASSERT_EQ(bag_check(dir_ / "all").status, 0);
  ASSERT_EQ(in_second({"init"}).status, 0);
  const RunResult restored = in_second({"import", "bag", (dir_ / "all").string(), "--json"});
  ASSERT_EQ(restored.status, 0) << restored.err;
  const json report = json::parse(restored.out);
  json clips = run_json({"list", "clips"});
  ASSERT_GT(clips.size(), 0u);
  EXPECT_EQ(report["takes"], 3);
  EXPECT_EQ(report["clips"], clips.size());
  EXPECT_EQ(report["scores"], 1);
  EXPECT_EQ(report["compositions"], 1);
  json restored_clips = json::parse(in_second({"list", "clips", "--json"}).out);
  for (json* list : {&clips, &restored_clips}) {
    for (json& clip : *list) clip.erase("created_at");
  }
  EXPECT_EQ(restored_clips, clips);
  for (const std::string take : {"1", "2", "3"}) {
    ASSERT_EQ(run({"export", "take", take, "--format", "original", "--out", "a" + take}).status, 0);
    ASSERT_EQ(in_second({"export", "take", take, "--format", "original", "--out", "b" + take}).status, 0);
    EXPECT_EQ(read("a" + take), read("b" + take)) << "take " << take;
  }
  ASSERT_EQ(run({"export", "composition", "1", "--out", "a.bvh", "--score-out", "a.json"}).status, 0);
  const RunResult again = in_second({"export", "composition", "1", "--out", "b.bvh", "--score-out", "b.json"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(read("a.bvh"), read("b.bvh"));
  EXPECT_FALSE(read("a.bvh").empty());
  ASSERT_EQ(run({"laban", "export", "take", "1", "--out", "a-score.json"}).status, 0);
  ASSERT_EQ(in_second({"laban", "export", "take", "1", "--out", "b-score.json"}).status, 0);
  EXPECT_EQ(read("a-score.json"), read("b-score.json"));
  // The catalogue too, field for field.
  json before = json::parse(run({"export", "catalogue", "--format", "json", "--out", "-"}).out);
  json after = json::parse(in_second({"export", "catalogue", "--format", "json", "--out", "-"}).out);
  for (json* document : {&before, &after}) {
    for (json& take : (*document)["takes"]) take.erase("created_at");
  }
  EXPECT_EQ(after, before);
  // A second restore finds every take there already and refuses the composition's name, changing nothing.
  const RunResult twice = in_second({"import", "bag", (dir_ / "all").string()});
  EXPECT_NE(twice.status, 0);
  EXPECT_NE(twice.err.find("nothing was imported"), std::string::npos) << twice.err;
}

TEST_F(BagCli, ABagWithOneChangedPayloadByteIsRefusedNamingTheFile) {
  ASSERT_EQ(run({"export", "bag", "take", "2", "--out", "take2"}).status, 0);
  const std::filesystem::path file = dir_ / "take2/data/takes/2/005_06.bvh";
  std::string bytes = read("take2/data/takes/2/005_06.bvh");
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(bag_check(dir_ / "take2").status, 1);
  ASSERT_EQ(in_second({"init"}).status, 0);
  const RunResult refused = in_second({"import", "bag", (dir_ / "take2").string()});
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("data/takes/2/005_06.bvh"), std::string::npos) << refused.err;
  EXPECT_EQ(json::parse(in_second({"list", "takes", "--json"}).out).size(), 0u);
}

}  // namespace
}  // namespace mw

#include "workflow/bagit.h"

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

#include "common/test_data.h"

namespace mw {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// The digest computed here, apart from bagit.cpp, to compare the manifests with.
std::string hex_digest(const EVP_MD* md, std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  EXPECT_EQ(EVP_Digest(bytes.data(), bytes.size(), digest.data(), &size, md, nullptr), 1);
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    static constexpr char kHex[] = "0123456789abcdef";
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xF];
  }
  return hex;
}

std::string all_bytes() {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  return bytes + std::string("\r\n\n\0end", 7);
}

// Whether this file system takes a name with `c` in it (every Linux one does; not every mounted one might).
bool takes_names_with(char c) {
  const fs::path probe = mw::testing::scratch_dir("probe") / (std::string("a") + c + "b");
  std::ofstream(probe) << "x";
  return fs::exists(probe);
}

Bag sample_bag() {
  Bag bag;
  bag.info = {{"Source-Organization", "Ritsumeikan University"},
              {"External-Description", "three takes of subject 5, with a colon: here"},
              {"Source-Organization", "a second value for a repeated label"}};
  bag.payload = {{"takes/3/a.bvh", "HIERARCHY\nROOT Hips\n"},
                 {"binary.bin", all_bytes()},
                 {"with space.txt", "spaced"},
                 {"100% done.txt", "percent"},
                 {"\xE8\x88\x9E\xE8\xB8\x8A/\xC3\xA9t\xC3\xA9.bvh", "UTF-8 names"},
                 {"empty.txt", ""}};
  if (takes_names_with('\n')) bag.payload.push_back({"line\nbreak.txt", "newline in the name"});
  if (takes_names_with('\r')) bag.payload.push_back({"carriage\rreturn.txt", "CR in the name"});
  std::sort(bag.payload.begin(), bag.payload.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return bag;
}

fs::path written_bag(const std::string& name, const Bag& bag = sample_bag()) {
  const fs::path dir = mw::testing::scratch_dir(name) / "bag";
  const Status written = write_bag(dir, bag, "2026-12-25");
  EXPECT_TRUE(written.ok()) << written.error().message;
  return dir;
}

// read_bag refuses the bag with kind Invalid, naming the bag and each of `parts`.
void expect_refused(const fs::path& dir, const std::vector<std::string>& parts) {
  auto bag = read_bag(dir);
  ASSERT_FALSE(bag.ok()) << "read_bag accepted " << dir;
  const std::string& message = bag.error().message;
  EXPECT_EQ(bag.error().kind, ErrorKind::Invalid) << message;
  EXPECT_TRUE(message.starts_with("bag " + dir.string() + ": ")) << message;
  for (const std::string& part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

// Rewrites tagmanifest-sha256.txt for the tag files as they are now, so a test reaches the check it means.
void rewrite_tag_manifest(const fs::path& dir) {
  std::string text;
  for (const char* name : {"bag-info.txt", "bagit.txt", "manifest-sha256.txt", "manifest-sha512.txt"}) {
    text += hex_digest(EVP_sha256(), read_text(dir / name)) + "  " + name + "\n";
  }
  write_text(dir / "tagmanifest-sha256.txt", text);
}

std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(BagWrite, WritesTheRfcLayoutWithExactBagitTxtAndPayloadOxum) {
  const Bag bag = sample_bag();
  const fs::path dir = written_bag("layout", bag);
  EXPECT_EQ(read_text(dir / "bagit.txt"), "BagIt-Version: 1.0\nTag-File-Character-Encoding: UTF-8\n");
  EXPECT_EQ(entries_of(dir), (std::vector<std::string>{"bag-info.txt", "bagit.txt", "data", "manifest-sha256.txt",
                                                       "manifest-sha512.txt", "tagmanifest-sha256.txt"}));
  uint64_t octets = 0;
  for (const BagFile& file : bag.payload) {
    octets += file.bytes.size();
    EXPECT_EQ(read_text(dir / "data" / file.path), file.bytes) << file.path;
  }
  const std::string info = read_text(dir / "bag-info.txt");
  const std::string given_and_counted =
      "Source-Organization: Ritsumeikan University\n"
      "External-Description: three takes of subject 5, with a colon: here\n"
      "Source-Organization: a second value for a repeated label\n"
      "Bagging-Date: 2026-12-25\n"
      "Payload-Oxum: " +
      std::to_string(octets) + "." + std::to_string(bag.payload.size()) + "\n";
  ASSERT_TRUE(info.starts_with(given_and_counted)) << info;
  const std::string agent = info.substr(given_and_counted.size());
  EXPECT_TRUE(agent.starts_with("Bag-Software-Agent: MotionWave ")) << agent;
  EXPECT_EQ(std::count(agent.begin(), agent.end(), '\n'), 1) << agent;
  EXPECT_TRUE(agent.ends_with("\n")) << agent;
}

TEST(BagWrite, ManifestsAreSortedAndHoldTheDigestsOfEveryFile) {
  const Bag bag = sample_bag();
  const fs::path dir = written_bag("manifests", bag);
  std::string sha256;
  std::string sha512;
  for (const BagFile& file : bag.payload) {  // sample_bag is sorted by path
    std::string path = "data/" + encode_manifest_path(file.path);
    sha256 += hex_digest(EVP_sha256(), file.bytes) + "  " + path + "\n";
    sha512 += hex_digest(EVP_sha512(), file.bytes) + "  " + path + "\n";
  }
  EXPECT_EQ(read_text(dir / "manifest-sha256.txt"), sha256);
  EXPECT_EQ(read_text(dir / "manifest-sha512.txt"), sha512);
  EXPECT_NE(sha256.find("data/100%25 done.txt\n"), std::string::npos);
  if (takes_names_with('\n')) {
    EXPECT_NE(sha256.find("data/line%0Abreak.txt\n"), std::string::npos);
  }
  if (takes_names_with('\r')) {
    EXPECT_NE(sha256.find("data/carriage%0Dreturn.txt\n"), std::string::npos);
  }
}

TEST(BagWrite, TagManifestCoversBagitTxtBagInfoAndBothManifests) {
  const fs::path dir = written_bag("tagmanifest");
  std::string expected;
  for (const char* name : {"bag-info.txt", "bagit.txt", "manifest-sha256.txt", "manifest-sha512.txt"}) {
    expected += hex_digest(EVP_sha256(), read_text(dir / name)) + "  " + name + "\n";
  }
  EXPECT_EQ(read_text(dir / "tagmanifest-sha256.txt"), expected);
}

TEST(BagRead, RoundTripsBinaryPayloadWithOddNamesAndTheInfoInOrder) {
  const Bag bag = sample_bag();
  auto read = read_bag(written_bag("round_trip", bag));
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->payload.size(), bag.payload.size());
  for (size_t i = 0; i < bag.payload.size(); ++i) {
    EXPECT_EQ(read->payload[i].path, bag.payload[i].path);
    EXPECT_EQ(read->payload[i].bytes, bag.payload[i].bytes) << bag.payload[i].path;
  }
  ASSERT_EQ(read->info.size(), bag.info.size() + 3);
  EXPECT_TRUE(std::equal(bag.info.begin(), bag.info.end(), read->info.begin()));
  EXPECT_EQ(find_bag_info(read->info, "bagging-date"), "2026-12-25");
  EXPECT_EQ(find_bag_info(read->info, "Payload-Oxum")->back(), static_cast<char>('0' + bag.payload.size()));
  EXPECT_TRUE(find_bag_info(read->info, "Bag-Software-Agent")->starts_with("MotionWave "));
}

TEST(BagWrite, AnEmptyPayloadIsAValidBag) {
  auto read = read_bag(written_bag("empty", Bag{}));
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_TRUE(read->payload.empty());
  EXPECT_EQ(find_bag_info(read->info, "Payload-Oxum"), "0.0");
}

TEST(BagRead, RefusesAFlippedByteNamingTheFileAndBothDigests) {
  const Bag bag = sample_bag();
  const fs::path dir = written_bag("flipped", bag);
  std::string bytes = bag.payload[0].bytes;  // "100% done.txt"
  ASSERT_EQ(bag.payload[0].path, "100% done.txt");
  bytes[3] ^= 0x01;
  write_text(dir / "data" / bag.payload[0].path, bytes);
  expect_refused(dir, {"data/100%25 done.txt: sha", " is " + hex_digest(EVP_sha256(), bytes),
                       "manifest-sha256.txt says " + hex_digest(EVP_sha256(), bag.payload[0].bytes)});
}

TEST(BagRead, RefusesATruncatedFileByItsDigest) {
  const fs::path dir = written_bag("truncated");
  fs::resize_file(dir / "data/takes/3/a.bvh", 5);
  expect_refused(dir, {"data/takes/3/a.bvh: sha256 is ", "manifest-sha256.txt says"});
}

TEST(BagRead, RefusesAnExtraFileInData) {
  const fs::path dir = written_bag("extra");
  write_text(dir / "data/takes/3/b.bvh", "not listed");
  expect_refused(dir, {"data/takes/3/b.bvh: not listed in manifest-sha256.txt"});
}

TEST(BagRead, RefusesAMissingFile) {
  const fs::path dir = written_bag("missing");
  fs::remove(dir / "data/with space.txt");
  expect_refused(dir, {"data/with space.txt: listed, but no such file in data/"});
}

TEST(BagRead, RefusesAManifestLineForAMissingFile) {
  const fs::path dir = written_bag("ghost");
  write_text(dir / "manifest-sha512.txt",
             read_text(dir / "manifest-sha512.txt") + hex_digest(EVP_sha512(), "ghost") + "  data/ghost.bvh\n");
  expect_refused(dir, {"manifest-sha512.txt:", "data/ghost.bvh: listed, but no such file in data/"});
}

TEST(BagRead, RefusesAFileListedTwice) {
  const fs::path dir = written_bag("twice");
  const std::string text = read_text(dir / "manifest-sha256.txt");
  write_text(dir / "manifest-sha256.txt", text + text.substr(0, text.find('\n') + 1));
  expect_refused(dir, {"manifest-sha256.txt:", "listed again (first on line 1)"});
}

TEST(BagRead, RefusesABadDigestInTheTagManifest) {
  const fs::path dir = written_bag("tag_digest");
  std::string text = read_text(dir / "tagmanifest-sha256.txt");
  const size_t line = text.find("  bagit.txt\n");
  ASSERT_NE(line, std::string::npos);
  text[line - 1] = text[line - 1] == '0' ? '1' : '0';
  write_text(dir / "tagmanifest-sha256.txt", text);
  expect_refused(dir, {"bagit.txt: sha256 is ", "tagmanifest-sha256.txt says"});
}

TEST(BagRead, RefusesAWrongPayloadOxum) {
  const fs::path dir = written_bag("oxum");
  std::string info = read_text(dir / "bag-info.txt");
  const size_t at = info.find("Payload-Oxum: ");
  info.insert(at + 14, "1");
  write_text(dir / "bag-info.txt", info);
  rewrite_tag_manifest(dir);
  expect_refused(dir, {"bag-info.txt: Payload-Oxum says 1", "the payload is "});
}

TEST(BagRead, RefusesPathsThatEscapeTheBag) {
  const fs::path dir = written_bag("escape");
  const std::string manifest = read_text(dir / "manifest-sha256.txt");
  const std::string digest = hex_digest(EVP_sha256(), "x");
  write_text(dir / "manifest-sha256.txt", manifest + digest + "  data/../bagit.txt\n");
  expect_refused(dir, {"manifest-sha256.txt:", "data/../bagit.txt: unsafe path: has a '..' component"});
  write_text(dir / "manifest-sha256.txt", manifest + digest + "  /etc/passwd\n");
  expect_refused(dir, {"/etc/passwd: unsafe path: is absolute"});
  write_text(dir / "manifest-sha256.txt", manifest + digest + "  bagit.txt\n");
  expect_refused(dir, {"bagit.txt: path is not inside data/"});
  write_text(dir / "manifest-sha256.txt", manifest);
  write_text(dir / "tagmanifest-sha256.txt", read_text(dir / "tagmanifest-sha256.txt") + digest + "  ../x\n");
  expect_refused(dir, {"tagmanifest-sha256.txt:", "../x: unsafe path"});
}

TEST(BagRead, RefusesSymbolicLinks) {
  const fs::path dir = written_bag("links");
  fs::create_symlink("/etc/hostname", dir / "data/link.txt");
  expect_refused(dir, {"data/link.txt: is a symbolic link"});
  fs::remove(dir / "data/link.txt");
  fs::rename(dir / "bagit.txt", dir / "real-bagit.txt");
  fs::create_symlink("real-bagit.txt", dir / "bagit.txt");
  expect_refused(dir, {"bagit.txt: is a symbolic link"});
}

TEST(BagRead, RefusesAMissingBagitTxtAndAWrongVersion) {
  const fs::path dir = written_bag("bagit_txt");
  fs::remove(dir / "bagit.txt");
  expect_refused(dir, {"bagit.txt: is missing"});
  write_text(dir / "bagit.txt", "BagIt-Version: 0.97\nTag-File-Character-Encoding: UTF-8\n");
  expect_refused(dir, {"bagit.txt: BagIt-Version is '0.97', only 1.0 is read"});
  write_text(dir / "bagit.txt", "BagIt-Version: 1.0\nTag-File-Character-Encoding: ISO-8859-1\n");
  expect_refused(dir, {"bagit.txt: Tag-File-Character-Encoding is 'ISO-8859-1'"});
  write_text(dir / "bagit.txt",
             "\xEF\xBB\xBF"
             "BagIt-Version: 1.0\nTag-File-Character-Encoding: UTF-8\n");
  expect_refused(dir, {"bagit.txt: begins with a byte order mark"});
}

TEST(BagRead, RefusesMalformedManifestLinesAndUnknownAlgorithms) {
  const fs::path dir = written_bag("malformed");
  const std::string manifest = read_text(dir / "manifest-sha256.txt");
  write_text(dir / "manifest-sha256.txt", manifest + "abc  data/x\n");
  expect_refused(dir, {"manifest-sha256.txt:", ": expected '<64 hexadecimal digits>  <path>'"});
  write_text(dir / "manifest-sha256.txt", manifest + hex_digest(EVP_sha256(), "") + "  data/50%off\n");
  expect_refused(dir, {"a '%' that is not %25, %0D or %0A"});
  write_text(dir / "manifest-sha256.txt", manifest);
  write_text(dir / "manifest-crc32.txt", "");
  expect_refused(dir, {"manifest-crc32.txt: unsupported algorithm 'crc32'"});
  fs::remove(dir / "manifest-crc32.txt");
  fs::remove(dir / "manifest-sha256.txt");
  fs::remove(dir / "manifest-sha512.txt");
  expect_refused(dir, {"no payload manifest"});
}

TEST(BagRead, RefusesATagFileOverItsLimitNamingIt) {
  const fs::path dir = written_bag("big_info");
  write_text(dir / "bag-info.txt", "Note: " + std::string(kMaxBagTagFileBytes, 'x') + "\n");
  expect_refused(dir, {"bag-info.txt: is ", "over the 1 MiB limit for a tag file"});
}

TEST(BagRead, ReadsCrlfLineEndingsAndContinuedBagInfoValues) {
  const fs::path dir = written_bag("crlf", Bag{{}, {{"a.txt", "A"}}});
  for (const char* name : {"bagit.txt", "manifest-sha256.txt", "manifest-sha512.txt"}) {
    std::string text = read_text(dir / name);
    std::string crlf;
    for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    write_text(dir / name, crlf);
  }
  write_text(dir / "bag-info.txt",
             "External-Description: a value folded\r\n   over two lines\r\n\tand a third\r\n"
             "Payload-Oxum: 1.1\r\nContact-Name: Nagasawa\r\n");
  rewrite_tag_manifest(dir);
  auto bag = read_bag(dir);
  ASSERT_TRUE(bag.ok()) << bag.error().message;
  EXPECT_EQ(bag->info, (BagInfo{{"External-Description", "a value folded over two lines and a third"},
                                {"Payload-Oxum", "1.1"},
                                {"Contact-Name", "Nagasawa"}}));
  ASSERT_EQ(bag->payload.size(), 1u);
  EXPECT_EQ(bag->payload[0].bytes, "A");
}

TEST(BagWrite, RefusesAnExistingNonEmptyFolderButTakesAnEmptyOne) {
  const fs::path parent = mw::testing::scratch_dir("existing");
  fs::create_directories(parent / "full");
  write_text(parent / "full/keep.txt", "mine");
  const Status refused = write_bag(parent / "full", sample_bag(), "2026-12-25");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().kind, ErrorKind::Conflict);
  EXPECT_NE(refused.error().message.find("exists and is not an empty folder"), std::string::npos);
  EXPECT_EQ(entries_of(parent / "full"), std::vector<std::string>{"keep.txt"});
  fs::create_directories(parent / "empty");
  const Status written = write_bag(parent / "empty/", sample_bag(), "2026-12-25");
  ASSERT_TRUE(written.ok()) << written.error().message;
  EXPECT_TRUE(read_bag(parent / "empty").ok());
  EXPECT_EQ(entries_of(parent), (std::vector<std::string>{"empty", "full"}));
}

TEST(BagWrite, RefusesUnsafePathsAndWritesNothing) {
  const fs::path parent = mw::testing::scratch_dir("unsafe");
  const std::vector<std::pair<std::string, std::string>> cases = {{"../escape.bvh", "has a '..' component"},
                                                                  {"takes/../../x", "has a '..' component"},
                                                                  {"/etc/passwd", "is absolute"},
                                                                  {"a//b", "has an empty component"},
                                                                  {"a/", "has an empty component"},
                                                                  {"", "is empty"},
                                                                  {"a/./b", "has a '.' component"},
                                                                  {"a\\b", "has a backslash"},
                                                                  {"bad\xFF.bvh", "is not UTF-8"},
                                                                  {std::string("nul\0.bvh", 8), "has a NUL byte"}};
  for (const auto& [path, reason] : cases) {
    const Status refused = write_bag(parent / "bag", Bag{{}, {{"ok.txt", "x"}, {path, "y"}}}, "2026-12-25");
    ASSERT_FALSE(refused.ok()) << path;
    EXPECT_EQ(refused.error().kind, ErrorKind::Invalid);
    EXPECT_NE(refused.error().message.find("unsafe path: " + reason), std::string::npos) << refused.error().message;
  }
  const Status twice = write_bag(parent / "bag", Bag{{}, {{"a.txt", "x"}, {"a.txt", "y"}}}, "2026-12-25");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message.find("data/a.txt: given twice"), std::string::npos);
  const Status both = write_bag(parent / "bag", Bag{{}, {{"a", "x"}, {"a/b", "y"}}}, "2026-12-25");
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.error().message.find("data/a: both a file and the folder of data/a/b"), std::string::npos);
  EXPECT_TRUE(entries_of(parent).empty());
}

TEST(BagWrite, RefusesBadInfoAndDates) {
  const fs::path parent = mw::testing::scratch_dir("bad_info");
  const auto refusal = [&](const BagInfo& info, std::string_view date) {
    const Status status = write_bag(parent / "bag", Bag{info, {{"a.txt", "x"}}}, date);
    return status.ok() ? std::string() : status.error().message;
  };
  EXPECT_NE(refusal({{"Payload-Oxum", "1.1"}}, "2026-12-25").find("write_bag writes it itself"), std::string::npos);
  EXPECT_NE(refusal({{"Note", "two\nlines"}}, "2026-12-25").find("the value has a line break"), std::string::npos);
  EXPECT_NE(refusal({{"A: B", "x"}}, "2026-12-25").find("has no ':'"), std::string::npos);
  EXPECT_NE(refusal({{" Lead", "x"}}, "2026-12-25").find("white space"), std::string::npos);
  EXPECT_NE(refusal({}, "2026-02-30").find("Bagging-Date '2026-02-30' is not a date"), std::string::npos);
  EXPECT_NE(refusal({}, "25/12/2026").find("is not a date"), std::string::npos);
  EXPECT_NE(refusal({}, "2026--1-01").find("is not a date"), std::string::npos);
  EXPECT_TRUE(entries_of(parent).empty());
}

TEST(BagWrite, LeavesNothingBehindWhenAWriteFailsHalfWay) {
  const fs::path parent = mw::testing::scratch_dir("half_way");
  // A name longer than any file system takes: the first files are written into the staging folder, then this fails.
  const Bag bag{{}, {{"a.txt", "first"}, {"b/" + std::string(300, 'n') + ".bvh", "too long a name"}}};
  const Status failed = write_bag(parent / "bag", bag, "2026-12-25");
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message.find("bag " + (parent / "bag").string() + ": "), std::string::npos)
      << failed.error().message;
  EXPECT_TRUE(entries_of(parent).empty()) << entries_of(parent).front();
}

TEST(BagPaths, PercentEncodingOfManifestPathsRoundTrips) {
  EXPECT_EQ(encode_manifest_path("a%b\rc\nd e"), "a%25b%0Dc%0Ad e");
  EXPECT_EQ(decode_manifest_path("a%25b%0dc%0Ad e"), "a%b\rc\nd e");
  EXPECT_EQ(decode_manifest_path("a%41"), std::nullopt);
  EXPECT_EQ(decode_manifest_path("a%2"), std::nullopt);
  EXPECT_EQ(decode_manifest_path("%2525"), "%25");
}

// tests/cli/bag_check.sh BAG: its exit status, its output in `output`.
int run_check_script(const fs::path& bag, std::string& output) {
  const fs::path out = bag.parent_path() / "check.out";
  const std::string command =
      "bash '" + std::string(MW_TESTS_DIR) + "/cli/bag_check.sh' '" + bag.string() + "' >'" + out.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  output = read_text(out);
  fs::remove(out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool has_bash() { return std::system("command -v bash >/dev/null 2>&1") == 0; }

TEST(BagScript, AcceptsABagWriteBagWrote) {
  if (!has_bash()) GTEST_SKIP() << "no bash";
  const fs::path dir = written_bag("script_valid");
  std::string output;
  EXPECT_EQ(run_check_script(dir, output), 0) << output;
  EXPECT_EQ(output, "bag " + dir.string() + ": valid\n");
}

TEST(BagScript, FailsOnAChangedByteAnAddedOrRemovedFileAndAWrongOxum) {
  if (!has_bash()) GTEST_SKIP() << "no bash";
  const std::vector<std::pair<std::string, std::function<void(const fs::path&)>>> damages = {
      {"a changed byte", [](const fs::path& dir) { write_text(dir / "data/takes/3/a.bvh", "HIERARCHY\nROOT Hipz\n"); }},
      {"a file added", [](const fs::path& dir) { write_text(dir / "data/takes/3/new.bvh", "new"); }},
      {"a file removed", [](const fs::path& dir) { fs::remove(dir / "data/binary.bin"); }},
      {"a wrong Payload-Oxum",
       [](const fs::path& dir) {
         std::string info = read_text(dir / "bag-info.txt");
         info.insert(info.find("Payload-Oxum: ") + 14, "9");
         write_text(dir / "bag-info.txt", info);
         rewrite_tag_manifest(dir);
       }},
  };
  for (size_t i = 0; i < damages.size(); ++i) {
    const auto& [what, damage] = damages[i];
    const fs::path dir = written_bag("script_" + std::to_string(i));
    damage(dir);
    std::string output;
    EXPECT_EQ(run_check_script(dir, output), 1) << what << "\n" << output;
    EXPECT_EQ(output.find(": valid"), std::string::npos) << what << "\n" << output;
    EXPECT_FALSE(read_bag(dir).ok()) << what;
  }
}

}  // namespace
}  // namespace mw

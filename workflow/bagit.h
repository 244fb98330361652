// BagIt bags (RFC 8493, version 1.0): a folder that carries its payload with the digests to prove it whole, the
// archive's exchange format for handing takes to another archive. write_bag makes one (SHA-256 and SHA-512
// payload manifests, a SHA-256 tag manifest); read_bag validates any bag completely and returns its payload.
// tests/cli/bag_check.sh checks what write_bag writes with coreutils only, independently of this code.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motion/result.h"

namespace mw {

// One payload file: `path` is relative to data/, '/'-separated, no "." or ".." component, no leading '/', no
// empty component, no NUL or backslash (a Windows reader would take it for a separator), valid UTF-8.
struct BagFile {
  std::string path;
  std::string bytes;
};

// bag-info.txt's labels and values, in file order; a label may repeat.
using BagInfo = std::vector<std::pair<std::string, std::string>>;

struct Bag {
  BagInfo info;
  std::vector<BagFile> payload;  // sorted by path (byte order)
};

// Limits read_bag keeps, so a hostile bag cannot exhaust memory: each is named in the refusal.
inline constexpr uint64_t kMaxBagTagFileBytes = uint64_t{1} << 20;      // bagit.txt, bag-info.txt, other tag files
inline constexpr uint64_t kMaxBagManifestBytes = uint64_t{64} << 20;    // one manifest or tag manifest
inline constexpr uint64_t kMaxBagPayloadFileBytes = uint64_t{1} << 30;  // one payload file (as an original)
inline constexpr uint64_t kMaxBagPayloadBytes = uint64_t{4} << 30;      // the whole payload
inline constexpr uint64_t kMaxBagPayloadFiles = 1'000'000;

// Whether `path` may name a payload file (BagFile's rules); when not, why not ("has a '..' component").
std::optional<std::string> unsafe_bag_path_reason(std::string_view path);

// A manifest path with '%', CR and LF percent-encoded (%25, %0D, %0A; RFC 8493 2.1.3), and back. Decoding refuses
// any other '%' sequence (a literal '%' must have been encoded), returning nullopt.
std::string encode_manifest_path(std::string_view path);
std::optional<std::string> decode_manifest_path(std::string_view encoded);

// The value of the first bag-info element labelled `label` (labels compare case-insensitively), or nullopt.
std::optional<std::string> find_bag_info(const BagInfo& info, std::string_view label);

// Writes a complete bag at `dir`, which must not exist or be an empty directory: bagit.txt exactly
// "BagIt-Version: 1.0\nTag-File-Character-Encoding: UTF-8\n"; data/ with every payload file; bag-info.txt with
// `info` and then Bagging-Date (`bagging_date`, YYYY-MM-DD), Payload-Oxum and Bag-Software-Agent;
// manifest-sha256.txt and manifest-sha512.txt ("<hex>  data/<path>\n" per file, sorted by path);
// tagmanifest-sha256.txt over bagit.txt, bag-info.txt and both manifests. Everything is written into a sibling
// temporary folder, fsync'ed and renamed onto `dir` last, so a failed or interrupted write leaves no partial bag.
// Refuses (Invalid) an unsafe or repeated payload path, a path that is both a file and a folder, a label that
// is empty, has ':', CR or LF or surrounding white space, a value with CR or LF, text that is not UTF-8, the
// three labels write_bag writes itself, a malformed date; (Conflict) a `dir` that is not an empty directory.
Status write_bag(const std::filesystem::path& dir, const Bag& bag, std::string_view bagging_date);

// Reads and validates a bag completely (RFC 8493 section 3, complete and valid): bagit.txt present, exactly two
// lines, version 1.0 and UTF-8, no byte order mark; at least one payload manifest (sha256, sha512, sha384, sha224,
// sha1 or md5) and every manifest line well formed with a safe path inside data/; every file under data/ listed
// in every payload manifest exactly once, nothing listed that is not there; every digest right; Payload-Oxum,
// when present, equal to the payload; every tag manifest line's file present and its digest right; no symbolic
// link, device or FIFO anywhere it looks. Reads LF, CRLF or CR line endings and folded bag-info values (the
// continuation's leading white space replaced by one space). fetch.txt is not fetched: its files must be present.
// On failure an Error of kind Invalid naming the bag, the file and what is wrong:
// "bag /x: data/takes/3/a.bvh: sha256 is ab12..., manifest-sha256.txt says cd34...".
Result<Bag> read_bag(const std::filesystem::path& dir);

}  // namespace mw

// `motionwave export take ID --format original`: the bytes the take was read from, exactly. With `--out DIR/`
// (a folder, or a path ending in '/'; a missing last folder is created) every file is written under its own name:
// an AMC take's .amc and its .asf. A single --out file may have any name (x.bin, a name without extension) except
// one whose extension names another file: another export format (.bvh, .glb) or one of the take's companion files,
// so `--out x.asf` for an AMC take is refused rather than an .amc written under an ASF's name.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mw::cli {

struct Context;

// True when `out` names a folder for every original file: an existing directory, or a path ending in '/'.
bool names_a_folder(const std::filesystem::path& out);

// Writes every original file of the take into `folder` through the one output writer; all are opened and written
// before any is published. A missing `folder` is created (one level: its parent must exist), after the take's
// files are read, and removed again if the export then fails. Returns the exit status.
int export_original_files(const Context& context, int64_t take_id, const std::filesystem::path& folder, bool force);

// For a single-file --out: refuses (one line, returns false) an extension, other than the original's, that names
// another export format (.bvh, .glb) or one of the take's companion files.
bool check_single_original_out(const Context& context, int64_t take_id, const std::string& source_name,
                               const std::vector<std::string>& companions, const std::filesystem::path& out);

}  // namespace mw::cli

#include "cli/export_original.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "db/library.h"
#include "motion/result.h"
#include "motion/text_scan.h"

namespace mw::cli {
namespace {

std::string lower_extension_of(const std::string& name) { return lower_extension(std::filesystem::path(name)); }

// A stored name as a plain file name: never a path that leaves the folder.
std::optional<std::string> plain_file_name(const std::string& stored) {
  const std::string name = std::filesystem::path(stored).filename().string();
  if (name.empty() || name == "." || name == "..") return std::nullopt;
  return name;
}

std::string list_names(const std::string& first, const std::vector<std::string>& others) {
  std::string list = first;
  for (size_t i = 0; i < others.size(); ++i) list += (i + 1 == others.size() ? " and " : ", ") + others[i];
  return list;
}

}  // namespace

bool names_a_folder(const std::filesystem::path& out) {
  const std::string text = out.string();
  if (!text.empty() && text.back() == '/') return true;
  std::error_code ignored;
  return std::filesystem::is_directory(out, ignored);
}

bool check_single_original_out(const Context& context, int64_t take_id, const std::string& source_name,
                               const std::vector<std::string>& companions, const std::filesystem::path& out) {
  const std::string extension = lower_extension_of(out.string());
  if (out == "-" || extension == lower_extension_of(source_name)) return true;
  // Any name is the user's to choose (x.bin, a dated name without extension); only one that says the file is
  // something else would mislead: a .bvh or .glb that is not one, or the name of the take's other file.
  const bool other_export_format = extension == ".bvh" || extension == ".glb";
  const bool a_companions = std::any_of(companions.begin(), companions.end(), [&](const std::string& companion) {
    return extension == lower_extension_of(companion);
  });
  if (!other_export_format && !a_companions) return true;
  context.error("export take " + std::to_string(take_id) + " --format original: the take was read from " +
                list_names(source_name, companions) + "; --out " + out.string() + " names another format" +
                (companions.empty() ? "" : ": give a folder (--out DIR/) to write every file under its own name"));
  return false;
}

// The folder a --out DIR/ names, made if missing and removed again unless kept: a failed export leaves no folder
// it made. Declared before the outputs, it is removed after their temporaries are.
class MadeFolder {
 public:
  MadeFolder() = default;
  MadeFolder(const MadeFolder&) = delete;
  MadeFolder& operator=(const MadeFolder&) = delete;
  ~MadeFolder() {
    std::error_code ignored;
    if (!made_.empty()) std::filesystem::remove(made_, ignored);  // only if empty: never a file it holds
  }
  // Makes `folder` when it does not exist (one level: a mistyped parent is an error, not a new tree).
  Status ensure(const std::filesystem::path& folder) {
    std::error_code error;
    if (std::filesystem::is_directory(folder, error)) return {};
    // "out/" has the path "out/" whose parent is "out"; the folder's own parent is that of "out".
    const std::filesystem::path plain = folder.has_filename() ? folder : folder.parent_path();
    const std::filesystem::path parent = plain.has_parent_path() ? plain.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(parent, error)) {
      return Error{"the folder " + folder.string() + " cannot be made: " + parent.string() +
                   " is not an existing folder (only the last folder is created)"};
    }
    if (!std::filesystem::create_directory(plain, error) || error) {
      return Error{"cannot make the folder " + folder.string() + ": " +
                   (error ? error.message() : std::string("something else has that name"))};
    }
    made_ = plain;
    return {};
  }
  void keep() { made_.clear(); }

 private:
  std::filesystem::path made_;
};

int export_original_files(const Context& context, int64_t take_id, const std::filesystem::path& folder, bool force) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto take = library->get_take(take_id);
  if (!take) {
    context.error(take.error().message);
    return kExitFailure;
  }
  auto primary = library->original_bytes(take_id);
  if (!primary) {
    context.error(primary.error().message);
    return kExitFailure;
  }
  auto companions = library->companion_files(take_id);
  if (!companions) {
    context.error(companions.error().message);
    return kExitFailure;
  }
  std::vector<StoredFile> files{{take->source_name, std::move(*primary)}};
  for (StoredFile& file : *companions) files.push_back(std::move(file));
  MadeFolder made;
  if (Status status = made.ensure(folder); !status) {
    context.error("export take " + std::to_string(take_id) + ": " + status.error().message);
    return kExitFailure;
  }
  // Every output is opened and written first: a refused name leaves none of them behind.
  std::vector<OutputFile> outputs;
  nlohmann::ordered_json written = nlohmann::ordered_json::array();
  for (const StoredFile& file : files) {
    const auto name = plain_file_name(file.name);
    if (!name) {
      context.error("take " + std::to_string(take_id) + ": a stored file has no usable name ('" + file.name + "')");
      return kExitFailure;
    }
    auto output = OutputFile::open(context, folder / *name, force);
    if (!output) {
      context.error(output.error().message);
      return kExitFailure;
    }
    if (Status status = output->write(file.bytes); !status) {
      context.error(status.error().message);
      return kExitFailure;
    }
    outputs.push_back(std::move(*output));
    written.push_back({{"file", (folder / *name).string()}, {"bytes", file.bytes.size()}});
  }
  for (OutputFile& output : outputs) {
    if (Status status = output.commit(); !status) {
      context.error(status.error().message);
      return kExitFailure;  // a folder it made keeps the files already published, so it stays
    }
    made.keep();
  }
  if (context.json) {
    context.print_json({{"take", take_id}, {"out", folder.string()}, {"format", "original"}, {"files", written}});
  } else {
    for (const auto& file : written) {
      *context.out << "Wrote take " << take_id << "'s original " << file["file"].get<std::string>() << " ("
                   << file["bytes"].get<size_t>() << " bytes)\n";
    }
  }
  return kExitOk;
}

}  // namespace mw::cli

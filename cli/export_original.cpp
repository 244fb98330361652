#include "cli/export_original.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "db/library.h"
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
  if (out == "-" || lower_extension_of(out.string()) == lower_extension_of(source_name)) return true;
  context.error("export take " + std::to_string(take_id) + " --format original: the take was read from " +
                list_names(source_name, companions) + "; --out " + out.string() + " names another format" +
                (companions.empty() ? "" : ": give a folder (--out DIR/) to write every file under its own name"));
  return false;
}

int export_original_files(const Context& context, int64_t take_id, const std::filesystem::path& folder, bool force) {
  std::error_code ignored;
  if (!std::filesystem::is_directory(folder, ignored)) {
    context.error("export take " + std::to_string(take_id) + ": the folder " + folder.string() +
                  " does not exist; create it first");
    return kExitFailure;
  }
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
      return kExitFailure;
    }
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

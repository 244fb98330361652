// `motionwave export catalogue`: the catalogue in Dublin Core XML, as JSON, or as an import manifest
// (workflow/catalogue_export.h; docs/archival.md).
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "motion/utc_time.h"
#include "workflow/bag_export.h"
#include "workflow/catalogue_export.h"

namespace mw::cli {

int export_catalogue(const Context& context, const std::string& format, const std::filesystem::path& out, bool force,
                     const std::string& publisher) {
  auto output = OutputFile::open(context, out, force);
  if (!output) {
    context.error(output.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  const auto text = format == "csv"    ? workflow::catalogue_csv(*library)
                    : format == "json" ? workflow::catalogue_json(*library)
                                       : workflow::catalogue_dc_xml(*library, workflow::DcOptions{publisher});
  if (!text) {
    context.error("export catalogue: " + text.error().message);
    return kExitFailure;
  }
  if (Status status = output->write(*text); !status || !(status = output->commit())) {
    context.error(status.error().message);
    return kExitFailure;
  }
  if (!output->to_stdout()) {
    *context.out << "Wrote the catalogue (" << format << ", " << text->size() << " bytes) to " << output->name()
                 << '\n';
  }
  return kExitOk;
}

namespace {

// "take 3", "dance 2", "composition 1", or --all; nullopt (and a message) otherwise.
std::optional<workflow::BagSelection> bag_selection(const Context& context, const std::vector<std::string>& what,
                                                    bool all) {
  using Kind = workflow::BagSelection::Kind;
  if (all && what.empty()) return workflow::BagSelection{Kind::All, 0};
  if (!all && what.size() == 2) {
    const auto id = parse_id(what[1]);
    const std::string& kind = what[0];
    if (id && (kind == "take" || kind == "dance" || kind == "composition")) {
      return workflow::BagSelection{kind == "take"    ? Kind::Take
                                    : kind == "dance" ? Kind::Dance
                                                      : Kind::Composition,
                                    *id};
    }
  }
  context.error(
      "export bag: name what goes in it: take ID, dance ID, composition ID, or --all (e.g. export bag "
      "dance 2 --out bags/bolero)");
  return std::nullopt;
}

}  // namespace

int export_bag(const Context& context, const std::vector<std::string>& what, bool all, const std::filesystem::path& out,
               const std::string& publisher) {
  const auto selection = bag_selection(context, what, all);
  if (!selection) return kExitUsage;
  if (out.empty() || out == "-") {
    context.error("export bag: --out names the bag's new folder");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto bag = workflow::make_library_bag(*library, *selection, workflow::DcOptions{publisher});
  if (!bag) {
    context.error("export bag: " + bag.error().message);
    return kExitFailure;
  }
  if (Status written = write_bag(out, *bag, utc_now("%Y-%m-%d")); !written) {
    context.error("export bag: " + written.error().message);
    return kExitFailure;
  }
  size_t bytes = 0;
  for (const BagFile& file : bag->payload) bytes += file.bytes.size();
  if (context.json) {
    context.print_json({{"bag", out.string()}, {"files", bag->payload.size()}, {"bytes", bytes}});
  } else {
    *context.out << "Wrote bag " << out.string() << " (" << bag->payload.size() << " payload files, " << bytes
                 << " bytes; RFC 8493 BagIt 1.0, SHA-256 and SHA-512 manifests)\n";
  }
  return kExitOk;
}

int import_bag(const Context& context, const std::filesystem::path& dir) {
  // The bag is validated completely before the library is opened: a bag that does not validate changes nothing.
  auto bag = read_bag(dir);
  if (!bag) {
    context.error("import bag: " + bag.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto restored = workflow::restore_library_bag(*library, *bag);
  if (!restored) {
    context.error("import bag " + dir.string() + ": " + restored.error().message + "; nothing was imported");
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{"bag", dir.string()},
                        {"takes", restored->takes},
                        {"takes_already_there", restored->skipped_takes},
                        {"clips", restored->clips},
                        {"scores", restored->scores},
                        {"compositions", restored->compositions},
                        {"restored", restored->lines}});
    return kExitOk;
  }
  for (const std::string& line : restored->lines) *context.out << line << '\n';
  *context.out << "Restored bag " << dir.string() << ": " << restored->takes << " takes (" << restored->skipped_takes
               << " already there), " << restored->clips << " clips, " << restored->scores << " scores, "
               << restored->compositions << " compositions\n";
  return kExitOk;
}

}  // namespace mw::cli

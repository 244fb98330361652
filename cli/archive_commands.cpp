// `motionwave delete take|clip|score|composition ID [--cascade]` and `motionwave edit take|clip ID ...`: correcting
// mistakes in the archive. The rules (what refers to what, one transaction each) are in db/library_delete.cpp and
// db/library_edit.cpp; this file parses and prints.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <span>

#include "cli/commands.h"
#include "cli/context.h"

namespace mw::cli {
namespace {

struct DeleteOptions {
  std::string kind;
  std::string id;
  bool cascade = false;
};

struct EditOptions {
  std::string kind;
  std::string id;
  std::string dance, date, place, licence, notes, label;
  std::string title, genre, choreographer, tradition;
  std::vector<std::string> performers, tags, untags, sets, unsets;
  CLI::Option *dance_option = nullptr, *date_option = nullptr, *place_option = nullptr;
  CLI::Option *licence_option = nullptr, *notes_option = nullptr, *performer_option = nullptr;
  CLI::Option *label_option = nullptr, *title_option = nullptr, *genre_option = nullptr;
  CLI::Option *choreographer_option = nullptr, *tradition_option = nullptr;
};

Result<Deletion> delete_record(Library& library, const std::string& kind, int64_t id, bool cascade) {
  if (kind == "take") return library.delete_take(id, cascade);
  if (kind == "clip") return library.delete_clip(id, cascade);
  if (kind == "score") return library.delete_score(id);
  if (kind == "dance") return library.delete_dance(id);
  return library.delete_composition(id);
}

int run_delete(const Context& context, const DeleteOptions& options) {
  const auto id = parse_id(options.id);
  if (!id) {
    context.error("delete " + options.kind + ": '" + options.id + "' is not an id (a positive whole number)");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto deletion = delete_record(*library, options.kind, *id, options.cascade);
  if (!deletion) {
    const bool referenced = deletion.error().kind == ErrorKind::Referenced && options.kind != "dance";
    context.error("delete " + options.kind + " " + options.id + ": " + deletion.error().message +
                  (referenced ? "; --cascade deletes them with it, listing each" : ""));
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{"deleted", {{"kind", options.kind}, {"id", *id}}},
                        {"removed", deletion->removed},
                        {"notes", deletion->notes}});
    return kExitOk;
  }
  std::ostream& out = *context.out;
  for (const std::string& line : deletion->removed) out << "removed " << line << '\n';
  for (const std::string& note : deletion->notes) out << "kept: " << note << '\n';
  out << "deleted " << options.kind << ' ' << *id << '\n';
  return kExitOk;
}

std::optional<std::string> given(const CLI::Option* option, const std::string& value) {
  return option && option->count() > 0 ? std::optional<std::string>(value) : std::nullopt;
}

// "--set NAME=VALUE" values as fields; a value without '=' is refused naming it.
Result<std::vector<RecordField>> parse_set_fields(const std::vector<std::string>& sets) {
  std::vector<RecordField> fields;
  for (const std::string& set : sets) {
    const size_t equals = set.find('=');
    if (equals == std::string::npos || equals == 0) {
      return Error{"--set " + set + ": expected NAME=VALUE (music_title=Bolero)", ErrorKind::Invalid};
    }
    fields.push_back({set.substr(0, equals), set.substr(equals + 1)});
  }
  return fields;
}

Result<std::vector<std::string>> edit_dance(Library& library, int64_t id, const EditOptions& options) {
  DanceEdit edit;
  edit.title = given(options.title_option, options.title);
  edit.genre = given(options.genre_option, options.genre);
  edit.choreographer = given(options.choreographer_option, options.choreographer);
  edit.tradition = given(options.tradition_option, options.tradition);
  edit.notes = given(options.notes_option, options.notes);
  edit.add_tags = options.tags;
  edit.remove_tags = options.untags;
  MW_ASSIGN_OR_RETURN(edit.set_fields, parse_set_fields(options.sets));
  edit.unset_fields = options.unsets;
  return library.edit_dance(id, edit);
}

Result<std::vector<std::string>> edit_take(Library& library, int64_t id, const EditOptions& options) {
  TakeEdit edit;
  edit.dance = given(options.dance_option, options.dance);
  edit.date = given(options.date_option, options.date);
  edit.place = given(options.place_option, options.place);
  edit.licence = given(options.licence_option, options.licence);
  edit.notes = given(options.notes_option, options.notes);
  if (options.performer_option && options.performer_option->count() > 0) edit.performers = options.performers;
  edit.add_tags = options.tags;
  edit.remove_tags = options.untags;
  MW_ASSIGN_OR_RETURN(edit.set_fields, parse_set_fields(options.sets));
  edit.unset_fields = options.unsets;
  return library.edit_take(id, edit);
}

Result<std::vector<std::string>> edit_clip(Library& library, int64_t id, const EditOptions& options) {
  ClipEdit edit;
  edit.label = given(options.label_option, options.label);
  edit.notes = given(options.notes_option, options.notes);
  edit.add_tags = options.tags;
  edit.remove_tags = options.untags;
  return library.edit_clip(id, edit);
}

// The flag given that does not apply to `kind` ("--place" for a clip), or empty.
std::string misplaced_flag(const EditOptions& options) {
  const CLI::Option* take_only[] = {options.dance_option, options.performer_option, options.date_option,
                                    options.place_option, options.licence_option};
  const CLI::Option* dance_only[] = {options.title_option, options.genre_option, options.choreographer_option,
                                     options.tradition_option};
  const auto first_given = [](std::span<const CLI::Option* const> list) -> std::string {
    for (const CLI::Option* option : list) {
      if (option && option->count() > 0) return option->get_name();
    }
    return {};
  };
  const bool label = options.label_option && options.label_option->count() > 0;
  std::string flag;
  if (options.kind != "take") flag = first_given(take_only);
  if (flag.empty() && options.kind != "dance") flag = first_given(dance_only);
  if (flag.empty() && options.kind != "clip" && label) flag = options.label_option->get_name();
  if (flag.empty() && options.kind == "clip" && !(options.sets.empty() && options.unsets.empty())) {
    flag = options.sets.empty() ? "--unset" : "--set";
  }
  return flag;
}

// Which kinds a flag applies to, for the message about one given to another kind.
std::string kinds_of_flag(const std::string& flag) {
  if (flag == "--label") return "clips";
  if (flag == "--title" || flag == "--genre" || flag == "--choreographer" || flag == "--tradition") return "dances";
  if (flag == "--set" || flag == "--unset") return "dances and takes";
  return "takes";
}

int run_edit(const Context& context, const EditOptions& options) {
  const auto id = parse_id(options.id);
  if (!id) {
    context.error("edit " + options.kind + ": '" + options.id + "' is not a " + options.kind +
                  " id (a positive whole number)");
    return kExitUsage;
  }
  if (const std::string flag = misplaced_flag(options); !flag.empty()) {
    context.error("edit " + options.kind + ": " + flag + " applies to " + kinds_of_flag(flag) + " only");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto changes = options.kind == "clip"    ? edit_clip(*library, *id, options)
                 : options.kind == "dance" ? edit_dance(*library, *id, options)
                                           : edit_take(*library, *id, options);
  if (!changes) {
    context.error("edit " + options.kind + " " + options.id + ": " + changes.error().message);
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{options.kind, *id}, {"changes", *changes}});
    return kExitOk;
  }
  std::ostream& out = *context.out;
  for (const std::string& change : *changes) out << options.kind << ' ' << *id << ": " << change << '\n';
  if (changes->empty()) out << options.kind << ' ' << *id << ": nothing changed\n";
  return kExitOk;
}

}  // namespace

void add_delete_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<DeleteOptions>();
  CLI::App* remove =
      app.add_subcommand("delete", "Delete a take, clip, score, composition or dance (refused while used)");
  remove->add_option("kind", options->kind, "What to delete: take, clip, score, composition or dance")
      ->required()
      ->check(CLI::IsMember({"take", "clip", "score", "composition", "dance"}));
  remove->add_option("id", options->id, "Its id (see 'motionwave list')")->required();
  remove->add_flag("--cascade", options->cascade, "Delete what refers to it too, listing each row that goes");
  remove->footer(
      "One transaction. A take with clips, scores or compositions that use it, and a clip with a score or named by a\n"
      "composition saved without a pin, are refused (the message says what refers to them) unless --cascade. A\n"
      "pinned composition does not need the clip it named: it keeps its pin and still exports the same. A take's\n"
      "original files go with it; nothing else is ever changed in place. Deleted ids are never handed out again.\n"
      "A dance can be deleted only once no take is of it (a mistyped title left behind by 'edit take --dance').\n"
      "Examples:\n"
      "  motionwave delete composition 2\n"
      "  motionwave delete clip 14\n"
      "  motionwave delete take 3 --cascade\n"
      "  motionwave delete dance 4\n"
      "  motionwave delete score 5 --json");
  commands.push_back({remove, [&context, options] { return run_delete(context, *options); }});
}

void add_edit_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<EditOptions>();
  CLI::App* edit = app.add_subcommand(
      "edit", "Correct a dance's, take's or clip's catalogue fields (never files, frames or motion)");
  edit->add_option("kind", options->kind, "What to edit: dance, take or clip")
      ->required()
      ->check(CLI::IsMember({"dance", "take", "clip"}));
  edit->add_option("id", options->id, "The dance's, take's or clip's id")->required();
  options->title_option = edit->add_option("--title", options->title, "The dance's title (dances only)");
  options->genre_option = edit->add_option("--genre", options->genre, "The dance's genre (dances only)");
  options->choreographer_option =
      edit->add_option("--choreographer", options->choreographer, "The dance's choreographer(s) (dances only)");
  options->tradition_option =
      edit->add_option("--tradition", options->tradition, "The dance's tradition or school (dances only)");
  options->dance_option =
      edit->add_option("--dance", options->dance, "The dance's title (found or created); '' for none");
  options->performer_option = edit->add_option("--performer", options->performers,
                                               "The performers, in credit order (repeat; replaces the list)");
  options->date_option = edit->add_option("--date", options->date, "YYYY, YYYY-MM or YYYY-MM-DD; '' for unknown");
  options->place_option = edit->add_option("--place", options->place, "Where it was captured");
  options->licence_option = edit->add_option("--licence", options->licence, "Licence and provenance");
  options->notes_option = edit->add_option("--notes", options->notes, "Notes about this session or clip");
  options->label_option = edit->add_option("--label", options->label, "The clip's label (clips only)");
  edit->add_option("--tag", options->tags, "Add a tag to the take or clip (repeat for more)");
  edit->add_option("--untag", options->untags, "Remove a tag from the take or clip (repeat for more)");
  edit->add_option("--set", options->sets,
                   "Set an archive or local field, NAME=VALUE (repeat; repeating a NAME gives it several values)")
      ->type_name("NAME=VALUE");
  edit->add_option("--unset", options->unsets, "Remove every value of a field (repeat for more)")->type_name("NAME");
  edit->footer(
      "One transaction; the search index follows. The take's original files, skeleton and motion stay as imported,\n"
      "and a clip's frames as segmented, so compositions that use them export the same. --dance, --performer,\n"
      "--date, --place and --licence are a take's; --title, --genre, --choreographer and --tradition a dance's;\n"
      "--label is a clip's; --notes, --tag and --untag are all three's; --set and --unset a dance's and a take's\n"
      "(the archive fields of docs/archival.md, such as music_title, rights_holder, accession, relation, or the\n"
      "archive's own).\n"
      "Each change is printed as 'field: \"before\" -> \"after\"'.\n"
      "Examples:\n"
      "  motionwave edit take 3 --place \"Leeds, Stage 2\" --date 2024-05-11\n"
      "  motionwave edit take 3 --dance \"Morris: Bean Setting\" --performer \"A. Dancer\" --performer \"B. Dancer\"\n"
      "  motionwave edit take 3 --tag solo --untag rehearsal --json\n"
      "  motionwave edit clip 12 --label \"turn left\" --notes \"checked against the score\" --tag turn\n"
      "  motionwave edit dance 2 --title \"Bean Setting\" --set music_title=\"Bean Setting\" --set production=\"Spring "
      "1998\"\n"
      "  motionwave edit take 3 --set rights_holder=\"Leeds University\" --set relation=\"isVersionOf take:5\"\n"
      "  motionwave edit take 3 --unset accession");
  commands.push_back({edit, [&context, options] { return run_edit(context, *options); }});
}

}  // namespace mw::cli

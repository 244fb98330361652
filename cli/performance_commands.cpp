// `motionwave performance create|list|show|edit|delete` (takes recorded together, one dancer each, with each one's
// start) and `motionwave export performance ID --format glb --body NAME` (one GLB, a figure per dancer). The rules
// are in db/library_performances.cpp and workflow/performance.cpp; this file parses and prints.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/examples.h"
#include "cli/output_file.h"
#include "laban/score_file.h"
#include "workflow/performance.h"

namespace mw::cli {
namespace {

// An offset as given: seconds ("0.5s", "0.5", "500ms"), or frames of the take ("12f"), converted at its rate.
struct OffsetText {
  double value = 0.0;
  bool frames = false;
};

// "take:3" or "3" -> 3.
std::optional<int64_t> parse_take_ref(std::string_view text) {
  if (text.starts_with("take:")) text.remove_prefix(5);
  return parse_id(std::string(text));
}

std::optional<OffsetText> parse_offset_text(std::string_view text) {
  double scale = 1.0;
  bool frames = false;
  if (text.ends_with("ms")) {
    text.remove_suffix(2);
    scale = 0.001;
  } else if (text.ends_with("s")) {
    text.remove_suffix(1);
  } else if (text.ends_with("f")) {
    text.remove_suffix(1);
    frames = true;
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) || value < 0) {
    return std::nullopt;
  }
  return OffsetText{value * scale, frames};
}

struct OffsetOption {
  int64_t take_id = 0;
  OffsetText offset;
};

constexpr const char* kOffsetForm = "TAKE=TIME with TAKE take:ID and TIME 0.5s, 0.5 (seconds), 500ms or 12f (frames)";

// "take:3=0.5s" (or "take:3" alone for --add, at 0 s).
Result<OffsetOption> parse_offset_option(const std::string& option, const std::string& text, bool time_optional) {
  const size_t equals = text.find('=');
  const auto take = parse_take_ref(std::string_view(text).substr(0, equals));
  if (!take || (equals == std::string::npos && !time_optional)) {
    return Error{option + " '" + text + "' is not " + kOffsetForm, ErrorKind::Invalid};
  }
  if (equals == std::string::npos) return OffsetOption{*take, {}};
  const auto offset = parse_offset_text(std::string_view(text).substr(equals + 1));
  if (!offset) return Error{option + " '" + text + "' is not " + kOffsetForm, ErrorKind::Invalid};
  return OffsetOption{*take, *offset};
}

// The member with its offset in seconds (frames at the take's frame rate).
Result<PerformanceMember> member_of(const Library& library, const OffsetOption& given) {
  if (!given.offset.frames) return PerformanceMember{given.take_id, given.offset.value};
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(given.take_id));
  return PerformanceMember{given.take_id, given.offset.value / take.frame_rate};
}

std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g s", seconds);
  return buffer;
}

struct PerformanceOptions {
  std::string ref;  // ID or NAME (show, edit, delete, export)
  std::string name;
  std::string notes;
  std::vector<std::string> takes;
  std::vector<std::string> offsets, adds, removes;
  std::string file;  // score
  CLI::Option *name_option = nullptr, *notes_option = nullptr;
};

int fail(const Context& context, const std::string& command, const Error& error) {
  context.error("performance " + command + ": " + error.message);
  return kExitFailure;
}

// What is wrong with the command line's takes and times, before the library is opened (exit status 2).
std::optional<std::string> usage_problem(const PerformanceOptions& options) {
  for (const std::string& text : options.takes) {
    if (!parse_take_ref(text)) return "'" + text + "' is not a take (take:ID)";
  }
  for (const std::string& text : options.removes) {
    if (!parse_take_ref(text)) return "--remove '" + text + "' is not a take (take:ID)";
  }
  for (const std::string& text : options.adds) {
    if (auto given = parse_offset_option("--add", text, true); !given) return given.error().message;
  }
  for (const std::string& text : options.offsets) {
    if (auto given = parse_offset_option("--offset", text, false); !given) return given.error().message;
  }
  return std::nullopt;
}

// Runs `run` when the command line's takes and times are well formed.
template <class Run>
int checked_run(const Context& context, const std::string& command, const PerformanceOptions& options, Run&& run) {
  if (const auto problem = usage_problem(options)) {
    context.error("performance " + command + ": " + *problem);
    return kExitUsage;
  }
  return run(context, options);
}

// The members create names: each take at 0 s unless an --offset names it.
Result<std::vector<PerformanceMember>> create_members(const Library& library, const PerformanceOptions& options) {
  std::vector<PerformanceMember> members;
  for (const std::string& text : options.takes) {
    const auto take = parse_take_ref(text);
    if (!take) return Error{"'" + text + "' is not a take (take:ID)", ErrorKind::Invalid};
    members.push_back({*take, 0.0});
  }
  for (const std::string& text : options.offsets) {
    MW_ASSIGN_OR_RETURN(const OffsetOption given, parse_offset_option("--offset", text, false));
    auto at = std::find_if(members.begin(), members.end(),
                           [&](const PerformanceMember& m) { return m.take_id == given.take_id; });
    if (at == members.end()) {
      return Error{"--offset names take " + std::to_string(given.take_id) + ", which is not one of the takes given",
                   ErrorKind::Invalid};
    }
    MW_ASSIGN_OR_RETURN(*at, member_of(library, given));
  }
  return members;
}

void print_view(const Context& context, const workflow::PerformanceView& view) {
  if (context.json) return context.print_json(workflow::to_json(view));
  std::ostream& out = *context.out;
  out << "performance " << view.record.id << ": " << view.record.name << '\n';
  if (!view.record.notes.empty()) out << "notes: " << view.record.notes << '\n';
  out << view.dancers.size() << (view.dancers.size() == 1 ? " dancer, " : " dancers, ") << seconds_text(view.duration_s)
      << " (created " << view.record.created_at << ")\n";
  out << "  #  take    offset  frames    fps  duration  score  title; performers\n";
  for (size_t k = 0; k < view.dancers.size(); ++k) {
    const workflow::PerformanceDancer& d = view.dancers[k];
    std::string performers;
    for (const std::string& p : d.take.performers) performers += (performers.empty() ? "" : ", ") + p;
    char line[256];
    std::snprintf(line, sizeof line, "%3zu  %4lld  %8.3fs %7d %6.1f %8.2fs  %-5s  ", k + 1,
                  static_cast<long long>(d.take.id), d.member.offset_s, d.take.frame_count, d.take.frame_rate,
                  d.take.duration_s(), d.has_score ? "yes" : "no");
    out << line << d.title << (performers.empty() ? "" : "; " + performers) << '\n';
  }
}

int run_create(const Context& context, const PerformanceOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto members = create_members(*library, options);
  if (!members) return fail(context, "create", members.error());
  auto id = library->create_performance(PerformanceSpec{options.name, options.notes, *members});
  if (!id) return fail(context, "create", id.error());
  auto record = library->get_performance(*id);
  auto view =
      record ? workflow::load_performance_view(*library, *record) : Result<workflow::PerformanceView>(record.error());
  if (!view) return fail(context, "create", view.error());
  if (!context.json) *context.out << "created ";
  print_view(context, *view);
  return kExitOk;
}

int run_list(const Context& context) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto views = workflow::list_performance_views(*library);
  if (!views) return fail(context, "list", views.error());
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& view : *views) list.push_back(workflow::summary_json(view));
    context.print_json(list);
    return kExitOk;
  }
  std::ostream& out = *context.out;
  out << "  id  name                      dancers  duration\n";
  for (const auto& view : *views) {
    char line[256];
    std::snprintf(line, sizeof line, "%4lld  %-24.24s %8zu %8.2fs", static_cast<long long>(view.record.id),
                  view.record.name.c_str(), view.dancers.size(), view.duration_s);
    out << line << '\n';
  }
  out << views->size() << (views->size() == 1 ? " performance" : " performances") << '\n';
  return kExitOk;
}

int run_show(const Context& context, const PerformanceOptions& options) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto record = workflow::find_performance_ref(*library, options.ref);
  if (!record) return fail(context, "show", record.error());
  auto view = workflow::load_performance_view(*library, *record);
  if (!view) return fail(context, "show", view.error());
  print_view(context, *view);
  return kExitOk;
}

Result<PerformanceEdit> edit_of(const Library& library, const PerformanceOptions& options) {
  PerformanceEdit edit;
  if (options.name_option && options.name_option->count() > 0) edit.name = options.name;
  if (options.notes_option && options.notes_option->count() > 0) edit.notes = options.notes;
  for (const std::string& text : options.removes) {
    const auto take = parse_take_ref(text);
    if (!take) return Error{"--remove '" + text + "' is not a take (take:ID)", ErrorKind::Invalid};
    edit.remove.push_back(*take);
  }
  for (const std::string& text : options.adds) {
    MW_ASSIGN_OR_RETURN(const OffsetOption given, parse_offset_option("--add", text, true));
    MW_ASSIGN_OR_RETURN(const PerformanceMember member, member_of(library, given));
    edit.add.push_back(member);
  }
  for (const std::string& text : options.offsets) {
    MW_ASSIGN_OR_RETURN(const OffsetOption given, parse_offset_option("--offset", text, false));
    MW_ASSIGN_OR_RETURN(const PerformanceMember member, member_of(library, given));
    edit.offsets.push_back(member);
  }
  return edit;
}

int run_edit(const Context& context, const PerformanceOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto record = workflow::find_performance_ref(*library, options.ref);
  if (!record) return fail(context, "edit", record.error());
  auto edit = edit_of(*library, options);
  if (!edit) return fail(context, "edit", edit.error());
  auto changes = library->edit_performance(record->id, *edit);
  if (!changes) return fail(context, "edit", changes.error());
  if (context.json) {
    context.print_json({{"performance", record->id}, {"changes", *changes}});
    return kExitOk;
  }
  for (const std::string& change : *changes) *context.out << "performance " << record->id << ": " << change << '\n';
  if (changes->empty()) *context.out << "performance " << record->id << ": nothing changed\n";
  return kExitOk;
}

int run_delete(const Context& context, const PerformanceOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto record = workflow::find_performance_ref(*library, options.ref);
  if (!record) return fail(context, "delete", record.error());
  auto deletion = library->delete_performance(record->id);
  if (!deletion) return fail(context, "delete", deletion.error());
  if (context.json) {
    context.print_json({{"deleted", {{"kind", "performance"}, {"id", record->id}}},
                        {"removed", deletion->removed},
                        {"notes", deletion->notes}});
    return kExitOk;
  }
  for (const std::string& line : deletion->removed) *context.out << "removed " << line << '\n';
  for (const std::string& note : deletion->notes) *context.out << "kept: " << note << '\n';
  return kExitOk;
}

// performance score ID|NAME FILE: staff k of the file to dancer k's take.
int run_score(const Context& context, const PerformanceOptions& options) {
  std::vector<std::string> warnings;
  auto score = read_score_file(options.file, &warnings);
  if (!score) return fail(context, "score", score.error());
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto record = workflow::find_performance_ref(*library, options.ref);
  if (!record) return fail(context, "score", record.error());
  auto view = workflow::load_performance_view(*library, *record);
  if (!view) return fail(context, "score", view.error());
  const std::string file_name = std::filesystem::path(options.file).filename().string();
  auto ids = workflow::save_performance_score(*library, *view, *score, file_name);
  if (!ids) return fail(context, "score", ids.error());
  for (const std::string& warning : warnings) context.error("warning: " + warning);
  nlohmann::ordered_json saved = nlohmann::ordered_json::array();
  for (size_t k = 0; k < ids->size(); ++k) {
    const int64_t take = view->dancers[k].take.id;
    const size_t symbols =
        workflow::dancer_staff(*score, static_cast<int>(k), view->dancers[k].member.offset_s).symbols.size();
    saved.push_back({{"staff", k + 1}, {"take", take}, {"score", (*ids)[k]}, {"symbols", symbols}});
    if (!context.json) {
      *context.out << "staff " << k + 1 << " of " << file_name << " -> take " << take << " (score " << (*ids)[k] << ", "
                   << symbols << " symbols)\n";
    }
  }
  if (context.json) context.print_json({{"performance", view->record.id}, {"scores", saved}});
  return kExitOk;
}

}  // namespace

int export_performance(const Context& context, const std::string& ref, const std::filesystem::path& out, bool force,
                       const workflow::MotionEncoding& encoding) {
  auto output = OutputFile::open(context, out, force);
  if (!output) {
    context.error(output.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto record = workflow::find_performance_ref(*library, ref);
  auto view =
      record ? workflow::load_performance_view(*library, *record) : Result<workflow::PerformanceView>(record.error());
  auto written = view ? workflow::export_performance_glb(*library, *view, encoding)
                      : Result<workflow::PerformanceGlb>(view.error());
  if (!written) {
    context.error("export performance " + ref + ": " + written.error().message);
    return kExitFailure;
  }
  if (Status status = output->write(written->bytes); !status || !(status = output->commit())) {
    context.error(status.error().message);
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{"performance", view->record.id},
                        {"out", out.string()},
                        {"format", "glb"},
                        {"body", encoding.body},
                        {"figures", view->dancers.size()},
                        {"duration_s", written->duration_s},
                        {"bytes", written->bytes.size()},
                        {"retargeted", written->retarget_summaries},
                        {"credit", written->body_credit}});
    return kExitOk;
  }
  std::ostream& report = output->to_stdout() ? *context.err : *context.out;
  report << "Wrote performance " << view->record.id << " (" << view->record.name << ": " << view->dancers.size()
         << " figures on body " << encoding.body << ", " << seconds_text(written->duration_s) << ", "
         << written->bytes.size() << " bytes) to " << output->name() << '\n';
  if (!written->body_credit.empty()) report << "credit: " << written->body_credit << '\n';
  return kExitOk;
}

void add_performance_commands(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<PerformanceOptions>();
  CLI::App* group = app.add_subcommand("performance", "Group takes recorded together: one dancer each, in sync");
  group->require_subcommand(1);
  set_examples(group,
               {"motionwave performance create trio take:4 take:5 take:6 --offset take:5=0.5s",
                "motionwave performance list", "motionwave performance show trio --json",
                "motionwave performance edit 1 --add take:7 --offset take:6=250ms", "motionwave performance delete 1"});
  const std::string offsets_note =
      "An offset is when the take starts after the performance's start: 0.5s, 0.5 (seconds), 500ms, or 12f\n"
      "(frames at that take's own rate); 0 s when not given. A take is in at most one performance.";

  CLI::App* create = group->add_subcommand("create", "Make a performance of takes recorded together");
  create->add_option("name", options->name, "Its name (unique; not a whole number)")->required();
  create->add_option("takes", options->takes, "The takes, one dancer each, in order: take:ID ...")->required();
  create->add_option("--offset", options->offsets, "A take's start: take:ID=TIME (repeat)")->type_name("TAKE=TIME");
  create->add_option("--notes", options->notes, "Notes about the performance");
  set_examples(
      create,
      {"motionwave performance create trio take:4 take:5 take:6",
       "motionwave performance create duet take:2 take:3 --offset take:3=0.5s --notes \"studio B\"",
       "motionwave performance create late take:8 take:9 --offset take:9=12f --json"},
      offsets_note + "\nOne transaction; an unknown take, a take listed twice or a name taken changes nothing.");
  commands.push_back({create, [&context, options] { return checked_run(context, "create", *options, run_create); }});

  CLI::App* list = group->add_subcommand("list", "List the performances: dancers and duration");
  set_examples(list, {"motionwave performance list", "motionwave performance list --json"});
  commands.push_back({list, [&context] { return run_list(context); }});

  CLI::App* show = group->add_subcommand("show", "Show a performance's dancers: take, offset, frames, rate, score");
  show->add_option("performance", options->ref, "Its id or name")->required();
  set_examples(show, {"motionwave performance show 1", "motionwave performance show trio --json"});
  commands.push_back({show, [&context, options] { return run_show(context, *options); }});

  CLI::App* edit = group->add_subcommand("edit", "Rename a performance, change its notes, takes or offsets");
  edit->add_option("performance", options->ref, "Its id or name")->required();
  options->name_option = edit->add_option("--name", options->name, "A new name");
  options->notes_option = edit->add_option("--notes", options->notes, "New notes ('' for none)");
  edit->add_option("--add", options->adds, "Add a take at the end: take:ID or take:ID=TIME (repeat)");
  edit->add_option("--remove", options->removes, "Remove a take: take:ID (repeat)");
  edit->add_option("--offset", options->offsets, "Set a member's start: take:ID=TIME (repeat)")->type_name("TAKE=TIME");
  set_examples(edit,
               {"motionwave performance edit 1 --name \"trio, take 2\" --notes \"second run\"",
                "motionwave performance edit trio --add take:7=1.5s --remove take:4",
                "motionwave performance edit 1 --offset take:5=250ms --json"},
               offsets_note +
                   "\nOne transaction, applied as removals, additions, offsets, name, notes; each change is "
                   "printed.");
  commands.push_back({edit, [&context, options] { return checked_run(context, "edit", *options, run_edit); }});

  CLI::App* score = group->add_subcommand("score", "Give each dancer its staff of a score of several staves");
  score->add_option("performance", options->ref, "Its id or name")->required();
  score->add_option("file", options->file, "The score: an LED .lbn (one staff per dancer) or any score file")
      ->required();
  set_examples(
      score, {"motionwave performance score trio trio.lbn", "motionwave performance score 1 duet.lbn --json"},
      "Staff k (from the left) becomes dancer k's take's score, on the take's time (the staff's time less the\n"
      "dancer's offset), replacing its score; all in one transaction. The staves must match the dancers.");
  commands.push_back({score, [&context, options] { return run_score(context, *options); }});

  CLI::App* remove = group->add_subcommand("delete", "Delete a performance (its takes stay)");
  remove->add_option("performance", options->ref, "Its id or name")->required();
  set_examples(remove, {"motionwave performance delete 1", "motionwave performance delete trio --json"});
  commands.push_back({remove, [&context, options] { return run_delete(context, *options); }});
}

}  // namespace mw::cli

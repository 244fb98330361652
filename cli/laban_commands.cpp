// `motionwave laban generate|import|export|render|convert` (`query laban` is with the other queries).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "laban/generate.h"
#include "laban/query.h"
#include "laban/score_file.h"
#include "laban/splice.h"
#include "laban/svg_render.h"
#include "motion/kinect_csv.h"
#include "motion/text_scan.h"
#include "workflow/library_item.h"
#include "workflow/motion_credit.h"
#include "workflow/staff_png.h"

namespace mw::cli {
namespace {

// What a laban command works on: a take, a clip, or a file outside the library.
struct Target {
  std::string kind;  // "take", "clip" or "" with --file
  std::string id;
  std::string file;
};

// The take or clip a target names (workflow/library_item.h).
Result<workflow::LibraryItem> resolve(const Library& library, const Target& target) {
  const auto id = parse_id(target.id);
  if (!id) return Error{"'" + target.id + "' is not a " + target.kind + " id (a positive whole number)"};
  const auto kind = target.kind == "take" ? ScoreOwner::Kind::Take : ScoreOwner::Kind::Clip;
  return workflow::find_library_item(library, ScoreOwner{kind, *id});
}

Result<Score> generate_for(const Context& context, const Target& target, const GenerateOptions& options,
                           std::vector<std::string>& warnings, std::optional<Library>& library,
                           std::optional<workflow::LibraryItem>& resolved) {
  if (!target.file.empty()) return generate_file_score(target.file, options, &warnings);
  library = context.open_library(OpenMode::MustExist);
  if (!library) return Error{"cannot open the library"};
  auto found = resolve(*library, target);
  if (!found) return found.error();
  resolved = *found;
  return workflow::generate_item_score(*library, *resolved, options, &warnings);
}

// Adds the take/clip positionals and --file to a subcommand; exactly one of them must be given.
void add_target(CLI::App* sub, Target& target, bool allow_file,
                const char* file_help = "A motion file (.bvh, .amc) or a Kinect CSV capture") {
  sub->add_option("kind", target.kind, "take or clip")->check(CLI::IsMember({"take", "clip"}));
  sub->add_option("id", target.id, "Its id");
  if (allow_file) sub->add_option("--file", target.file, file_help);
}

std::optional<std::string> target_error(const Target& target, bool allow_file) {
  const bool library_target = !target.kind.empty();
  if (library_target && target.id.empty()) return "give the " + target.kind + "'s id";
  if (library_target && !target.file.empty()) return std::string("give a take or clip, or --file, not both");
  if (!library_target && target.file.empty()) {
    return allow_file ? std::string("give 'take ID', 'clip ID' or --file PATH")
                      : std::string("give 'take ID' or 'clip ID'");
  }
  return std::nullopt;
}

struct GenerateCommand {
  Target target;
  std::string out;
  std::string format = "native";
  bool save = false;
  std::optional<int> every_n_frames;  // unset: key poses at limb rests
  bool arms_only = false;
  bool force = false;
};

void print_warnings(const Context& context, const std::vector<std::string>& warnings) {
  if (!context.json) {
    for (const std::string& warning : warnings) context.error("warning: " + warning);
  }
}

// The generation options the command's flags give.
GenerateOptions generate_options(const GenerateCommand& command, ScoreFormat format) {
  GenerateOptions options;
  if (command.every_n_frames) {
    options.key_pose_mode = KeyPoseMode::EveryNFrames;
    options.every_n_frames = *command.every_n_frames;
  }
  options.whole_body = !command.arms_only && format != ScoreFormat::LabanotationSuite;
  options.title = command.target.file.empty() ? command.target.kind + " " + command.target.id
                                              : std::filesystem::path(command.target.file).stem().string();
  return options;
}

// Writes the score's text, saves the score when asked, then publishes the output (after the save, so that a failed
// save leaves no file). The id of the saved score, if saved.
Result<std::optional<int64_t>> publish_generated(std::optional<OutputFile>& output, const std::string& text,
                                                 Library* library, const workflow::LibraryItem* resolved,
                                                 const Score& score) {
  if (output) MW_TRY(output->write(text));
  std::optional<int64_t> saved;
  if (library != nullptr) {
    MW_ASSIGN_OR_RETURN(saved, library->save_score(resolved->owner, score, "generated"));
  }
  if (output) {
    if (Status committed = output->commit(); !committed) {
      return Error{(saved ? "saved as score " + std::to_string(*saved) + ", but " : std::string()) +
                   committed.error().message};
    }
  }
  return saved;
}

void print_generated(const Context& context, const GenerateCommand& command, const Score& score,
                     const std::string& text, const std::optional<OutputFile>& output, std::optional<int64_t> saved,
                     const std::vector<std::string>& warnings) {
  std::ostream& report = output && output->to_stdout() ? *context.err : *context.out;
  print_warnings(context, warnings);
  if (context.json) {
    context.print_json(
        {{"symbols", score.symbols.size()},
         {"turns", score.turns.size()},
         {"duration_s", score.duration_s()},
         {"out", command.out.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(command.out)},
         {"score", saved ? nlohmann::ordered_json(*saved) : nlohmann::ordered_json(nullptr)},
         {"warnings", warnings}});
  } else if (command.out.empty() && !command.save) {
    *context.out << text;
  } else {
    report << "Generated " << score.symbols.size() << " symbols and " << score.turns.size() << " turns over "
           << score.duration_s() << " s";
    if (output) report << ", written to " << output->name();
    if (saved) report << ", saved with " << command.target.kind << " " << command.target.id;
    report << '\n';
  }
}

int run_generate(const Context& context, const GenerateCommand& command) {
  if (auto problem = target_error(command.target, true)) {
    context.error("laban generate: " + *problem);
    return kExitUsage;
  }
  if (command.save && command.target.kind.empty()) {
    context.error("laban generate: --save stores the score with a take or clip; a --file has none");
    return kExitUsage;
  }
  // --every 0 (or less) was taken and ignored, giving key poses at limb rests as if it had not been given.
  if (command.every_n_frames && *command.every_n_frames < 1) {
    context.error("laban generate: --every " + std::to_string(*command.every_n_frames) +
                  ": give a whole number of frames >= 1, or leave --every out for key poses at limb rests");
    return kExitUsage;
  }
  auto format = parse_score_format(command.format);
  if (!format || *format == ScoreFormat::Lbn) {
    context.error("laban generate: --format must be native or labanotationsuite");
    return kExitUsage;
  }
  // The output is opened before the work and published after the save (cli/output_file.h).
  std::optional<OutputFile> output;
  if (!command.out.empty()) {
    auto opened = OutputFile::open(context, command.out, command.force);
    if (!opened) {
      context.error(opened.error().message);
      return kExitFailure;
    }
    output = std::move(*opened);
  }
  std::vector<std::string> warnings;
  std::optional<Library> library;
  std::optional<workflow::LibraryItem> resolved;
  auto score = generate_for(context, command.target, generate_options(command, *format), warnings, library, resolved);
  Result<std::string> text = score ? write_score(*score, *format) : Result<std::string>(score.error());
  auto saved = text ? publish_generated(output, *text, command.save ? &*library : nullptr,
                                        resolved ? &*resolved : nullptr, *score)
                    : Result<std::optional<int64_t>>(text.error());
  if (!saved) {
    context.error(saved.error().message);
    return kExitFailure;
  }
  print_generated(context, command, *score, *text, output, *saved, warnings);
  return kExitOk;
}

struct ImportScoreCommand {
  std::string file;
  std::string take;
  std::string clip;
};

int run_import_score(const Context& context, const ImportScoreCommand& command) {
  if (command.take.empty() == command.clip.empty()) {
    context.error("laban import: give --take ID or --clip ID");
    return kExitUsage;
  }
  const Target target{command.take.empty() ? "clip" : "take", command.take.empty() ? command.clip : command.take, ""};
  std::vector<std::string> warnings;
  auto score = read_score_file(command.file, &warnings);
  if (!score) {
    context.error(score.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto resolved = resolve(*library, target);
  if (!resolved) {
    context.error(resolved.error().message);
    return kExitFailure;
  }
  score->take_id = resolved->take_id;
  if (resolved->owner.kind == ScoreOwner::Kind::Clip) score->clip_id = resolved->owner.id;
  auto id = library->save_score(resolved->owner, *score,
                                "imported: " + std::filesystem::path(command.file).filename().string());
  if (!id) {
    context.error(id.error().message);
    return kExitFailure;
  }
  print_warnings(context, warnings);
  if (context.json) {
    context.print_json({{"score", *id},
                        {target.kind, resolved->owner.id},
                        {"symbols", score->symbols.size()},
                        {"turns", score->turns.size()},
                        {"unsupported", score->unsupported.size()},
                        {"warnings", warnings}});
  } else {
    *context.out << "Imported " << score->symbols.size() << " symbols, " << score->turns.size() << " turns"
                 << (score->unsupported.empty() ? ""
                                                : ", " + std::to_string(score->unsupported.size()) + " unsupported")
                 << " from " << command.file << " as the score of " << target.kind << ' ' << target.id << '\n';
  }
  return kExitOk;
}

struct ExportScoreCommand {
  Target target;
  std::string out;
  std::string format = "native";
  bool force = false;
};

// The score that stands for the item, by the rule the viewer and compose follow (workflow::find_item_score): its
// own score, else (a clip) its take's cut to the clip, which a note on standard error says.
Result<Score> stored_score(const Context& context, const Library& library, const workflow::LibraryItem& resolved,
                           const Target& target) {
  auto own = workflow::load_own_score(library, resolved);
  if (!own) return own.error();
  if (own->has_value()) return std::move(**own);
  auto score = workflow::find_item_score(library, resolved);
  if (!score) return score.error();
  const std::string named = target.kind + " " + target.id;
  if (!score->has_value()) {
    const std::string take = resolved.owner.kind == ScoreOwner::Kind::Clip
                                 ? ", nor has its take " + std::to_string(resolved.take_id)
                                 : std::string();
    return Error{named + " has no score" + take + ": import one with 'motionwave laban import' or make one with " +
                     "'motionwave laban generate " + named + " --save'",
                 ErrorKind::NotFound};
  }
  if (resolved.owner.kind == ScoreOwner::Kind::Clip) {
    char span[64];
    std::snprintf(span, sizeof span, "%.2f to %.2f s", resolved.frames.begin_s(resolved.frame_rate),
                  resolved.frames.end_s(resolved.frame_rate));
    context.error("note: " + named + " has no score of its own; this is its take " + std::to_string(resolved.take_id) +
                  "'s score cut to the clip (" + span + " of the take)");
  }
  return std::move(**score);
}

int run_export_score(const Context& context, const ExportScoreCommand& command) {
  if (auto problem = target_error(command.target, false)) {
    context.error("laban export: " + *problem);
    return kExitUsage;
  }
  auto format = parse_score_format(command.format);
  if (!format || *format == ScoreFormat::Lbn) {
    context.error("laban export: --format must be native or labanotationsuite");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto resolved = resolve(*library, command.target);
  if (!resolved) {
    context.error(resolved.error().message);
    return kExitFailure;
  }
  auto score = stored_score(context, *library, *resolved, command.target);
  if (!score) {
    context.error(score.error().message);
    return kExitFailure;
  }
  // The motion's sources and licences travel with the score (native JSON's "credit").
  if (auto credit = workflow::credit_of_takes(*library, {resolved->take_id})) score->credit = credit->line();
  std::vector<std::string> dropped;  // export writes what the format holds (see laban convert)
  auto text = write_score(score_for_format(*score, *format, dropped), *format);
  if (!text) {
    context.error(text.error().message);
    return kExitFailure;
  }
  if (auto status = write_output(context, command.out, command.force, *text); !status) {
    context.error(status.error().message);
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{"out", command.out}, {"format", command.format}, {"symbols", score->symbols.size()}});
  } else {
    (command.out == "-" ? *context.err : *context.out)
        << "Wrote the score of " << command.target.kind << ' ' << command.target.id << " (" << score->symbols.size()
        << " symbols) to " << command.out << '\n';
  }
  return kExitOk;
}

struct RenderCommand {
  Target target;
  std::string out;
  bool force = false;
  std::string format;  // svg or png; default from the --out extension
  double from_s = 0.0;
  double to_s = -1.0;
  int bars_per_column = 8;
};

// A PNG of the SVG by rsvg-convert (Debian librsvg2-bin: the renderer GNOME uses, already a dependency of most
// desktops, and it draws our patterns and rotated text as browsers do), run without a shell.

void print_rendered(const Context& context, const std::string& out, const std::string& format,
                    const RenderSummary& drawn, size_t svg_bytes, bool to_stdout) {
  if (context.json) {
    context.print_json({{"out", out},
                        {"format", format},
                        {"symbols", drawn.symbols},
                        {"turns", drawn.turns},
                        {"holds", drawn.holds},
                        {"marks", drawn.marks},
                        {"columns", drawn.columns},
                        {"bytes", svg_bytes}});
  } else {
    (to_stdout ? *context.err : *context.out)
        << "Rendered " << drawn.symbols << " symbols, " << drawn.turns << " turns and " << drawn.holds << " holds in "
        << drawn.columns << " column" << (drawn.columns == 1 ? "" : "s") << " to " << out << '\n';
  }
}

int run_render(const Context& context, const RenderCommand& command) {
  if (auto problem = target_error(command.target, true)) {
    context.error("laban render: " + *problem);
    return kExitUsage;
  }
  if (command.from_s < 0 || (command.to_s >= 0 && command.to_s <= command.from_s)) {
    context.error("laban render: --from must be >= 0 and --to after it");
    return kExitUsage;
  }
  const std::string format =
      !command.format.empty() ? command.format : (lower_extension(command.out) == ".png" ? "png" : "svg");
  if (format != "svg" && format != "png") {
    context.error("laban render: --format must be svg or png");
    return kExitUsage;
  }
  if (command.bars_per_column < 1) {
    context.error("laban render: --bars-per-column must be >= 1");
    return kExitUsage;
  }
  auto output = OutputFile::open(context, command.out, command.force);
  if (!output) {
    context.error(output.error().message);
    return kExitFailure;
  }
  Result<Score> score = Error{};
  if (!command.target.file.empty()) {
    score = read_score_file(command.target.file);
  } else {
    auto library = context.open_library(OpenMode::MustExist);
    if (!library) return kExitFailure;
    auto resolved = resolve(*library, command.target);
    if (!resolved) {
      context.error(resolved.error().message);
      return kExitFailure;
    }
    score = stored_score(context, *library, *resolved, command.target);
  }
  if (!score) {
    context.error(score.error().message);
    return kExitFailure;
  }
  // Past the end there is nothing to draw: an empty staff written with exit 0 looks like a score without symbols.
  if (const double duration_s = score->duration_s(); command.from_s > 0 && command.from_s >= duration_s) {
    char line[160];
    std::snprintf(line, sizeof line, "laban render: --from %g s is at or past the end of the score, which lasts %.2f s",
                  command.from_s, duration_s);
    context.error(line);
    return kExitFailure;
  }
  RenderOptions options;
  options.from_s = command.from_s;
  options.to_s = command.to_s;
  options.bars_per_column = command.bars_per_column;
  // Too large a picture is refused before anything is drawn: rsvg-convert held 981 MB for 22 s on a 100,000-bar
  // score before it failed.
  if (format == "png") {
    const StaffSize size = staff_size(*score, options);
    if (const auto too_large = workflow::png_size_problem(size.width_px, size.height_px)) {
      context.error("laban render: " + *too_large +
                    ": render part of the score (--from, --to), more bars a column (--bars-per-column) or an SVG");
      return kExitFailure;
    }
  }
  RenderSummary drawn;
  const std::string svg = render_svg(*score, options, &drawn);
  Result<std::string> bytes = format == "png" ? workflow::convert_svg_to_png(svg) : Result<std::string>(svg);
  if (!bytes) bytes = Error{"laban render: " + bytes.error().message};
  Status status = bytes ? output->write(*bytes) : Status(bytes.error());
  if (status) status = output->commit();
  if (!status) {
    context.error(status.error().message);
    return kExitFailure;
  }
  print_rendered(context, command.out, format, drawn, svg.size(), output->to_stdout());
  return kExitOk;
}

struct ConvertCommand {
  std::string in;
  std::string out;
  std::string format = "native";
  bool force = false;
};

int run_convert(const Context& context, const ConvertCommand& command) {
  auto format = parse_score_format(command.format);
  if (!format || *format == ScoreFormat::Lbn) {
    context.error("laban convert: --format must be native or labanotationsuite");
    return kExitUsage;
  }
  std::vector<std::string> warnings;
  auto score = read_score_file(command.in, &warnings);
  if (!score) {
    context.error(score.error().message);
    return kExitFailure;
  }
  std::vector<std::string> dropped;
  const Score kept = score_for_format(*score, *format, dropped);
  auto text = write_score(kept, *format);
  if (!text) {
    context.error(text.error().message);
    return kExitFailure;
  }
  if (Status status = write_output(context, command.out, command.force, *text); !status) {
    context.error(status.error().message);
    return kExitFailure;
  }
  print_warnings(context, warnings);
  if (context.json) {
    context.print_json({{"out", command.out},
                        {"format", command.format},
                        {"symbols", kept.symbols.size()},
                        {"turns", kept.turns.size()},
                        {"dropped", dropped},
                        {"warnings", warnings}});
  } else {
    *context.out << "Converted " << command.in << " to " << command.out << " (" << command.format
                 << "): " << kept.symbols.size() << " symbols, " << kept.turns.size() << " turns\n";
    for (const std::string& line : dropped) *context.out << "  dropped " << line << '\n';
    if (dropped.empty()) *context.out << "  nothing dropped\n";
  }
  return kExitOk;
}

}  // namespace

// --out (required unless `out_help` says it defaults), --force and, when `format` is given, --format.
void add_output_options(CLI::App* sub, std::string& out, bool& force, const std::string& out_help, bool required,
                        std::string* format, const std::string& format_help) {
  CLI::Option* option = sub->add_option("--out,-o", out, out_help);
  if (required) option->required();
  add_force_flag(sub, force);
  if (format != nullptr) {
    CLI::Option* format_option = sub->add_option("--format", *format, format_help);
    if (!format->empty()) format_option->capture_default_str();
  }
}

void add_laban_commands(CLI::App& app, Context& context, Commands& commands) {
  CLI::App* laban = app.add_subcommand("laban", "Labanotation scores: generate, import, export, render, convert");
  laban->require_subcommand(1);
  laban->footer(
      "Examples:\n"
      "  motionwave laban generate take 1 --save\n"
      "  motionwave laban import score.json --take 1\n"
      "  motionwave laban export take 1 --out score.json --format labanotationsuite\n"
      "  motionwave laban render take 1 --out staff.svg --from 0 --to 8\n"
      "  motionwave laban convert duet.lbn --out duet.json");

  auto generate = std::make_shared<GenerateCommand>();
  CLI::App* gen = laban->add_subcommand("generate", "Generate a score from a take, a clip or a file's motion");
  add_target(gen, generate->target, true);
  add_output_options(gen, generate->out, generate->force,
                     "Write the score to this file (default, or -: standard output)", false, &generate->format,
                     "native or labanotationsuite");
  gen->add_flag("--save", generate->save, "Store the score with the take or clip");
  gen->add_option("--every", generate->every_n_frames, "Key poses every N frames (N >= 1) instead of at limb rests");
  gen->add_flag("--arms-only", generate->arms_only, "Only the arm and head columns");
  gen->footer(
      "Examples:\n"
      "  motionwave laban generate take 1 --save\n"
      "  motionwave laban generate clip 4 --out clip4.json\n"
      "  motionwave laban generate --file data/laban/labanotationsuite/kinect/Ges01_wavehand.csv \\\n"
      "      --format labanotationsuite --out Ges01.json");
  commands.push_back({gen, [&context, generate] { return run_generate(context, *generate); }});

  auto import_score = std::make_shared<ImportScoreCommand>();
  CLI::App* imp = laban->add_subcommand("import", "Store a score file with a take or clip (format from content)");
  imp->add_option("file", import_score->file, "Native JSON, LabanotationSuite JSON or LED .lbn")->required();
  imp->add_option("--take", import_score->take, "The take it notates");
  imp->add_option("--clip", import_score->clip, "The clip it notates");
  imp->footer(
      "Examples:\n"
      "  motionwave laban import score.json --take 1\n"
      "  motionwave laban import phrase.lbn --clip 7");
  commands.push_back({imp, [&context, import_score] { return run_import_score(context, *import_score); }});

  auto export_score = std::make_shared<ExportScoreCommand>();
  CLI::App* exp = laban->add_subcommand("export", "Write a take's or clip's score to a file");
  add_target(exp, export_score->target, false);
  add_output_options(exp, export_score->out, export_score->force, "The file to write (- for standard output)", true,
                     &export_score->format, "native or labanotationsuite");
  exp->footer(
      "Examples:\n"
      "  motionwave laban export take 1 --out take1.json\n"
      "  motionwave laban export clip 4 --out clip4.json --format labanotationsuite");
  commands.push_back({exp, [&context, export_score] { return run_export_score(context, *export_score); }});

  auto render = std::make_shared<RenderCommand>();
  CLI::App* ren = laban->add_subcommand("render", "Draw a score as a Labanotation staff (SVG or PNG)");
  add_target(ren, render->target, true, "A score file: native, LabanotationSuite or MoRTE JSON, or LED .lbn");
  add_output_options(ren, render->out, render->force, "The SVG or PNG file to write (- for standard output)", true,
                     &render->format, "svg or png (default: from the --out extension)");
  ren->add_option("--from", render->from_s, "Start time in seconds");
  ren->add_option("--to", render->to_s, "End time in seconds (default: the end)");
  ren->add_option("--bars-per-column", render->bars_per_column, "Bars in each column of the staff")
      ->capture_default_str();
  ren->footer(
      "Examples:\n"
      "  motionwave laban render take 1 --out take1.svg\n"
      "  motionwave laban render take 1 --out take1.png\n"
      "  motionwave laban render --file score.json --out staff.svg --from 2 --to 6\n"
      "  motionwave laban render take 1 --out take1.svg --force");
  commands.push_back({ren, [&context, render] { return run_render(context, *render); }});

  auto convert = std::make_shared<ConvertCommand>();
  CLI::App* con = laban->add_subcommand("convert", "Convert a score file to another format (no library)");
  con->add_option("in", convert->in, "Native, LabanotationSuite or MoRTE JSON, or LED .lbn")->required();
  add_output_options(con, convert->out, convert->force, "The file to write (- for standard output)", true,
                     &convert->format, "native or labanotationsuite");
  con->footer(
      "Examples:\n"
      "  motionwave laban convert duet.lbn --out duet.json\n"
      "  motionwave laban convert take1.json --out take1.ls.json --format labanotationsuite");
  commands.push_back({con, [&context, convert] { return run_convert(context, *convert); }});
}

}  // namespace mw::cli

// The `motionwave` command: global options, the subcommands, `help`, and the mapping of errors to exit status.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>

#include "cli/commands.h"
#include "cli/context.h"

namespace mw::cli {
namespace {

constexpr const char* kOverview = R"(MotionWave: a library of captured dance with its Labanotation scores.

Examples:
  motionwave init
  motionwave import data/bvh/cmu05 --dance "Modern dance study" --genre modern --performer "CMU subject 5"
  motionwave list takes
  motionwave search pirouette
  motionwave export take 1 --out take1.bvh
  motionwave help import

The library file is --library PATH, else $MOTIONWAVE_LIBRARY, else ./motionwave.db.
--json prints one JSON document on standard output.)";

std::filesystem::path default_library_path() {
  const char* from_environment = std::getenv("MOTIONWAVE_LIBRARY");
  if (from_environment && *from_environment) return from_environment;
  return "motionwave.db";
}

// The subcommands the command line reached, "list clips", or "" at the top.
std::string parsed_command_path(const CLI::App& app) {
  std::string path;
  const CLI::App* current = &app;
  for (;;) {
    const std::vector<const CLI::App*> parsed =
        current->get_subcommands([](const CLI::App* sub) { return sub->parsed(); });
    if (parsed.empty()) return path;
    current = parsed.front();
    path += (path.empty() ? "" : " ") + current->get_name();
  }
}

// A wrong command line as one line on standard error (docs/cli.md): "motionwave: list clips: ...; see 'motionwave
// help list clips'". CLI11's own text may hold line breaks; they become spaces.
int report_usage_error(const Context& context, const CLI::App& app, const CLI::ParseError& e,
                       const std::vector<std::string>& words) {
  std::string what = e.what();
  for (char& c : what) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  // "A subcommand is required" right after a word that is none: name the word (`list everything`). Only the word
  // next to the command is named; one after an option may be the option's value.
  const std::string path = parsed_command_path(app);
  const std::string last_word = path.substr(path.rfind(' ') == std::string::npos ? 0 : path.rfind(' ') + 1);
  if (what.find("subcommand is required") != std::string::npos && !last_word.empty()) {
    const auto at = std::find(words.begin(), words.end(), last_word);
    if (at != words.end() && at + 1 != words.end() && !(at + 1)->empty() && (at + 1)->front() != '-') {
      what = "'" + *(at + 1) + "' is not one of its subcommands";
    }
  }
  while (!what.empty() && what.back() == ' ') what.pop_back();
  context.error((path.empty() ? "" : path + ": ") + what + "; see 'motionwave help" + (path.empty() ? "" : " " + path) +
                "'");
  return kExitUsage;
}

// `help WORDS...`: the command those words name, from the top (`help laban` is the laban group, `help query laban`
// the Laban query), or nullptr.
const CLI::App* find_help_topic(const CLI::App& app, const std::vector<std::string>& words) {
  const CLI::App* current = &app;
  for (const std::string& word : words) {
    const CLI::App* found = nullptr;
    for (const CLI::App* sub : current->get_subcommands([](const CLI::App*) { return true; })) {
      if (sub->get_name() == word) found = sub;
    }
    if (!found) return nullptr;
    current = found;
  }
  return current;
}

std::string join_words(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + word;
  return text;
}

// `motionwave help [WORDS...]`, or the overview when no command was given.
int print_help(const Context& context, const CLI::App& app, const Commands& commands,
               const std::vector<std::string>& topic, const std::string& overview_help, bool asked) {
  if (topic.empty()) {
    std::cout << overview_help;
    if (asked) return kExitOk;
    context.error("give a command; see 'motionwave help'");
    return kExitUsage;
  }
  if (const CLI::App* found = find_help_topic(app, topic)) {
    std::cout << found->help();
    return kExitOk;
  }
  // One word that names a command below the top (`help evaluate` for `segment evaluate`) still finds it.
  for (const Command& command : commands) {
    if (topic.size() == 1 && command.app->get_name() == topic.front()) {
      std::cout << command.app->help();
      return kExitOk;
    }
  }
  context.error("no command '" + join_words(topic) + "'; run 'motionwave help' for the list");
  return kExitUsage;
}

// Runs a parsed command; what escapes it is still one clear line and exit status 1.
int run_command(const Context& context, const Command& command) {
  try {
    return command.run();
  } catch (const std::bad_alloc&) {
    // A reader's limits should make this unreachable; if it is not, it is still one clear line.
    context.error(command.app->get_name() + ": out of memory (an input is too large for this machine)");
    return kExitFailure;
  } catch (const std::filesystem::filesystem_error& e) {
    const std::string path = e.path1().empty() ? std::string() : e.path1().string() + ": ";
    context.error(path + e.code().message());
    return kExitFailure;
  } catch (const std::exception& e) {
    context.error(std::string("internal error: ") + e.what());
    return kExitFailure;
  }
}

}  // namespace

int run(int argc, char** argv) {
  Context context;
  context.out = &std::cout;
  context.err = &std::cerr;
  std::string library_option;

  CLI::App app{kOverview, "motionwave"};
  app.set_version_flag("--version", "motionwave 0.1.0");
  app.fallthrough();  // global options are accepted after the command name too
  app.require_subcommand(0, 1);
  app.add_option("--library", library_option, "Library file (default: $MOTIONWAVE_LIBRARY, else ./motionwave.db)")
      ->type_name("PATH");
  app.add_flag("--json", context.json, "Print one JSON document on standard output");

  Commands commands;
  add_init_command(app, context, commands);
  add_import_command(app, context, commands);
  add_catalogue_commands(app, context, commands);
  add_export_command(app, context, commands);
  add_check_command(app, context, commands);
  add_verify_command(app, context, commands);
  add_solve_command(app, context, commands);
  add_delete_command(app, context, commands);
  add_edit_command(app, context, commands);
  add_segment_command(app, context, commands);
  add_index_commands(app, context, commands);
  add_query_commands(app, context, commands);
  add_laban_commands(app, context, commands);
  add_compose_commands(app, context, commands);
  add_performance_commands(app, context, commands);
  add_body_commands(app, context, commands);
  add_view_command(app, context, commands);

  std::vector<std::string> help_topic;
  CLI::App* help = app.add_subcommand("help", "Show help for a command, with examples");
  help->add_option("command", help_topic, "A command, e.g. import, laban or query laban");
  help->footer(
      "Examples:\n  motionwave help\n  motionwave help export\n  motionwave help laban\n"
      "  motionwave help query laban");

  // Rendered before parsing: afterwards CLI11 renders the parsed subcommand's help instead.
  const std::string overview_help = app.help();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0)
      return report_usage_error(context, app, e, std::vector<std::string>(argv + 1, argv + argc));
    app.exit(e, std::cout, std::cerr);  // --help, --version
    return kExitOk;
  }
  context.library_path = library_option.empty() ? default_library_path() : std::filesystem::path(library_option);

  if (help->parsed() || app.get_subcommands().empty()) {
    return print_help(context, app, commands, help_topic, overview_help, help->parsed());
  }
  for (const Command& command : commands) {
    // A command with subcommands of its own (list takes) is run through the innermost parsed one.
    if (command.app->parsed()) return run_command(context, command);
  }
  context.error(parsed_command_path(app) + ": give a subcommand; see 'motionwave help " + parsed_command_path(app) +
                "'");
  return kExitUsage;
}

}  // namespace mw::cli

// `motionwave verify`: the fixity audit. Every original of the chosen takes is read in full and hashed again, and
// one event per file is recorded in the library (db/library_fixity.cpp). A file whose digest differs is named with
// both digests; nothing is repaired.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/progress.h"
#include "motion/text_scan.h"

namespace mw::cli {
namespace {

struct VerifyCommandOptions {
  std::vector<std::string> takes;
  bool all = false;
  std::string budget;
};

// "90s", "10m", "2h", "1.5h", "500ms" -> seconds; nullopt when it is not a positive duration.
std::optional<double> parse_duration(const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || !(value > 0) || !std::isfinite(value)) return std::nullopt;
  const std::string_view unit(end, static_cast<size_t>(text.data() + text.size() - end));
  if (unit == "ms") return value / 1000;
  if (unit == "s" || unit.empty()) return value;
  if (unit == "m" || unit == "min") return value * 60;
  if (unit == "h") return value * 3600;
  if (unit == "d") return value * 86400;
  return std::nullopt;
}

// "cli:OSUSER": who ran the audit, as the library's events name command-line agents.
std::string os_agent() {
  const char* login = getlogin();
  if (!login || !*login) login = std::getenv("USER");
  return std::string("cli:") + (login && *login ? login : std::to_string(getuid()));
}

nlohmann::ordered_json event_json(const FixityEvent& event) {
  return {{"take", event.take_id},
          {"position", event.position},
          {"name", event.name},
          {"checked_at", event.checked_at},
          {"agent", event.agent},
          {"outcome", event.passed ? "pass" : "fail"},
          {"expected_sha256", event.expected_sha256},
          {"found_sha256", event.found_sha256},
          {"detail", event.detail}};
}

std::string failure_line(const FixityEvent& event) {
  std::string line = "FAILED take " + std::to_string(event.take_id) + ": " + event.name + ": ";
  if (event.found_sha256.empty()) return line + event.detail + " (expected SHA-256 " + event.expected_sha256 + ")";
  line += "SHA-256 is " + event.found_sha256 + ", " + event.expected_sha256 + " was recorded at import";
  return event.detail.empty() ? line : line + " (" + event.detail + ")";
}

int run_verify(const Context& context, const VerifyCommandOptions& options) {
  VerifyOptions verify;
  for (const std::string& text : options.takes) {
    const auto id = parse_id(text);
    if (!id) {
      context.error("verify take: '" + text + "' is not a take id (a positive whole number)");
      return kExitUsage;
    }
    verify.take_ids.push_back(*id);
  }
  if (verify.take_ids.empty() && !options.all) {
    context.error("verify: name the takes (verify take 3 4) or give --all");
    return kExitUsage;
  }
  if (!options.budget.empty()) {
    verify.budget_s = parse_duration(options.budget);
    if (!verify.budget_s) {
      context.error("verify --budget " + options.budget + ": expected a duration such as 90s, 10m or 2h");
      return kExitUsage;
    }
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  verify.agent = os_agent();
  Progress progress("verify", 0);
  size_t done = 0;
  verify.on_event = [&](const FixityEvent& event) { progress.update(++done, event.name); };
  const auto start = std::chrono::steady_clock::now();
  auto report = library->verify_originals(verify);
  progress.finish();
  if (!report) {
    context.error("verify: " + report.error().message);
    return kExitFailure;
  }
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  size_t failed = 0;
  for (const FixityEvent& event : report->events) failed += event.passed ? 0 : 1;
  if (context.json) {
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const FixityEvent& event : report->events) events.push_back(event_json(event));
    context.print_json({{"ok", failed == 0},
                        {"files", report->events.size()},
                        {"failed", failed},
                        {"not_reached", report->not_reached},
                        {"bytes", report->bytes_read},
                        {"seconds", elapsed.count()},
                        {"events", events}});
  } else {
    for (const FixityEvent& event : report->events) {
      if (!event.passed) *context.out << failure_line(event) << '\n';
    }
    *context.out << report->events.size() << " file" << (report->events.size() == 1 ? "" : "s") << " verified ("
                 << format_fixed(report->bytes_read / 1e6, 1) << " MB in " << format_fixed(elapsed.count(), 2)
                 << " s): " << (report->events.size() - failed) << " intact, " << failed << " failed";
    if (report->not_reached > 0) *context.out << "; " << report->not_reached << " left for the next run (budget)";
    *context.out << '\n';
  }
  return failed == 0 ? kExitOk : kExitFailure;
}

}  // namespace

void add_verify_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<VerifyCommandOptions>();
  CLI::App* verify =
      app.add_subcommand("verify", "Fixity audit: read every original again, compare its SHA-256, record the outcome");
  CLI::App* take = verify->add_subcommand("take", "Verify the originals of these takes");
  take->add_option("id", options->takes, "Take ids")->required();
  take->fallthrough();  // verify take 3 --budget 10m
  verify->add_flag("--all", options->all, "Verify every take's originals");
  verify
      ->add_option("--budget", options->budget,
                   "Stop starting new files after this long (90s, 10m, 2h); never-verified and oldest-verified "
                   "files go first, so runs with a budget cover the archive a slice at a time")
      ->type_name("DURATION");
  verify->footer(
      "Each file read is one fixity event in the library (date, agent cli:USER, outcome, the digests expected and\n"
      "found), shown by 'show take ID' and summarised by 'check'. A file whose bytes differ from what was\n"
      "recorded at import, or cannot be read, is listed with the take, the file name and both digests, and the\n"
      "exit status is 1. Nothing is repaired.\n"
      "Examples:\n"
      "  motionwave verify --all\n"
      "  motionwave verify take 3 4\n"
      "  motionwave verify --all --budget 10m --json");
  commands.push_back({verify, [&context, options] { return run_verify(context, *options); }});
}

}  // namespace mw::cli

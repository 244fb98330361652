// `motionwave init` and `motionwave check`.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"

namespace mw::cli {

void add_init_command(CLI::App& app, Context& context, Commands& commands) {
  CLI::App* init = app.add_subcommand("init", "Create an empty library file (nothing changes if it exists)");
  init->footer(
      "Examples:\n"
      "  motionwave init\n"
      "  motionwave --library archive/dance.db init");
  commands.push_back({init, [&context] {
                        const bool existed = std::filesystem::exists(context.library_path);
                        auto library = context.open_library(OpenMode::CreateIfMissing);
                        if (!library) return kExitFailure;
                        if (context.json) {
                          context.print_json({{"library", context.library_path.string()},
                                              {"schema_version", library->schema_version()},
                                              {"created", !existed}});
                        } else {
                          *context.out << (existed ? "Library " : "Created library ") << context.library_path.string()
                                       << " (schema version " << library->schema_version() << ")\n";
                        }
                        return kExitOk;
                      }});
}

void add_check_command(CLI::App& app, Context& context, Commands& commands) {
  CLI::App* check = app.add_subcommand(
      "check", "Verify the library: integrity, every original's SHA-256, every motion, compositions' references");
  check->footer(
      "Exit status 1 when anything is wrong; each problem is listed.\n"
      "Examples:\n"
      "  motionwave check\n"
      "  motionwave check --json");
  commands.push_back(
      {check, [&context] {
         auto library = context.open_library(OpenMode::MustExist);
         if (!library) return kExitFailure;
         auto problems = library->check();
         if (!problems) {
           context.error(problems.error().message);
           return kExitFailure;
         }
         auto fixity = library->fixity_status();
         if (!fixity) {
           context.error(fixity.error().message);
           return kExitFailure;
         }
         const nlohmann::ordered_json fixity_json = {{"files", fixity->files},
                                                     {"never_verified", fixity->never_verified},
                                                     {"last_check_failed", fixity->failing},
                                                     {"oldest_verification", fixity->oldest_verified_at}};
         const std::string fixity_line =
             "fixity: " + std::to_string(fixity->files) + " original files, " + std::to_string(fixity->never_verified) +
             " never verified" +
             (fixity->oldest_verified_at.empty() ? "" : ", oldest verification " + fixity->oldest_verified_at) +
             (fixity->failing > 0 ? ", " + std::to_string(fixity->failing) + " failed their last verification" : "") +
             " (motionwave verify)\n";
         if (context.json) {
           nlohmann::ordered_json list = nlohmann::ordered_json::array();
           for (const CheckProblem& p : *problems) {
             list.push_back({{"take", p.take_id ? nlohmann::ordered_json(p.take_id) : nlohmann::ordered_json(nullptr)},
                             {"problem", p.what}});
           }
           context.print_json({{"ok", problems->empty()}, {"problems", list}, {"fixity", fixity_json}});
         } else if (problems->empty()) {
           *context.out << "ok: " << context.library_path.string() << " is sound\n" << fixity_line;
         } else {
           // Each problem names its subject (take, clip, score, composition) itself: a "take N: " prefix repeated
           // it, or named a take that is not the subject.
           for (const CheckProblem& p : *problems) *context.out << p.what << '\n';
           *context.out << problems->size() << " problem" << (problems->size() == 1 ? "" : "s") << " found\n"
                        << fixity_line;
         }
         return problems->empty() ? kExitOk : kExitFailure;
       }});
}

}  // namespace mw::cli

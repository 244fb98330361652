// The `motionwave` subcommands. Each add_* registers its subcommands on the app, with their options and
// examples, and the function that runs each one after the whole command line is parsed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mw::workflow {
struct MotionEncoding;
}

namespace mw::cli {

struct Context;

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // returns the exit status
};
using Commands = std::vector<Command>;

void add_init_command(CLI::App& app, Context& context, Commands& commands);
void add_import_command(CLI::App& app, Context& context, Commands& commands);
void add_catalogue_commands(CLI::App& app, Context& context, Commands& commands);  // list, show, search
void add_export_command(CLI::App& app, Context& context, Commands& commands);
void add_check_command(CLI::App& app, Context& context, Commands& commands);
void add_verify_command(CLI::App& app, Context& context, Commands& commands);    // verify take ID... | --all
void add_solve_command(CLI::App& app, Context& context, Commands& commands);     // solve take ID
void add_delete_command(CLI::App& app, Context& context, Commands& commands);    // delete take|clip|score|composition
void add_edit_command(CLI::App& app, Context& context, Commands& commands);      // edit take
void add_segment_command(CLI::App& app, Context& context, Commands& commands);   // segment, segment evaluate
void add_index_commands(CLI::App& app, Context& context, Commands& commands);    // index build, index status
void add_query_commands(CLI::App& app, Context& context, Commands& commands);    // query pose|clip|laban
void add_compose_commands(CLI::App& app, Context& context, Commands& commands);  // compose, compose next
// laban generate|import|export|render|convert
void add_laban_commands(CLI::App& app, Context& context, Commands& commands);
void add_body_commands(CLI::App& app, Context& context, Commands& commands);  // body list|show|import|export
void add_view_command(CLI::App& app, Context& context, Commands& commands);   // view (the browser viewer)
// performance create|list|show|edit|delete
void add_performance_commands(CLI::App& app, Context& context, Commands& commands);

// Re-composes a stored composition from its pinned recipe and writes the motion (and score) as compose does.
// `encoding` chooses BVH on the composition's skeleton (the default), BVH on the standard skeleton or a GLB.
int export_composition(const Context& context, int64_t composition_id, const std::filesystem::path& out,
                       const std::filesystem::path& score_out, bool force, const workflow::MotionEncoding& encoding);

// Writes the performance `ref` names (an id or a name) as one GLB with a figure per dancer on `encoding.body`.
int export_performance(const Context& context, const std::string& ref, const std::filesystem::path& out, bool force,
                       const workflow::MotionEncoding& encoding);

// `export catalogue --format dc-xml|csv|json` (cli/export_archive.cpp).
int export_catalogue(const Context& context, const std::string& format, const std::filesystem::path& out, bool force,
                     const std::string& publisher);

// `export bag (take ID | dance ID | composition ID | --all) --out DIR` and `import bag DIR` (cli/export_archive.cpp).
int export_bag(const Context& context, const std::vector<std::string>& what, bool all, const std::filesystem::path& out,
               const std::string& publisher);
int import_bag(const Context& context, const std::filesystem::path& dir);

// Runs the command line; returns the exit status.
int run(int argc, char** argv);

}  // namespace mw::cli

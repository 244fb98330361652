// A command's help footer: an optional note, then "Examples:" with one indented command line each.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace mw::cli {

// "NOTE\nExamples:\n  motionwave ...\n  motionwave ..." (the note and its line break only when given).
std::string examples_footer(std::initializer_list<std::string_view> examples, std::string_view note = {});

// Sets `command`'s footer to examples_footer(examples, note).
void set_examples(CLI::App* command, std::initializer_list<std::string_view> examples, std::string_view note = {});

}  // namespace mw::cli

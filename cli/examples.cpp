#include "cli/examples.h"

#include <CLI/CLI.hpp>

namespace mw::cli {

std::string examples_footer(std::initializer_list<std::string_view> examples, std::string_view note) {
  std::string footer = note.empty() ? std::string() : std::string(note) + "\n";
  footer += "Examples:";
  for (std::string_view example : examples) footer += "\n  " + std::string(example);
  return footer;
}

void set_examples(CLI::App* command, std::initializer_list<std::string_view> examples, std::string_view note) {
  command->footer(examples_footer(examples, note));
}

}  // namespace mw::cli

#include "engine/cli_help.h"

#include <algorithm>

#include <CLI/CLI.hpp>

namespace rsym {

void set_help_examples(CLI::App& command, const std::vector<HelpExample>& examples, const std::string& note) {
  std::size_t width = 0;
  for (const HelpExample& example : examples) width = std::max(width, example.command.size());
  std::string text = "\nExamples:\n";
  for (const HelpExample& example : examples) {
    text += "  " + example.command;
    if (!example.what.empty()) text += std::string(width - example.command.size() + 2, ' ') + "# " + example.what;
    text += '\n';
  }
  if (!note.empty()) text += '\n' + note + '\n';
  command.footer(text);
}

}  // namespace rsym

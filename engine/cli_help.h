// The examples at the end of every `rsym ... --help`: a few command lines, each with what it
// does, so that a first run can start from one of them.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace rsym {

struct HelpExample {
  std::string command;  // e.g. "rsym detect builtin:cube -o cube.h5"
  std::string what;     // e.g. "a generated shape (see rsym shapes)"
};

// Sets `command`'s help footer to "Examples:" and the examples, the commands aligned, then
// `note` (a paragraph, or empty).
void set_help_examples(CLI::App& command, const std::vector<HelpExample>& examples, const std::string& note = "");

}  // namespace rsym

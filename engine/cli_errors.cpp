#include "engine/cli_errors.h"

#include <algorithm>
#include <cstdio>

#include "engine/exit_codes.h"

namespace rsym {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The deepest parsed sub-command (the one whose options the user was typing), or `app`.
CLI::App* parsed_command(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->parsed(); })) return sub;
  return &app;
}

std::vector<std::string> long_option_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  return names;
}

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

std::string nearest_name(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::min<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& name : names) {
    const std::size_t d = edit_distance(word, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

int report_parse_error(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitSuccess : kExitUsage;  // --help, --version
  CLI::App* command = parsed_command(app);
  const std::string help = command == &app ? "rsym --help" : "rsym " + command->get_name() + " --help";
  std::string message = one_line(e.what());
  std::string suggestion;
  if (command == &app) {
    // No sub-command was recognized: the first word that is not an option is the mistyped one.
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    for (int i = 1; i < argc && suggestion.empty(); ++i) {
      const std::string word = argv[i];
      if (word.empty() || word[0] == '-') continue;
      message = "unknown command '" + word + "'";
      suggestion = nearest_name(word, names);
      break;
    }
  } else {
    const std::vector<std::string> names = long_option_names(*command);
    for (int i = 1; i < argc && suggestion.empty(); ++i) {
      std::string word = argv[i];
      if (word.rfind("--", 0) != 0) continue;
      word = word.substr(0, word.find('='));
      if (std::find(names.begin(), names.end(), word) != names.end()) continue;
      message = "unknown option " + word + " of 'rsym " + command->get_name() + "'";
      suggestion = nearest_name(word, names);
    }
  }
  std::fprintf(stderr, "rsym: error: %s%s; see '%s'\n", message.c_str(),
               suggestion.empty() ? "" : (" (did you mean " + suggestion + "?)").c_str(), help.c_str());
  return kExitUsage;
}

}  // namespace rsym

// Every `rsym ... --help` (engine/cli_help.h, engine/detect_parameters.cpp's sections): options
// in sections with the most used first, and examples at the end whose options the command has;
// the top-level examples run as printed.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_command.h"

using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

// The lines after "Examples:" that start a command.
std::vector<std::string> example_commands(const std::string& help) {
  std::vector<std::string> commands;
  const std::size_t at = help.find("\nExamples:\n");
  if (at == std::string::npos) return commands;
  std::istringstream lines(help.substr(at + 11));
  std::string line;
  while (std::getline(lines, line) && line.rfind("  rsym", 0) == 0)
    commands.push_back(line.substr(2, line.find("  #") == std::string::npos ? std::string::npos : line.find("  #") - 2));
  return commands;
}

// The long options named in `help`'s option list (before the examples).
std::set<std::string> listed_options(const std::string& help) {
  std::set<std::string> names;
  const std::string options = help.substr(0, help.find("\nExamples:\n"));
  const std::regex option(R"((?:^|[ ,])(--[a-z][a-z-]*))");
  for (auto it = std::sregex_iterator(options.begin(), options.end(), option); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  return names;
}

}  // namespace

TEST_CASE("every command's --help ends with examples that use its own options", "[engine][options]") {
  const fs::path dir = fresh_directory("cli_help");
  for (const std::string command :
       {"detect", "batch", "merge", "eval", "reclassify", "export", "render", "view", "shapes"}) {
    INFO(command);
    const CommandResult r = run_command(rsym_binary() + " " + command + " --help", dir);
    REQUIRE(r.exit_code == 0);
    const std::vector<std::string> examples = example_commands(r.out);
    CHECK_FALSE(examples.empty());
    const std::set<std::string> options = listed_options(r.out);
    for (const std::string& example : examples) {
      INFO(example);
      CHECK((example.rfind("rsym " + command + " ", 0) == 0 || example.rfind("rsym detect ", 0) == 0));
      if (example.rfind("rsym " + command, 0) != 0) continue;
      std::istringstream words(example);
      std::string word;
      while (words >> word)
        if (word.rfind("--", 0) == 0) CHECK(options.count(word) == 1);
    }
  }
}

TEST_CASE("detect --help lists the most used options first and the performance ones last", "[engine][options]") {
  const fs::path dir = fresh_directory("cli_help_sections");
  for (const std::string command : {"detect", "batch"}) {
    INFO(command);
    const std::string help = run_command(rsym_binary() + " " + command + " --help", dir).out;
    const std::size_t most_used = help.find("\nMost used:\n");
    const std::size_t scale = help.find("\nScale and sampling:\n");
    const std::size_t budget = help.find("\nBudget (time and memory):\n");
    const std::size_t performance = help.find("\nPerformance (results do not depend on these):\n");
    const std::size_t examples = help.find("\nExamples:\n");
    REQUIRE(most_used != std::string::npos);
    REQUIRE(scale != std::string::npos);
    REQUIRE(budget != std::string::npos);
    REQUIRE(performance != std::string::npos);
    CHECK(most_used < scale);
    CHECK(scale < budget);
    CHECK(budget < performance);
    CHECK(performance < examples);
    // r and epsilon are among the most used; --threads is with the performance options.
    for (const char* option : {"--radius-fraction", "--epsilon-factor", "--slippage-slide-length"}) {
      const std::size_t at = help.find(option);
      CHECK(at > most_used);
      CHECK(at < scale);
    }
    const std::size_t threads = help.find("--threads");
    CHECK(threads > performance);
    CHECK(threads < examples);
  }
}

TEST_CASE("the top-level examples run as printed", "[engine][options]") {
  const fs::path dir = fresh_directory("cli_help_run");
  const CommandResult help = run_command(rsym_binary() + " --help", dir / "help");
  REQUIRE(help.exit_code == 0);
  const std::vector<std::string> examples = example_commands(help.out);
  REQUIRE(examples.size() >= 2);
  // The first two make and draw a shape; the batch and eval lines need a manifest's data.
  for (std::size_t k = 0; k < 2; ++k) {
    INFO(examples[k]);
    const std::string command = rsym_binary() + examples[k].substr(4);
    const CommandResult r = run_command("cd '" + dir.string() + "' && " + command, dir / "run");
    CHECK(r.exit_code == 0);
  }
  CHECK(fs::exists(dir / "cube.h5"));
  CHECK(fs::exists(dir / "cube.png"));
}

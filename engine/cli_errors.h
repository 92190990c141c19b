// How a command-line error reaches the user: one line on stderr in rsym's own form,
// "rsym: error: PROBLEM (did you mean --NAME?); see 'rsym COMMAND --help'", instead of CLI11's
// two lines. A mistyped option or sub-command gets the nearest registered name when one is
// within a small edit distance.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rsym {

// The registered name among `names` nearest `word` (Levenshtein distance at most 2, and at
// most a third of the word's length), or "" when none is that near. Ties: the first listed.
std::string nearest_name(const std::string& word, const std::vector<std::string>& names);

// Prints the one-line message of a parse error `e` of `app` (the rsym app, after parse() threw)
// for the command line argv; returns the exit code: 0 for --help and --version (printed as
// CLI11 prints them), otherwise the usage code.
int report_parse_error(CLI::App& app, const CLI::ParseError& e, int argc, char** argv);

}  // namespace rsym

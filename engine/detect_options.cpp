#include "engine/detect_options.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "engine/cli_checks.h"

namespace rsym {
namespace {

using Field = DetectParameterField;

std::string format_range(const Field& field) {
  std::ostringstream out;
  out << '[' << field.min << ", " << field.max << ']';
  return out.str();
}

// One command-line option for `field`, bound to its member of `parameters`.
void add_option(CLI::App& command, DetectParameters& parameters, const Field& field) {
  CLI::Option* option = nullptr;
  if (field.real) option = command.add_option(field.flag, parameters.*field.real, field.help);
  if (field.integer) option = command.add_option(field.flag, parameters.*field.integer, field.help);
  if (field.unsigned_integer)
    option = command.add_option(field.flag, parameters.*field.unsigned_integer, field.help);
  if (field.real) option->check(finite_range(field.min, field.max));
  if (field.unsigned_integer) option->check(unsigned_integer_text());
  if (field.integer)
    option->check(CLI::Range(static_cast<int>(field.min), static_cast<int>(field.max)));
  if (field.show_default) option->capture_default_str();
  option->group(field.group);
}

}  // namespace

void add_detect_parameter_options(CLI::App& command, DetectParameters& parameters) {
  for (const std::string& group : detect_parameter_groups())
    for (const Field& field : detect_parameter_table()) {
      if (!field.settable() || group != field.group) continue;
      add_option(command, parameters, field);
    }
}

void apply_parameter_override(DetectParameters& parameters, const std::string& key,
                              const std::string& value) {
  for (const Field& field : detect_parameter_table()) {
    if (!field.settable() || key != field.key) continue;
    const std::string assignment = key + "=" + value;
    const char* begin = value.c_str();
    char* end = nullptr;
    errno = 0;
    if (field.unsigned_integer) {
      const unsigned long long number = std::strtoull(begin, &end, 10);
      if (!is_unsigned_integer_text(value) || *end || errno)
        throw std::invalid_argument(assignment + ": not a non-negative integer");
      parameters.*field.unsigned_integer = number;
      return;
    }
    const double number = field.integer ? static_cast<double>(std::strtoll(begin, &end, 10))
                                        : std::strtod(begin, &end);
    if (value.empty() || *end || errno)
      throw std::invalid_argument(assignment + (field.integer ? ": not an integer" : ": not a number"));
    if (!(number >= field.min && number <= field.max))
      throw std::invalid_argument(assignment + ": out of range " + format_range(field));
    if (field.integer) parameters.*field.integer = static_cast<int>(number);
    else parameters.*field.real = number;
    return;
  }
  std::string known;
  for (const std::string& name : overridable_parameter_names()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown parameter '" + key + "' (known: " + known + ")");
}

std::vector<std::string> overridable_parameter_names() {
  std::vector<std::string> names;
  for (const Field& field : detect_parameter_table())
    if (field.settable()) names.push_back(field.key);
  return names;
}

}  // namespace rsym

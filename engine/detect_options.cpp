#include "engine/detect_options.h"

#include <cerrno>
#include <cmath>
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

// The comma-separated numbers of `text` ("0.1,0.2,0.3"), each finite in [min, max] and distinct;
// throws std::invalid_argument with a one-line message otherwise.
std::vector<double> parse_number_list(const std::string& text, double min, double max) {
  const bool list = text.find(',') != std::string::npos;
  const auto problem = [&](const std::string& item, const std::string& what) {
    return std::invalid_argument(list ? "'" + item + "' " + what : what);
  };
  std::vector<double> values;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || errno || !std::isfinite(value)) throw problem(item, "not a number");
    if (!(value >= min && value <= max)) {
      std::ostringstream range;
      range << "out of range [" << min << ", " << max << "]";
      throw problem(item, range.str());
    }
    for (double earlier : values)
      if (earlier == value) throw problem(item, "listed twice");
    values.push_back(value);
  }
  if (values.empty() || text.back() == ',') throw std::invalid_argument("'" + text + "' is not a list of numbers");
  return values;
}

// --radius-fraction takes one r or a list (several scales in one run, DetectParameters::radius_fractions).
void add_radius_option(CLI::App& command, DetectParameters& parameters, const Field& field) {
  CLI::Option* option = command.add_option_function<std::string>(
      field.flag,
      [&parameters, field](const std::string& text) {
        parameters.set_scales(parse_number_list(text, field.min, field.max));
      },
      std::string(field.help) + "; a comma-separated list (0.1,0.2,0.3) runs every scale into one file");
  option->check(CLI::Validator(
      [field](std::string& text) -> std::string {
        try {
          parse_number_list(text, field.min, field.max);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return std::string();
      },
      "each in " + format_range(field)));
  option->type_name("FLOAT[,FLOAT...]");
  std::ostringstream value;
  value << parameters.*field.real;
  option->default_str(value.str());
  option->group(field.group);
}

// One command-line option for `field`, bound to its member of `parameters`.
void add_option(CLI::App& command, DetectParameters& parameters, const Field& field) {
  if (field.real == &DetectParameters::radius_fraction) return add_radius_option(command, parameters, field);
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
    if (field.real == &DetectParameters::radius_fraction) {  // one r, or a list of scales
      try {
        parameters.set_scales(parse_number_list(value, field.min, field.max));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(assignment + ": " + e.what());
      }
      return;
    }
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

// The settable entries of the parameter table (engine/detect_parameters.h) as command-line
// options and as the `key=value` overrides of a batch manifest, so `rsym detect`, `rsym batch`
// and datasets.txt accept the same parameters, by the names of the stored JSON, with the same
// ranges.
#pragma once

#include <string>
#include <vector>

#include "engine/detect_parameters.h"

namespace CLI {
class App;
}

namespace rsym {

// Adds one option per settable table entry (--radius-fraction, --seed, ...) to `command`, in
// table order and grouped as the table groups them, bound to the fields of `parameters` (which
// must outlive parsing). Defaults shown in --help are the current field values.
void add_detect_parameter_options(CLI::App& command, DetectParameters& parameters);

// Sets the field named `key` (a to_json() name, e.g. "radius_fraction") from `value`.
// Throws std::invalid_argument with a one-line message ("unknown parameter 'x' (known: ...)",
// "seed=abc: not an integer", "radius_fraction=3: out of range [0.0001, 1]") otherwise.
void apply_parameter_override(DetectParameters& parameters, const std::string& key,
                              const std::string& value);

// The names apply_parameter_override() accepts, in to_json() order.
std::vector<std::string> overridable_parameter_names();

}  // namespace rsym

// The detect parameters (engine/detect_parameters.h) as command-line options and as the
// `key=value` overrides of a batch manifest: one table, so `rsym detect`, `rsym batch` and
// datasets.txt accept the same parameters, by the names DetectParameters::to_json() uses,
// with the same ranges.
#pragma once

#include <string>
#include <vector>

#include "engine/detect_parameters.h"

namespace CLI {
class App;
}

namespace rsym {

// Adds --radius-fraction, --spacing-fraction, --table-radius-factor, --seed,
// --remesh-edge-length, --max-faces, --rows-per-block and --slippage-threshold to `command`, bound to the fields of `parameters` (which must
// outlive parsing). Defaults shown in --help are the current field values.
void add_detect_parameter_options(CLI::App& command, DetectParameters& parameters);

// Sets the field named `key` (a to_json() name, e.g. "radius_fraction") from `value`.
// Throws std::invalid_argument with a one-line message ("unknown parameter 'x' (known: ...)",
// "seed=abc: not an integer", "radius_fraction=3: out of range [0.0001, 1]") otherwise.
void apply_parameter_override(DetectParameters& parameters, const std::string& key,
                              const std::string& value);

// The names apply_parameter_override() accepts, in to_json() order.
std::vector<std::string> overridable_parameter_names();

}  // namespace rsym

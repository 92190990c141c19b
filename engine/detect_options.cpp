#include "engine/detect_options.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace rsym {
namespace {

// One user-settable parameter: exactly one of the member pointers is set.
struct ParameterField {
  const char* key;   // name in to_json() and in manifest overrides
  const char* flag;  // command-line option
  const char* help;
  double min, max;   // accepted range (inclusive)
  bool show_default; // false when the default is a sentinel ("use the rule")
  double DetectParameters::*real = nullptr;
  int DetectParameters::*integer = nullptr;
  std::uint64_t DetectParameters::*unsigned_integer = nullptr;
};

// Derived values (R, r, sample_spacing, table_radius), target_area (fixed by the paper's
// scale normalization, Section 5) and slippage_eigenvalues (an internal choice) are not settable.
const std::vector<ParameterField>& parameter_fields() {
  static const std::vector<ParameterField> fields = {
      {"radius_fraction", "--radius-fraction", "r as a fraction of R = sqrt(area/pi)", 1e-4, 1.0,
       true, &DetectParameters::radius_fraction},
      {"spacing_fraction", "--spacing-fraction", "sample spacing s as a fraction of r", 1e-3, 10.0,
       true, &DetectParameters::spacing_fraction},
      {"table_radius_factor", "--table-radius-factor", "geodesic table radius R_t as a multiple of r",
       0.1, 10.0, true, &DetectParameters::table_radius_factor},
      {"seed", "--seed", "seed of the Poisson-disk sampling", 0, 1.8446744073709552e19, true,
       nullptr, nullptr, &DetectParameters::seed},
      {"remesh_edge_length", "--remesh-edge-length",
       "isotropic remeshing to this edge length (area-100 units; 0 = off)", 0.0, 100.0, true,
       &DetectParameters::remesh_edge_length},
      {"max_faces", "--max-faces", "cap on the remeshed face count", 100, 100000000, true, nullptr,
       &DetectParameters::max_faces},
      {"rows_per_block", "--rows-per-block",
       "geodesic rows / slippage disks per parallel block (memory vs. scheduling overhead)", 1,
       1000000, true, nullptr, &DetectParameters::rows_per_block},
      {"slippage_threshold", "--slippage-threshold",
       "threshold on the normalized slippage eigenvalues (default: the r-dependent rule)", 0.0, 1e6,
       false, &DetectParameters::slippage_threshold},
      {"epsilon_factor", "--epsilon-factor",
       "epsilon of Eq. 2 as a multiple of the samples' actual spacing", 0.01, 100.0, true,
       &DetectParameters::epsilon_factor},
      {"candidate_spacing_fraction", "--candidate-spacing-fraction",
       "non-slippable samples enter the pairwise search this far apart (fraction of r)", 0.0, 10.0,
       true, &DetectParameters::candidate_spacing_fraction},
      {"max_candidates", "--max-candidates", "cap on the candidate samples per shape", 0, 100000000,
       true, nullptr, &DetectParameters::max_candidates},
      {"target_spacing_fraction", "--target-spacing-fraction",
       "the candidates' matches are sought among non-slippable samples this far apart (fraction of r)",
       0.0, 10.0, true, &DetectParameters::target_spacing_fraction},
      {"wks_tolerance", "--wks-tolerance",
       "tau: largest scale-free WKS distance of a kept point pair (Section 4.1)", 0.0, 2.0, true,
       &DetectParameters::wks_tolerance},
      {"best_matches", "--best-matches",
       "k: each candidate keeps its k best targets by WKS distance (within tau)", 1, 100000, true,
       nullptr, &DetectParameters::best_matches},
      {"context_rings", "--context-rings",
       "seed order: a source's kept targets are ranked by geodesic ring profiles over R_t in this many rings, then WKS (0 = WKS only)",
       0, 1000, true, nullptr, &DetectParameters::context_rings},
      {"wks_max_energy_factor", "--wks-max-energy-factor",
       "top of the local WKS energy grid, E_max = min(f / h^2, (8 / r)^2) (kernels/wave_kernel.h)",
       0.01, 1000.0, true, &DetectParameters::wks_max_energy_factor},
      {"alignments_per_pair", "--alignments-per-pair",
       "seeds per candidate pair and orientation (the best distinct WKM alignments)", 1, 1000, true,
       nullptr, &DetectParameters::alignments_per_pair},
      {"growth_radius_factor", "--growth-radius-factor",
       "a region grows at most this multiple of r from its seed (0 = unlimited)", 0.0, 1000.0, true,
       &DetectParameters::growth_radius_factor},
      {"max_region", "--max-region", "a region stops at this many samples (0 = unlimited)", 0,
       100000000, true, nullptr, &DetectParameters::max_region},
      {"seeds_per_wave", "--seeds-per-wave", "seeds grown in parallel between coverage updates", 1,
       100000, true, nullptr, &DetectParameters::seeds_per_wave},
      {"coverage_spacings", "--coverage-spacings",
       "a kept map explains seeds whose target is within this many spacings of its image", 0.01,
       100.0, true, &DetectParameters::coverage_spacings},
      {"seeds_per_source_turn", "--seeds-per-source-turn",
       "seed order: each source offers this many of its best seeds per turn (0 = all of one source's first)",
       0, 100000000, true, nullptr, &DetectParameters::seeds_per_source_turn},
      {"max_seeds_grown", "--max-seeds-grown", "cap on the seeds grown per shape (0 = no cap)", 0,
       100000000, true, nullptr, &DetectParameters::max_seeds_grown},
      {"max_grown_samples", "--max-grown-samples",
       "no new wave of seeds once the grown regions hold this many samples in all (0 = no cap)", 0,
       2000000000, true, nullptr, &DetectParameters::max_grown_samples},
      {"sfe_sigma", "--sfe-sigma", "sigma of C~ = exp(-(S / (sigma diam))^2) (Section 4.2)", 1e-6,
       100.0, true, &DetectParameters::sfe_sigma},
      {"sfe_dimensions", "--sfe-dimensions", "eigenpairs of the symmetry-factored embedding", 1,
       1000, true, nullptr, &DetectParameters::sfe_dimensions},
  };
  return fields;
}

std::string format_range(const ParameterField& field) {
  std::ostringstream out;
  out << '[' << field.min << ", " << field.max << ']';
  return out.str();
}

}  // namespace

void add_detect_parameter_options(CLI::App& command, DetectParameters& parameters) {
  for (const ParameterField& field : parameter_fields()) {
    CLI::Option* option = nullptr;
    if (field.real) option = command.add_option(field.flag, parameters.*field.real, field.help);
    if (field.integer) option = command.add_option(field.flag, parameters.*field.integer, field.help);
    if (field.unsigned_integer)
      option = command.add_option(field.flag, parameters.*field.unsigned_integer, field.help);
    if (field.real) option->check(CLI::Range(field.min, field.max));
    if (field.integer)
      option->check(CLI::Range(static_cast<int>(field.min), static_cast<int>(field.max)));
    if (field.show_default) option->capture_default_str();
  }
}

void apply_parameter_override(DetectParameters& parameters, const std::string& key,
                              const std::string& value) {
  for (const ParameterField& field : parameter_fields()) {
    if (key != field.key) continue;
    const std::string assignment = key + "=" + value;
    const char* begin = value.c_str();
    char* end = nullptr;
    errno = 0;
    if (field.unsigned_integer) {
      const unsigned long long number = std::strtoull(begin, &end, 10);
      if (value.empty() || *end || errno || value[0] == '-')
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
  for (const ParameterField& field : parameter_fields()) names.push_back(field.key);
  return names;
}

}  // namespace rsym

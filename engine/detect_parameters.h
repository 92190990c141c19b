// Parameters of one `rsym detect` run, and the one table that names them: the command-line
// options and the manifest overrides (engine/detect_options.h), the `parameters` JSON stored
// in every results file (docs/FORMAT.md) and echoed at start-up, and its parser (used by
// `rsym batch --resume`) all walk detect_parameter_table().
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace rsym {

// The --help section of the options that change speed and memory but not the results (the
// parameter table's rows_per_block, the commands' --threads).
inline constexpr const char* kPerformanceGroup = "Performance (results do not depend on these)";

struct DetectParameters {
  double target_area = 100.0;      // Section 5: every surface is scaled to area 100
  double radius_fraction = 0.1;    // r = radius_fraction * R, R = sqrt(area / pi)
  double spacing_fraction = 0.1;   // s = spacing_fraction * r (Section 5.1: s = 0.1 r)
  double table_radius_factor = 2;  // R_t = factor * r: 2 r, the diameter of an r-disk
  std::uint64_t seed = 1;          // Poisson-disk visiting order
  int max_samples = 0;             // > 0: a Poisson-disk subset of at most this many samples
                                   // is kept for the discrete stage and the file (their
                                   // slippage disks keep the density of s). Off by default: it
                                   // halves Watertight's time at a small cost in recall, uneven
                                   // over the classes (docs/DISCRETE.md, "A cap on the samples")
  double remesh_edge_length = 0;   // 0: keep the input triangles (area-100 units otherwise)
  int max_faces = 400000;          // cap on the remeshed face count
  int rows_per_block = 256;        // geodesic rows / disks per parallel block (memory / latency)
  double slippage_threshold = -1;  // < 0: the stretch rule (slippage_threshold_in_force)
  double slippage_slide_length = 12;  // L / r of the stretch rule (kernels/slippage_analysis.h)
  double seed_threshold_factor = 2e-5;  // the discrete stage seeds from the samples with no
                                   // normalized eigenvalue <= factor (r / 0.3 R)^2, a strict
                                   // tolerance a decade above the true-isometry floor
                                   // (docs/SLIPPAGE.md, "Seeds of the discrete stage")
  int slippage_eigenvalues = 6;    // smallest eigenvalues of A kept per sample (>= 4)
  double epsilon_factor = 2.0;     // epsilon of Eq. 2 = factor x the samples' actual spacing; every
                                   // disk is checked pair by pair, and a tighter epsilon loses the
                                   // maps of posed shapes (docs/DISCRETE.md, "Region growing")
  double candidate_spacing_fraction = 1.0;  // non-slippable samples are thinned to r apart ...
  int max_candidates = 400;        // ... and at most this many enter the pairwise search
  double target_spacing_fraction = 0.25;  // their matches are sought among the non-slippable
                                   // samples thinned to r / 4 apart (kernels/discrete_candidates.h:
                                   // a seed's target must be the sample nearest the true image)
  double wks_tolerance = 0.15;     // tau: scale-free WKS distance of kept point pairs; chosen with
                                   // sources taking turns in the seed order (docs/DISCRETE.md,
                                   // "Seed order and tau")
  int best_matches = 8;            // k: each candidate keeps its k best targets within tau
  double wks_max_energy_factor = 1.0;  // top of the WKS energy grid, E_max = min(f / h^2, (8 / r)^2)
                                   // (kernels/wave_kernel.h; the trade-off between shape sets is
                                   // in docs/DISCRETE.md)
  int context_rings = 8;           // a source's kept targets are ranked by their geodesic ring
                                   // profiles over R_t, in this many rings, before WKS (0: by WKS
                                   // alone; kernels/geodesic_ring_profile.h)
  int alignments_per_pair = 2;     // seeds per (pair, orientation): the best distinct alignments
  double growth_radius_factor = 5.0;  // a region grows at most 5 r from its seed: a cost bound;
                                   // pairs need their whole r-disk inside, so >= 2 r, and mirror
                                   // maps reach farther than that (docs/DISCRETE.md)
  int max_region = 4000;           // a grown region stops at this many samples (cost bound)
  int seeds_per_wave = 16;         // seeds grown in parallel before coverage is updated (results
                                   // depend on it, never on the thread count)
  double coverage_spacings = 2.0;  // a kept map explains seeds whose target is within this many
                                   // sample spacings of its image (kernels/seed_coverage.h)
  int seeds_per_source_turn = 1;   // seed order: each source offers this many of its best seeds per
                                   // turn, sources in rigidity order (0: all of a source's seeds
                                   // before the next source's; docs/DISCRETE.md)
  int max_seeds_grown = 0;         // cost bound per shape: seeds grown at most, best first (0: no bound)
  int max_grown_samples = 250000;  // cost bound per shape: no wave starts once the grown regions
                                   // hold this many samples in all (0: no bound). A bound on the
                                   // work, not on the seeds; it binds on every benchmark set (README).
  int symmetry_map_extensions = 16;  // kept maps regrown to their full extent for the symmetry
                                   // maps, best supported first (engine/detect_stages.cpp)
  double symmetry_map_min_domain = 0.5;  // a merged map is a symmetry map when it covers this
                                   // fraction of the samples (kernels/symmetry_maps.h)
  double symmetry_map_max_distortion = 0.6;  // and is kept when its median whole-surface distortion
                                   // is at most this many r (0: every map; kernels/symmetry_maps.h)
  int symmetry_map_landmarks = 24;  // landmarks of the consensus map (kernels/landmark_symmetry_map.h);
                                    // 0: no consensus map
  int symmetry_map_compositions = 0;  // at most this many maps added as compositions f o g of the
                                      // kept ones (kernels/symmetry_maps.h); 0: none
  double spectral_map_max_distortion = 1.2;  // the spectral involution of the whole surface
                                   // (kernels/spectral_symmetry.h) is kept, as map 0, when its
                                   // distortion is at most this many r (0: not tried)
  double spectral_map_above = 0.15;  // and it is tried unless a kept map's distortion is at most
                                   // this many r (0: always)
  int spectral_maps = 1;           // involutions the spectral search returns; beyond the one
                                   // tried as map 0, each joins the symmetry maps under
                                   // symmetry_map_max_distortion unless a listed map is the
                                   // same (>1: the search runs on every shape)
  double sfe_sigma = 0.03;         // Section 4.2: C~ = exp(-(S / (sigma diam))^2)
  int sfe_dimensions = 10;         // eigenpairs of the symmetry-factored embedding
  // Several scales in one run (`--radius-fraction 0.1,0.2,0.3`): every radius_fraction, in the
  // order given, radius_fraction being the first; empty for one scale. Not a table entry: each
  // scale's parameters (to_json) hold its own radius_fraction and no list.
  std::vector<double> radius_fractions;

  // The radius fraction of every scale of the run (radius_fractions, or radius_fraction alone).
  std::vector<double> scales() const {
    return radius_fractions.empty() ? std::vector<double>{radius_fraction} : radius_fractions;
  }
  // Sets the scales (at least one): radius_fraction the first, radius_fractions all of them
  // when there are several.
  void set_scales(const std::vector<double>& fractions) {
    radius_fraction = fractions.front();
    radius_fractions = fractions.size() > 1 ? fractions : std::vector<double>{};
  }

  double intrinsic_radius() const { return std::sqrt(target_area / 3.14159265358979323846); }
  double radius() const { return radius_fraction * intrinsic_radius(); }
  double spacing() const { return spacing_fraction * radius(); }
  double table_radius() const { return table_radius_factor * radius(); }
  // The slippage threshold in force for the discrete stage's epsilon (mesh units): the override,
  // or the stretch rule T = (epsilon / (slippage_slide_length * r))^2.
  double slippage_threshold_in_force(double epsilon) const;
  // The tolerance the discrete stage's seeds are non-slippable at.
  double seed_slippage_threshold() const {
    const double f = radius_fraction / 0.3;
    return seed_threshold_factor * f * f;
  }

  // Every entry of detect_parameter_table() as one JSON object, in table order, numbers in
  // shortest round-trip form (std::to_chars): {"target_area": 100, "radius_fraction": 0.1, ...}.
  // Stored as the `parameters` attribute and printed at start-up.
  std::string to_json() const;
};

// One entry of the parameter table. A settable entry (flag set) is a command-line option and a
// manifest override; a fixed one (target_area, slippage_eigenvalues) and a derived one (R, r,
// sample_spacing, table_radius) only appear in the JSON.
struct DetectParameterField {
  const char* key;    // name in the JSON and in manifest overrides ("radius_fraction")
  const char* flag;   // command-line option ("--radius-fraction"); nullptr: not settable
  const char* group;  // --help section
  const char* help;
  double min = 0, max = 0;    // accepted range of a settable entry (inclusive)
  bool show_default = true;   // false when the default is a sentinel ("use the rule")
  // Added after results files existed: a stored text without it reads it at its default,
  // which is the behaviour of the rsym that wrote the file.
  bool absent_in_older_files = false;
  // The stored field (exactly one of these, or none for a derived entry).
  double DetectParameters::*real = nullptr;
  int DetectParameters::*integer = nullptr;
  std::uint64_t DetectParameters::*unsigned_integer = nullptr;
  // The JSON value of a derived entry.
  double (DetectParameters::*json_value)() const = nullptr;

  bool settable() const { return flag != nullptr; }
};

// Every parameter, in JSON order.
const std::vector<DetectParameterField>& detect_parameter_table();

// The --help sections of the settable entries, in display order: the few options most runs
// set, then one section per stage they tune, the budgets, the mesh preparation, performance.
const std::vector<std::string>& detect_parameter_groups();

// Parses a to_json() text (any number form that reads back as the same value, so files written
// with 17 significant digits read as well): the table's keys in table order. A key marked
// absent_in_older_files that the text lacks keeps its default, so the files of an older rsym,
// written before that parameter existed, still read; any other key missing, an unknown key or
// one out of order is an error. Fixed and settable fields are
// set; each derived value must equal the one the parsed fields give. Throws
// std::invalid_argument with a one-line message.
DetectParameters parameters_from_json(const std::string& json);

// Whether a stored `parameters` text holds exactly the values of `parameters` (same keys in the
// same order, none missing, every number equal); false when the text does not parse.
bool same_parameters(const std::string& json, const DetectParameters& parameters);

}  // namespace rsym

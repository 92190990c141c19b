// The parameter table (engine/detect_parameters.h): the stored JSON (keys, order, number form),
// its parser and the resume comparison, and the kernel Options built from the parameters
// (engine/kernel_options.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/detect_parameters.h"
#include "engine/kernel_options.h"

using namespace rsym;

namespace {

// The `parameters` attribute as written with 17 significant digits (%.17g), default parameters.
const char* const kLongFormDefaults =
    "{\"target_area\": 100, \"radius_fraction\": 0.10000000000000001, \"spacing_fraction\": 0.10000000000000001, "
    "\"table_radius_factor\": 2, \"seed\": 1, \"max_samples\": 0, \"remesh_edge_length\": 0, \"max_faces\": 400000, "
    "\"rows_per_block\": 256, \"R\": 5.6418958354775626, \"r\": 0.56418958354775628, "
    "\"sample_spacing\": 0.056418958354775631, \"table_radius\": 1.1283791670955126, "
    "\"slippage_threshold\": -1, \"slippage_slide_length\": 12, \"seed_threshold_factor\": 2.0000000000000002e-05, "
    "\"slippage_eigenvalues\": 6, \"epsilon_factor\": 2, "
    "\"candidate_spacing_fraction\": 1, \"max_candidates\": 400, \"target_spacing_fraction\": 0.25, "
    "\"wks_tolerance\": 0.14999999999999999, \"best_matches\": 8, \"context_rings\": 8, "
    "\"wks_max_energy_factor\": 1, \"alignments_per_pair\": 2, \"growth_radius_factor\": 5, "
    "\"max_region\": 4000, \"seeds_per_wave\": 16, \"coverage_spacings\": 2, \"seeds_per_source_turn\": 1, "
    "\"max_seeds_grown\": 0, \"max_grown_samples\": 250000, \"symmetry_map_extensions\": 16, \"symmetry_map_min_domain\": 0.5, \"symmetry_map_max_distortion\": 0.59999999999999998, \"symmetry_map_landmarks\": 24, \"symmetry_map_compositions\": 0, \"spectral_map_max_distortion\": 1.1999999999999999, \"spectral_map_above\": 0.14999999999999999, \"spectral_maps\": 1, \"sfe_sigma\": 0.029999999999999999, "
    "\"sfe_dimensions\": 10}";

// Every stored field set to a value unlike its default and unlike every other field's, with
// all 17 digits significant for the reals.
DetectParameters distinct_parameters() {
  DetectParameters p;
  int k = 0;
  for (const DetectParameterField& field : detect_parameter_table()) {
    ++k;
    if (field.real) p.*field.real = std::sqrt(2.0) / k + (p.*field.real);
    if (field.integer) p.*field.integer = 1000 + k;
  }
  p.seed = 18446744073709551557ull;  // beyond 2^53: exact only as an integer
  p.slippage_threshold = 1.0 / 3.0;   // >= 0: an override, stored as itself
  return p;
}

// Every stored field of a and b, by the table's member pointers.
void check_same_fields(const DetectParameters& a, const DetectParameters& b) {
  for (const DetectParameterField& field : detect_parameter_table()) {
    INFO(field.key);
    if (field.real) CHECK(a.*field.real == b.*field.real);
    if (field.integer) CHECK(a.*field.integer == b.*field.integer);
    if (field.unsigned_integer) CHECK(a.*field.unsigned_integer == b.*field.unsigned_integer);
  }
}

}  // namespace

TEST_CASE("the parameter table: the stored JSON keys, in their order", "[engine][parameters]") {
  const std::vector<std::string> expected = {
      "target_area", "radius_fraction", "spacing_fraction", "table_radius_factor", "seed", "max_samples", "remesh_edge_length",
      "max_faces", "rows_per_block", "R", "r", "sample_spacing", "table_radius", "slippage_threshold",
      "slippage_slide_length", "seed_threshold_factor", "slippage_eigenvalues", "epsilon_factor", "candidate_spacing_fraction", "max_candidates",
      "target_spacing_fraction", "wks_tolerance", "best_matches", "context_rings", "wks_max_energy_factor",
      "alignments_per_pair", "growth_radius_factor", "max_region", "seeds_per_wave", "coverage_spacings",
      "seeds_per_source_turn", "max_seeds_grown", "max_grown_samples", "symmetry_map_extensions", "symmetry_map_min_domain",
      "symmetry_map_max_distortion", "symmetry_map_landmarks", "symmetry_map_compositions",
      "spectral_map_max_distortion", "spectral_map_above", "spectral_maps", "sfe_sigma",
      "sfe_dimensions"};
  std::vector<std::string> keys;
  std::set<const void*> seen;
  for (const DetectParameterField& field : detect_parameter_table()) {
    keys.push_back(field.key);
    const int members = (field.real != nullptr) + (field.integer != nullptr) + (field.unsigned_integer != nullptr);
    INFO(field.key);
    CHECK(members <= 1);
    CHECK((members == 1 || field.json_value != nullptr));
    const auto& groups = detect_parameter_groups();
    if (field.settable()) CHECK(std::find(groups.begin(), groups.end(), field.group) != groups.end());
    if (field.settable()) CHECK(std::string(field.flag).rfind("--", 0) == 0);
    if (field.settable() && !field.unsigned_integer) CHECK(field.min <= field.max);
  }
  CHECK(keys == expected);
  // The JSON holds the keys in the same order.
  const std::string json = DetectParameters().to_json();
  std::size_t at = 0;
  for (const std::string& key : expected) {
    INFO(key);
    const std::size_t found = json.find("\"" + key + "\": ", at);
    REQUIRE(found != std::string::npos);
    at = found + key.size();
  }
}

TEST_CASE("to_json prints numbers in shortest round-trip form", "[engine][parameters]") {
  const std::string json = DetectParameters().to_json();
  CHECK(json.rfind("{\"target_area\": 100, \"radius_fraction\": 0.1, \"spacing_fraction\": 0.1, ", 0) == 0);
  CHECK(json.find("\"wks_tolerance\": 0.15, ") != std::string::npos);
  CHECK(json.find("\"seed\": 1, ") != std::string::npos);
  CHECK(json.find("\"slippage_threshold\": -1, \"slippage_slide_length\": 12, \"seed_threshold_factor\": 2e-05, ") !=
        std::string::npos);
  CHECK(json.find("\"sfe_dimensions\": 10}") != std::string::npos);
  CHECK(json.find("0000000") == std::string::npos);
}

TEST_CASE("the stored JSON round-trips every parameter exactly", "[engine][parameters]") {
  const DetectParameters p = distinct_parameters();
  const std::string json = p.to_json();
  const DetectParameters back = parameters_from_json(json);
  check_same_fields(p, back);
  CHECK(back.to_json() == json);
  CHECK(same_parameters(json, p));
  CHECK(json.find("\"seed\": 18446744073709551557, ") != std::string::npos);

  // The default slippage threshold is stored as its sentinel (-1: the stretch rule); the value
  // in force depends on the shape's epsilon.
  const DetectParameters defaults;
  const DetectParameters parsed = parameters_from_json(defaults.to_json());
  CHECK(parsed.slippage_threshold == -1);
  CHECK(parsed.to_json() == defaults.to_json());
  CHECK(defaults.slippage_threshold_in_force(0.2) ==
        Approx(std::pow(0.2 / (defaults.slippage_slide_length * defaults.radius()), 2)));
  DetectParameters fixed;
  fixed.slippage_threshold = 1e-3;
  CHECK(fixed.slippage_threshold_in_force(0.2) == 1e-3);
}

TEST_CASE("resume compares parameter values, not their text", "[engine][parameters][resume]") {
  const DetectParameters defaults;
  CHECK(defaults.to_json() != kLongFormDefaults);
  CHECK(same_parameters(kLongFormDefaults, defaults));
  check_same_fields(parameters_from_json(kLongFormDefaults), parameters_from_json(defaults.to_json()));

  DetectParameters changed = defaults;
  changed.seed = 7;
  CHECK_FALSE(same_parameters(kLongFormDefaults, changed));
  changed = defaults;
  changed.wks_tolerance = std::nextafter(0.15, 1.0);  // one ulp
  CHECK_FALSE(same_parameters(kLongFormDefaults, changed));
  changed = defaults;
  changed.slippage_threshold = 0.02;
  CHECK_FALSE(same_parameters(kLongFormDefaults, changed));

  // The text of an older rsym, written before a parameter existed: it reads, that parameter at
  // its default, but a run of today does not resume over it.
  std::string text = kLongFormDefaults;
  DetectParameters later = defaults;
  later.spectral_maps = 7;
  const std::string key = "\"spectral_maps\": 7, ";
  const std::string with_later = later.to_json();
  REQUIRE(with_later.find(key) != std::string::npos);
  const std::string older = std::string(with_later).replace(with_later.find(key), key.size(), "");
  CHECK(parameters_from_json(with_later).spectral_maps == 7);
  check_same_fields(parameters_from_json(older), defaults);
  CHECK(parameters_from_json(older).spectral_maps == DetectParameters().spectral_maps);
  CHECK_FALSE(same_parameters(older, defaults));
  CHECK(same_parameters(defaults.to_json(), defaults));
  // Only the keys added since results files existed may be absent.
  CHECK_THROWS_WITH(parameters_from_json(std::string(text).replace(text.find("\"sfe_sigma\""),
                                                                 std::strlen("\"sfe_sigma\": 0.029999999999999999, "), "")),
                    Catch::Contains("expected key \"sfe_sigma\""));
  CHECK_THROWS_AS(parameters_from_json("{}"), std::invalid_argument);
  // Two keys swapped.
  const std::string swapped = std::string(text).replace(text.find("\"spectral_map_above\": 0.14999999999999999, \"spectral_maps\": 1"),
                                                        std::strlen("\"spectral_map_above\": 0.14999999999999999, \"spectral_maps\": 1"),
                                                        "\"spectral_maps\": 1, \"spectral_map_above\": 0.14999999999999999");
  CHECK_THROWS_AS(parameters_from_json(swapped), std::invalid_argument);

  // Not a to_json() text: a key renamed or out of order, a derived value that does not follow,
  // a wrong number type, trailing text.
  CHECK_FALSE(same_parameters(text.substr(0, text.size() - 1), defaults));
  CHECK_FALSE(same_parameters(text + "x", defaults));
  CHECK_FALSE(same_parameters("", defaults));
  CHECK_THROWS_WITH(parameters_from_json(std::string(text).replace(text.find("\"r\":"), 4, "\"q\":")),
                    Catch::Contains("expected key \"r\""));
  CHECK_THROWS_WITH(parameters_from_json(std::string(text).replace(text.find("5.6418958354775626"), 18, "5.64")),
                    Catch::Contains("\"R\" does not follow"));
  CHECK_THROWS_WITH(parameters_from_json(std::string(text).replace(text.find("\"max_faces\": 400000"), 19,
                                                                   "\"max_faces\": 4e5")),
                    Catch::Contains("\"max_faces\": not a number of its type"));
  CHECK_THROWS_AS(parameters_from_json(std::string(text).replace(text.find("\"seed\": 1"), 9, "\"seed\": -1")),
                  std::invalid_argument);
}

TEST_CASE("kernel options carry every detect parameter", "[engine][parameters]") {
  DetectParameters p = distinct_parameters();
  p.target_area = 3.0;  // scales R, r, s and R_t by 1 / sqrt(pi)

  const MeshPreparationOptions preparation = mesh_preparation_options(p);
  CHECK(preparation.target_area == p.target_area);
  CHECK(preparation.remesh_edge_length == p.remesh_edge_length);
  CHECK(preparation.max_faces == p.max_faces);
  CHECK(preparation.remesh_iterations == MeshPreparationOptions().remesh_iterations);

  const PoissonSamplingOptions sampling = poisson_sampling_options(p);
  CHECK(sampling.spacing == p.spacing());
  CHECK(sampling.seed == p.seed);
  CHECK(sampling.max_samples == p.max_samples);

  const SlippageOptions slippage = slippage_options(p);
  CHECK(slippage.radius == p.radius());
  CHECK(slippage.num_eigenvalues == p.slippage_eigenvalues);
  CHECK(slippage.min_disk_size == SlippageOptions().min_disk_size);

  DiscreteCandidatesOptions candidates = discrete_candidates_options(p);
  CHECK(candidates.radius == p.radius());
  CHECK(candidates.max_descriptor_distance == p.wks_tolerance);
  CHECK(candidates.best_matches_per_sample == p.best_matches);
  CHECK(candidates.max_directions_per_pair == p.alignments_per_pair);
  CHECK(candidates.context_radius == p.table_radius());
  CHECK(candidates.context_rings == p.context_rings);
  CHECK(candidates.wave_kernel.max_energy_factor == p.wks_max_energy_factor);
  CHECK(candidates.wave_kernel.num_energies == WaveKernelOptions().num_energies);
  CHECK(candidates.match_separation == DiscreteCandidatesOptions().match_separation);
  p.context_rings = 0;  // no ring profiles: no context radius
  candidates = discrete_candidates_options(p);
  CHECK(candidates.context_radius == 0.0);
  CHECK(candidates.context_rings == 0);

  const double spacing = 0.0123, epsilon = 0.0456;
  const RegionGrowingOptions growing = region_growing_options(p, spacing, epsilon);
  CHECK(growing.radius == p.radius());
  CHECK(growing.table_radius == p.table_radius());
  CHECK(growing.spacing == spacing);
  CHECK(growing.epsilon == epsilon);
  CHECK(growing.max_region == p.max_region);
  CHECK(growing.max_growth_distance == p.growth_radius_factor * p.radius());
  CHECK(growing.max_checks == RegionGrowingOptions().max_checks);

  const SeedCoverageOptions coverage = seed_coverage_options(p, spacing);
  CHECK(coverage.position_tolerance == p.coverage_spacings * spacing);
  CHECK(coverage.angle_tolerance == SeedCoverageOptions().angle_tolerance);

  const SymmetryMapOptions maps = symmetry_map_options(p);
  CHECK(maps.agreement_distance == p.radius());
  CHECK(maps.min_domain_fraction == p.symmetry_map_min_domain);

  const SpectralSymmetryOptions spectral = spectral_symmetry_options(p);
  CHECK(spectral.radius == p.radius());
  CHECK(spectral.seed == p.seed);
  CHECK(spectral.max_maps == p.spectral_maps);

  SymmetryFactoredEmbeddingOptions embedding = symmetry_factored_embedding_options(p, 1 << 20);
  CHECK(embedding.sigma == p.sfe_sigma);
  CHECK(embedding.diameter == 2 * p.intrinsic_radius());
  CHECK(embedding.num_eigenpairs == p.sfe_dimensions);
  embedding = symmetry_factored_embedding_options(p, 7);  // fewer samples than dimensions
  CHECK(embedding.num_eigenpairs == 7);
}

TEST_CASE("default detect parameters give the kernels' own defaults", "[engine][parameters]") {
  const DetectParameters p;
  const DiscreteCandidatesOptions candidates = discrete_candidates_options(p);
  const DiscreteCandidatesOptions kernel;
  CHECK(candidates.max_descriptor_distance == kernel.max_descriptor_distance);
  CHECK(candidates.max_directions_per_pair == kernel.max_directions_per_pair);
  CHECK(candidates.best_matches_per_sample == kernel.best_matches_per_sample);
  CHECK(candidates.context_rings == kernel.context_rings);
  CHECK(candidates.wave_kernel.max_energy_factor == kernel.wave_kernel.max_energy_factor);
  CHECK(region_growing_options(p, 1, 1).max_region == RegionGrowingOptions().max_region);
  CHECK(symmetry_map_options(p).min_domain_fraction == SymmetryMapOptions().min_domain_fraction);
  CHECK(slippage_options(p).num_eigenvalues == SlippageOptions().num_eigenvalues);
  CHECK(poisson_sampling_options(p).seed == PoissonSamplingOptions().seed);
  const SymmetryFactoredEmbeddingOptions embedding = symmetry_factored_embedding_options(p, 1 << 20);
  CHECK(embedding.sigma == SymmetryFactoredEmbeddingOptions().sigma);
  CHECK(embedding.num_eigenpairs == SymmetryFactoredEmbeddingOptions().num_eigenpairs);
  const MeshPreparationOptions preparation = mesh_preparation_options(p);
  CHECK(preparation.target_area == MeshPreparationOptions().target_area);
  CHECK(preparation.max_faces == MeshPreparationOptions().max_faces);
}

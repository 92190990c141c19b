#include "engine/kernel_options.h"

#include <algorithm>

namespace rsym {

MeshPreparationOptions mesh_preparation_options(const DetectParameters& p) {
  MeshPreparationOptions options;
  options.target_area = p.target_area;
  options.remesh_edge_length = p.remesh_edge_length;
  options.max_faces = p.max_faces;
  return options;
}

PoissonSamplingOptions poisson_sampling_options(const DetectParameters& p) {
  PoissonSamplingOptions options;
  options.spacing = p.spacing();
  options.seed = p.seed;
  options.max_samples = p.max_samples;
  return options;
}

SlippageOptions slippage_options(const DetectParameters& p) {
  SlippageOptions options;
  options.radius = p.radius();
  options.num_eigenvalues = p.slippage_eigenvalues;
  return options;
}

DiscreteCandidatesOptions discrete_candidates_options(const DetectParameters& p) {
  DiscreteCandidatesOptions options;
  options.radius = p.radius();
  options.max_directions_per_pair = p.alignments_per_pair;
  options.max_descriptor_distance = p.wks_tolerance;
  options.best_matches_per_sample = p.best_matches;
  options.context_radius = p.context_rings > 0 ? p.table_radius() : 0.0;
  options.context_rings = p.context_rings;  // checked by the kernel only when the radius is > 0
  options.wave_kernel.max_energy_factor = p.wks_max_energy_factor;
  return options;
}

RegionGrowingOptions region_growing_options(const DetectParameters& p, double spacing, double epsilon) {
  RegionGrowingOptions options;
  options.radius = p.radius();
  options.table_radius = p.table_radius();
  options.epsilon = epsilon;
  options.spacing = spacing;
  options.max_region = p.max_region;
  options.max_growth_distance = p.growth_radius_factor * p.radius();
  return options;
}

SeedCoverageOptions seed_coverage_options(const DetectParameters& p, double spacing) {
  SeedCoverageOptions options;
  options.position_tolerance = p.coverage_spacings * spacing;
  return options;
}

CandidateSelectionOptions candidate_selection_options(const DetectParameters& p) {
  CandidateSelectionOptions options;
  options.candidate_spacing = p.candidate_spacing_fraction * p.radius();
  options.max_candidates = p.max_candidates;
  options.target_spacing = p.target_spacing_fraction * p.radius();
  options.rank_every_source = p.seeds_per_source_turn > 0;
  return options;
}

SymmetryMapOptions symmetry_map_options(const DetectParameters& p) {
  SymmetryMapOptions options;
  options.agreement_distance = p.radius();
  options.min_domain_fraction = p.symmetry_map_min_domain;
  options.max_distortion = p.symmetry_map_max_distortion * p.radius();
  return options;
}

LandmarkSymmetryMapOptions landmark_symmetry_map_options(const DetectParameters& p) {
  LandmarkSymmetryMapOptions options;
  options.radius = p.radius();
  options.landmarks = p.symmetry_map_landmarks;
  return options;
}

SpectralSymmetryOptions spectral_symmetry_options(const DetectParameters& p) {
  SpectralSymmetryOptions options;
  options.radius = p.radius();
  options.seed = p.seed;
  options.max_maps = std::max(1, p.spectral_maps);
  return options;
}

SymmetryFactoredEmbeddingOptions symmetry_factored_embedding_options(const DetectParameters& p, int num_samples) {
  SymmetryFactoredEmbeddingOptions options;
  options.sigma = p.sfe_sigma;
  options.diameter = 2 * p.intrinsic_radius();
  options.num_eigenpairs = std::min<int>(p.sfe_dimensions, num_samples);
  return options;
}

}  // namespace rsym

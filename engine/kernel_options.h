// The Options of each kernel the detect graph runs, built from the detect parameters
// (engine/detect_parameters.h): the one place where a parameter of the command line becomes a
// field of a kernel (in mesh units; DetectParameters holds fractions of R and r). Fields a
// function does not set keep the kernel's defaults.
#pragma once

#include "engine/detect_parameters.h"
#include "io/mesh_preparation.h"
#include "kernels/candidate_selection.h"
#include "kernels/discrete_candidates.h"
#include "kernels/isometric_region_growing.h"
#include "kernels/landmark_symmetry_map.h"
#include "kernels/poisson_sampling.h"
#include "kernels/seed_coverage.h"
#include "kernels/symmetry_maps.h"
#include "kernels/slippage_analysis.h"
#include "kernels/spectral_symmetry.h"
#include "kernels/symmetry_factored_embedding.h"

namespace rsym {

// Sources thinned to candidate_spacing_fraction * r (at most max_candidates), targets to
// target_spacing_fraction * r; every source ranked when sources take turns in the seed order.
CandidateSelectionOptions candidate_selection_options(const DetectParameters& p);

// Scaling to target_area, optional remeshing to remesh_edge_length under max_faces.
MeshPreparationOptions mesh_preparation_options(const DetectParameters& p);

// Samples s = spacing() apart, visited in the order drawn from seed.
PoissonSamplingOptions poisson_sampling_options(const DetectParameters& p);

// Disks of radius r, slippage_eigenvalues smallest eigenvalues each.
SlippageOptions slippage_options(const DetectParameters& p);

// Point and direction pruning at radius r: tau, k, alignments per pair, the WKS energy grid's
// top, and the ring profiles over R_t (radius 0, i.e. none, when context_rings is 0).
DiscreteCandidatesOptions discrete_candidates_options(const DetectParameters& p);

// Growth at radius r over rows of radius R_t. spacing: the samples' measured spacing
// (effective_sample_spacing of the rows); epsilon: the stretch tolerance of Eq. 2 in mesh units
// (epsilon_factor * spacing in the engine). Growth stops growth_radius_factor * r from the seed (0: never).
RegionGrowingOptions region_growing_options(const DetectParameters& p, double spacing, double epsilon);

// Targets agree within coverage_spacings * spacing (spacing: as for region_growing_options).
SeedCoverageOptions seed_coverage_options(const DetectParameters& p, double spacing);

// Symmetry maps: images agree within r (the images of a point under two different symmetries
// lie farther apart, except near their fixed sets, while two partial maps of one symmetry
// differ by the growth's placement error, several epsilon far from their seeds); a map is
// reported when it covers symmetry_map_min_domain of the samples.
SymmetryMapOptions symmetry_map_options(const DetectParameters& p);
LandmarkSymmetryMapOptions landmark_symmetry_map_options(const DetectParameters& p);
SpectralSymmetryOptions spectral_symmetry_options(const DetectParameters& p);

// sigma and diam = 2 R; sfe_dimensions eigenpairs, at most num_samples (the rows of C~).
SymmetryFactoredEmbeddingOptions symmetry_factored_embedding_options(const DetectParameters& p, int num_samples);

}  // namespace rsym

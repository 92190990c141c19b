// Parameters of one `rsym detect` run; every field is echoed and stored (as JSON) in the file.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

namespace rsym {

struct DetectParameters {
  double target_area = 100.0;      // Section 5: every surface is scaled to area 100
  double radius_fraction = 0.1;    // r = radius_fraction * R, R = sqrt(area / pi)
  double spacing_fraction = 0.1;   // s = spacing_fraction * r (Section 5.1: s = 0.1 r)
  double table_radius_factor = 2;  // R_t = factor * r: 2 r, the diameter of an r-disk
  std::uint64_t seed = 1;          // Poisson-disk visiting order
  double remesh_edge_length = 0;   // 0: keep the input triangles (area-100 units otherwise)
  int max_faces = 400000;          // cap on the remeshed face count
  int rows_per_block = 256;        // geodesic rows / disks per parallel block (memory / latency)
  double slippage_threshold = -1;  // < 0: default_slippage_threshold(radius_fraction)
  int slippage_eigenvalues = 6;    // smallest eigenvalues of A kept per sample (>= 4)
  double epsilon_factor = 2.0;     // epsilon of Eq. 2 = factor x the samples' actual spacing; with
                                   // every disk checked pair by pair, 1 loses the posed shapes'
                                   // maps (docs/DISCRETE.md, "Region growing")
  double candidate_spacing_fraction = 1.0;  // non-slippable samples are thinned to r apart ...
  int max_candidates = 400;        // ... and at most this many enter the pairwise search
  double target_spacing_fraction = 0.25;  // their matches are sought among the non-slippable
                                   // samples thinned to r / 4 apart (kernels/discrete_candidates.h:
                                   // a seed's target must be the sample nearest the true image)
  double wks_tolerance = 0.15;      // tau: scale-free WKS distance of kept point pairs (0.07 until
                                   // sources took turns in the seed order: docs/DISCRETE.md)
  int best_matches = 8;            // k: each candidate keeps its k best targets within tau
  double wks_max_energy_factor = 1.0;  // top of the WKS energy grid, E_max = min(f / h^2, (8 / r)^2)
                                   // (kernels/wave_kernel.h; 2 helps TOSCA, hurts the arms: docs/DISCRETE.md)
  int context_rings = 8;           // a source's kept targets are ranked by their geodesic ring
                                   // profiles over R_t, in this many rings, before WKS (0: by WKS
                                   // alone, the order before; kernels/geodesic_ring_profile.h)
  int alignments_per_pair = 2;     // seeds per (pair, orientation): the best distinct alignments
  double growth_radius_factor = 5.0;  // a region grows at most 5 r from its seed (cost bound;
                                   // pairs need their whole r-disk inside, so >= 2 r; TOSCA's
                                   // mirror maps reach farther: recall 0.109 at 2.5 r, 0.162 at 5 r)
  int max_region = 4000;           // a grown region stops at this many samples (cost bound)
  int seeds_per_wave = 16;         // seeds grown in parallel before coverage is updated (results
                                   // depend on it, never on the thread count)
  double coverage_spacings = 2.0;  // a kept map explains seeds whose target is within this many
                                   // sample spacings of its image (kernels/seed_coverage.h)
  int seeds_per_source_turn = 1;   // seed order: each source offers this many of its best seeds per
                                   // turn, sources in rigidity order (0: all of a source's seeds
                                   // before the next source's, the order before; docs/DISCRETE.md)
  int max_seeds_grown = 0;         // cost bound per shape: seeds grown at most, best first (0: no bound)
  int max_grown_samples = 250000;  // cost bound per shape: no wave starts once the grown regions
                                   // hold this many samples in all (0: no bound). A bound on the
                                   // work, not on the seeds; it binds on every benchmark set
                                   // (TOSCA grows a median of 1,392 of 9,975 seeds; README).
  double sfe_sigma = 0.03;         // Section 4.2: C~ = exp(-(S / (sigma diam))^2)
  int sfe_dimensions = 10;         // eigenpairs of the symmetry-factored embedding

  double intrinsic_radius() const { return std::sqrt(target_area / 3.14159265358979323846); }
  double radius() const { return radius_fraction * intrinsic_radius(); }
  double spacing() const { return spacing_fraction * radius(); }
  double table_radius() const { return table_radius_factor * radius(); }
  // The slippage threshold in force: the override, or the documented default rule.
  double effective_slippage_threshold() const;

  // All fields as one JSON object (stable key order), for the `parameters` attribute.
  std::string to_json() const;
};

}  // namespace rsym

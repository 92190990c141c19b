#include "engine/detect_parameters.h"

#include <cstdio>

#include "kernels/slippage_analysis.h"

namespace rsym {

std::string DetectParameters::to_json() const {
  char buffer[2048];
  std::snprintf(buffer, sizeof buffer,
                "{\"target_area\": %.17g, \"radius_fraction\": %.17g, \"spacing_fraction\": %.17g, "
                "\"table_radius_factor\": %.17g, \"seed\": %llu, \"remesh_edge_length\": %.17g, "
                "\"max_faces\": %d, \"rows_per_block\": %d, \"R\": %.17g, \"r\": %.17g, "
                "\"sample_spacing\": %.17g, \"table_radius\": %.17g, "
                "\"slippage_threshold\": %.17g, \"slippage_eigenvalues\": %d, "
                "\"epsilon_factor\": %.17g, \"candidate_spacing_fraction\": %.17g, "
                "\"max_candidates\": %d, \"target_spacing_fraction\": %.17g, \"wks_tolerance\": %.17g, \"best_matches\": %d, \"context_rings\": %d, \"wks_max_energy_factor\": %.17g, \"alignments_per_pair\": %d, \"growth_radius_factor\": %.17g, \"max_region\": %d, \"seeds_per_wave\": %d, "
                "\"coverage_spacings\": %.17g, \"seeds_per_source_turn\": %d, \"max_seeds_grown\": %d, \"max_grown_samples\": %d, "
                "\"sfe_sigma\": %.17g, \"sfe_dimensions\": %d}",
                target_area, radius_fraction, spacing_fraction, table_radius_factor,
                static_cast<unsigned long long>(seed), remesh_edge_length, max_faces,
                rows_per_block, intrinsic_radius(), radius(), spacing(), table_radius(),
                effective_slippage_threshold(), slippage_eigenvalues, epsilon_factor,
                candidate_spacing_fraction, max_candidates, target_spacing_fraction, wks_tolerance, best_matches, context_rings, wks_max_energy_factor, alignments_per_pair, growth_radius_factor, max_region, seeds_per_wave, coverage_spacings,
                seeds_per_source_turn, max_seeds_grown, max_grown_samples, sfe_sigma,
                sfe_dimensions);
  return buffer;
}

double DetectParameters::effective_slippage_threshold() const {
  return slippage_threshold >= 0 ? slippage_threshold : default_slippage_threshold(radius_fraction);
}

}  // namespace rsym

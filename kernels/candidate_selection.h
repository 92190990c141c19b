// Which samples enter the discrete search (paper Section 4.1): the paper "samples a subset of
// the surface points left after removing all slippable points". The 0-slippable samples are
// ranked by rigidity, thinned to the candidate spacing (the sources of the pairwise search),
// and separately, more finely, to the target spacing (the samples a source may be sent onto).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kernels/geodesic_table.h"

namespace rsym {

struct CandidateSelectionOptions {
  double candidate_spacing = 0;  // sources lie at least this far apart (mesh units; 0: all)
  int max_candidates = 0;        // at most this many sources, most rigid first
  double target_spacing = 0;     // targets lie at least this far apart (mesh units; 0: all)
  // Seed order between sources: true ranks every other non-slippable sample after the
  // candidates, in rigidity order (sources taking turns); false leaves them tied after the
  // candidates (kernels/seed_order.h).
  bool rank_every_source = true;
};

struct CandidateSelection {
  std::vector<int> non_slippable;  // the 0-slippable samples, most rigid first
  std::vector<int> candidates;     // the sources, increasing sample index
  std::vector<int> targets;        // the targets, increasing sample index
  // S: each sample's rank in the seed order between sources (0 first); S for unranked samples.
  std::vector<int> source_rank;
};

// Rigidity of a disk: its third normalized eigenvalue mu3 (Eq. 9; the larger, the farther the
// disk from any continuous isometry, Section 3.2), 0 where it is not finite.
// eigenvalues: S x k (k >= 1), ascending per row.
double disk_rigidity(const Eigen::MatrixXd& eigenvalues, int sample);

// Greedy thinning: walks `ordered` and takes a sample unless a taken one lies closer than
// `spacing` in the table (0 takes every sample), until `cap` are taken. Returns them in walk
// order.
std::vector<int> thin_samples(const GeodesicTable& table, const std::vector<int>& ordered, double spacing,
                              int cap);

// slippability: S classes (0..3); eigenvalues: S x k normalized spectra (slippage_analysis.h).
CandidateSelection select_candidates(const GeodesicTable& table, const std::vector<std::uint8_t>& slippability,
                                     const Eigen::MatrixXd& eigenvalues, const CandidateSelectionOptions& options);

}  // namespace rsym

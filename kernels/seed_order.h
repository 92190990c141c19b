// The order in which region-growing seeds (paper Section 4.1) are grown, best first.
//
// Growth has a per-shape budget (engine/detect_parameters.h: max_grown_samples), so the order
// decides which seeds are grown at all. A seed's own quality comes from its source's
// candidates: the context distance of its pair (geodesic ring profiles over R_t,
// geodesic_ring_profile.h; 0 for every seed when it is off), then the descriptor distance
// (WKS, Eq. 11 at x = y), then the disk-wide WKM mismatch of its alignment (Eq. 12-13).
// Between sources, the more rigid source goes first (Section 3.2).
//
// Sources take turns: each offers its `seeds_per_turn` best seeds not offered yet, every
// source in rigidity order, before any source offers more. With seeds_per_turn 0 a source
// offers all of its seeds in its one turn. Taking turns spends the budget over the whole
// shape; with all of a source's seeds first, the budget runs out on the few most rigid
// sources (docs/DISCRETE.md, "Seed order and tau").
#pragma once

#include <vector>

#include "kernels/discrete_candidates.h"

namespace rsym {

// seeds: the candidates' seeds (any order). source_rank: S, the rigidity position of each
// sample (0 = most rigid; ties allowed). Returns a permutation of 0..seeds.size()-1, best seed
// first; deterministic (exact ties keep the seeds' grouping by source, then their index).
std::vector<int> order_seeds(const std::vector<RegionGrowingSeed>& seeds, const std::vector<int>& source_rank,
                             int seeds_per_turn);

}  // namespace rsym

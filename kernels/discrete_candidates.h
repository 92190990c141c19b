// Candidate point pairs and region-growing seeds for discrete (eps, r)-symmetries (paper,
// Section 4.1, Eq. 11-13; thresholds Section 5.3).
//
// The search space of Section 4.1 is every oriented match (s, t, direction alignment,
// orientation) of two non-slippable samples. It is pruned in two steps before the isometric
// region growing (Brunton et al.) is run on what is left:
//  1. Point pruning. Pairs closer than 2 r are not symmetries of interest and are skipped.
//     The others are compared by their LOCAL Wave Kernel Signature (WKS over the geodesic
//     r-disk, wave_kernel.h); a pair survives if its WKS distance is <= tau and it is among
//     the k best matches of one of its two samples.
//  2. Direction pruning (Eq. 12-13). Over the r-disk U of s the Wave Kernel Map WKM(s, x)
//     (Eq. 11) peaks at s_max; an isometry f with f(s) = t sends s_max to a point t_dir of the
//     disk of t with the same WKM value (dir_s), and symmetrically t_max to some s_dir (dir_t).
//     Each such direction pair (x at s, y at t) fixes the rotation of the tangent planes:
//     angle = theta_t(y) - orientation * theta_s(x), for both orientations.
//  3. Alignment scoring (beyond the paper, see below): every candidate alignment is scored
//     by the disk-wide WKM mismatch E, refined to the local minimum of E, and the best
//     max_directions_per_pair distinct alignments per (pair, orientation) become seeds.
//
// Choices that go beyond the paper's text (all scale-free, see the Options comments):
//  * WKM comparison (Eq. 13). The WKM is one value per energy. s_max / t_max maximize the
//    band-summed scalar W(s, x) = sum_e WKM_e(s, x); the match |WKM(t, t_dir) - WKM(s, s_max)|
//    <= tau_d is evaluated on the whole vector over the energies as the relative L2 distance
//    ||a - b|| / (||a|| + ||b||) (as wave_kernel_signature_distance), so tau_d, like tau, is
//    independent of the model's area and resolution (the paper's absolute 1e-3 / 1e-10 are
//    model-specific), and a vector pins a point down much better than one scalar.
//  * An isometry preserves d(s, s_max): t_dir must lie at the same geodesic distance from t
//    (up to direction_distance_tolerance edge lengths). Without this the level set of Eq. 13
//    is a curve in the disk and yields directions that no isometry realizes.
//  * s_max is searched at distance >= min_direction_radius * r from the centre (the WKM of the
//    centre with itself is trivially maximal near the centre, and a direction to a point close
//    to the centre is poorly resolved on the mesh).
//  * Why step 3. On coarse disks (arms_body at r = 0.1 R, r / h = 4) the single-point test of
//    Eq. 13 does not determine the alignment. WKM(s, .) couples the centre only to
//    eigenfunctions that do not vanish there (the radial ones on a near-isotropic disk), so it
//    is nearly rotation invariant around s and its anisotropy is below the mesh noise: for
//    most kept pairs whose target is the true image of the source, none of the clustered
//    Eq. 13 alignments is the true one. Step 3 compares the WHOLE disk:
//        E(o, a) = sqrt( sum_x ||W_s(x) - W_t(y)||^2 / sum_x (||W_s(x)||^2 + ||W_t(y)||^2) ),
//    x over the disk points of s (log-map coordinates (d, theta)), y = the log-map point
//    (d, o theta + a) of t, W the WKM vectors interpolated over one cell (max(h, r / 8)) on
//    both sides. Starts: the Eq. 13 alignments plus the local minima of a sweep of a (every
//    alignment_sweep_step); each is refined by step halving to 0.5 deg. With it every ordered
//    tip pair of arms_body keeps a seed near the true alignment
//    (tests/kernels/test_discrete_candidates.cpp; the measured shares are in docs/DISCRETE.md,
//    "Alignment scoring"). On such coarse, near-isotropic disks the remaining ambiguity is
//    left to the region growing.
//  * The k-best rule of the point pruning is applied after a non-maximum suppression: a target
//    t is taken only if no better-matching target of s lies within match_separation * r of t.
//    Otherwise, on a shape with m congruent parts, the k best matches of a sample may all be
//    the neighbours of ONE copy of its true image and the other copies are lost.
#pragma once

#include <atomic>

#include <vector>

#include "kernels/angles.h"
#include "kernels/geodesic_table.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/wave_kernel.h"

namespace rsym {

// The seed of one isometric region growing (consumed by kernels/isometric_region_growing.h):
// the map sends sample `source` to sample `target`, and a direction at angle a (source's
// tangent frame) to the direction orientation * a + angle at target (target's frame).
// orientation +1 preserves, -1 reverses orientation.
struct RegionGrowingSeed {
  int source;
  int target;
  double angle;                // radians in [0, 2 pi)
  int orientation;             // +1 or -1
  double descriptor_distance;  // WKS distance of (source, target) (point pruning, Eq. 11 at x = y)
  double direction_distance = 0;  // disk-wide WKM mismatch E of the alignment (see file comment)
  double context_distance = 0;    // ring profile distance of (source, target), 0 when not computed
};

struct CandidatePair {
  int source;
  int target;
  double descriptor_distance;  // wave_kernel_signature_distance of the two local WKS
  // ring_profile_distance of the two geodesic ring profiles (geodesic_ring_profile.h) over
  // context_radius; 0 when context_radius is 0. It orders seeds (seed_order.h), never prunes.
  double context_distance = 0;
};

struct DiscreteCandidatesOptions {
  double radius = 0;  // r (mesh units), required (> 0)
  // Energy grid of the local WKS / WKM; ONE grid per shape, from r and the mesh's mean edge
  // length (wave_kernel_energies). Defaults: the paper's M = 100 energies.
  WaveKernelOptions wave_kernel;

  // --- Point pruning (Section 4.1).
  // Keep, per candidate sample, its k best matches by WKS distance ...
  // 8: on arms_body (5 congruent tips) the true images of a tip sample are 4 separated places,
  // so k must exceed the number of copies; 8 leaves room for near-ties between neighbours.
  int best_matches_per_sample = 8;
  // ... that are also within tau (scale-free WKS distance, wave_kernel_signature_distance).
  // 0.15, rsym detect's --wks-tolerance: chosen with sources taking turns in the seed order
  // (kernels/seed_order.h; docs/DISCRETE.md, "Seed order and tau").
  double max_descriptor_distance = 0.15;
  // Non-maximum suppression radius, in units of r: a target is skipped when a better target of
  // the same source lies within match_separation * r of it (table rows, sample-level). 0
  // disables it. 0.5: the k matches of a sample spread over distinct places (copies) instead
  // of crowding around the best one; the true image is within r/2 of the kept target, which
  // the other source samples nearby cover exactly (every source gets its own best target).
  double match_separation = 0.5;
  // Pairs closer than this (mesh units) are skipped. 0 (default): every t listed in row s of
  // the geodesic table (d(s, t) <= R_t, the engine builds it with R_t = 2 r) is too close.
  // > 0: only listed t with d(s, t) < min_pair_distance are skipped (must be <= the table's
  // R_t, since farther pairs are not listed). Samples not listed in row s, in particular
  // samples of other connected components, are always paired.
  double min_pair_distance = 0;

  // --- Context of a kept pair (beyond the paper; geodesic_ring_profile.h).
  // Radius (mesh units) of the geodesic ring profiles compared for every kept pair; must not
  // exceed the table's R_t (the rows hold nothing farther). 0 (the kernel's default) skips
  // them. The engine passes R_t = 2 r.
  double context_radius = 0;
  // Rings of the profile. 8: rings r/4 wide at R_t = 2 r (2.5 s; one to one and a half edges
  // on the benchmark meshes, where every vertex is a sample), so a ring holds tens of samples
  // and one sample's placement barely moves it (docs/DISCRETE.md, "Ranking a source's targets
  // by their context").
  int context_rings = 8;

  // --- Direction pruning (Eq. 12-13).
  // tau_d: relative L2 distance between the WKM vectors (over the energies) of the two points
  // of a direction pair. Scale-free like tau. Measured on arms_body: the true direction pairs
  // of true tip pairs have mismatch median 0.04, 90 % 0.07; 0.15 keeps them with margin (the
  // Eq. 13 pairs are only start angles of the alignment refinement, so a loose tau_d costs
  // time, not seeds).
  double direction_tolerance = 0.15;
  // s_max, t_max and the direction partners are patch vertices at geodesic distance in
  // [min_direction_radius * r, r] from the centre. 1/3: closer, the direction
  // to a vertex is resolved to no better than h / d radians.
  double min_direction_radius = 1.0 / 3.0;
  // |d(t, t_dir) - d(s, s_max)| <= direction_distance_tolerance * h (h = mean edge length):
  // one ring of vertices around the circle of the right radius.
  double direction_distance_tolerance = 1.0;
  // Alignments of one (pair, orientation) closer than this (radians) are one (the Eq. 13
  // start angles are clustered with it too); 10 degrees.
  double angle_cluster_tolerance = 10.0 * kPi / 180.0;
  // Cap per (pair, orientation): the distinct alignments (farther apart than
  // angle_cluster_tolerance) with the smallest alignment mismatch E. 2, rsym detect's
  // --alignments-per-pair: near-isotropic parts (arm tips) have several near-equal minima of E,
  // and the seed order tries every source's best seeds before any source's worse ones.
  int max_directions_per_pair = 2;
  // Energies used in the WKM vectors of direction pruning: every stride-th of the grid. The
  // WKS bands overlap (sigma = 7 grid steps), so a stride of 4 loses nothing measurable and
  // cuts the stored WKM rows (float) by 4x.
  int energy_stride = 4;

  // --- Alignment scoring (beyond Eq. 13, see the file comment).
  // Sweep step of the alignment angle (radians), 10 deg (the refinement starts at half of it);
  // 0 disables the sweep (Eq. 13 starts only).
  double alignment_sweep_step = 10.0 * kPi / 180.0;
  // Seeds need a disk-wide WKM mismatch E <= this (1 = no limit).
  double max_alignment_mismatch = 1.0;
  // At most this many disk points (every k-th in patch order) enter E: bounds the cost per
  // score on fine meshes (a disk at r / h = 4 has ~50 points at distance >= r / 3).
  int max_alignment_points = 96;
};

// What find_discrete_candidates has done so far, for a progress display on another thread:
// step 1 describes the disks (done / total disks), step 2 prunes points (sources), step 3
// aligns the kept pairs (pairs). `done` and `total` restart at each step; a reader may see
// them one update apart.
struct DiscreteCandidatesProgress {
  std::atomic<int> step{0};
  std::atomic<long long> done{0};
  std::atomic<long long> total{0};
};

struct DiscreteCandidates {
  std::vector<int> candidate_samples;  // the non-slippable samples that entered (input order)
  // Ordered pairs (s, t) kept by point pruning, both (s, t) and (t, s), sorted by (s, t).
  std::vector<CandidatePair> pairs_after_descriptor;
  // After direction pruning, both orientations; sorted by (source, target), then orientation
  // +1 before -1, then increasing direction_distance.
  std::vector<RegionGrowingSeed> seeds;

  // Counts per step (for the report).
  int candidates_without_descriptor = 0;  // patch without faces or failed spectrum: skipped
  int target_samples = 0;                 // samples the candidates were matched against
  long long pairs_considered = 0;         // ordered (candidate, target) pairs farther than 2 r apart
  long long pairs_within_tau = 0;         // ... with WKS distance <= tau
  long long pairs_best_k = 0;             // ... among the k best (after suppression) of their source
  // pairs_after_descriptor.size(): the symmetric closure of pairs_best_k.
  long long direction_pairs = 0;  // |dir_s| + |dir_t| summed over the kept pairs (Eq. 13)
  long long angle_clusters = 0;   // distinct refined alignments over all (pair, orientation),
                                  // before the cap
};

// Point and direction pruning for the candidate samples (indices into sample_vertex; normally
// the 0-slippable samples thinned to r apart) against target_samples (normally the 0-slippable
// samples thinned much more finely; empty: the candidates themselves). Each candidate s is
// compared with every target t and keeps its k best; the kept pairs are closed symmetrically,
// so a target can also be a seed's source.
// Why the targets are denser than the sources: a seed sends s exactly onto t, so t must be
// the sample nearest the true image f(s). Candidates thinned to r apart sit at unrelated
// places on congruent parts (on arms_body the candidate nearest each tip is 0.28 to 0.5 from
// it, 2-4 spacings), and a seed pairing two of them starts the map off by up to r.
// rows: the geodesic table of ALL samples (R_t = 2 r), used for the
// "closer than 2 r" test and the suppression. Parallel over samples and pairs with oneTBB;
// the result is identical for every thread count. Throws InvalidInputException on bad options
// or indices. progress (optional) is updated as the work goes (DiscreteCandidatesProgress).
DiscreteCandidates find_discrete_candidates(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                            const GeodesicTable& rows,
                                            const std::vector<int>& candidate_samples,
                                            const DiscreteCandidatesOptions& options,
                                            const std::vector<int>& target_samples = {},
                                            DiscreteCandidatesProgress* progress = nullptr);

}  // namespace rsym

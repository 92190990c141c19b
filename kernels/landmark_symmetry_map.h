// A dense symmetry map of the whole surface from the correspondences of the partial maps:
// spectral consensus over the proposed correspondences, then geodesic-distance signatures.
//
// Region growing checks stretch within R_t only, so on a posed, near-isometric shape its maps
// stop short or drift across smooth parts, and the assembled maps (symmetry_maps.h) can miss
// the whole-surface symmetry although many partial maps propose correct correspondences. A
// symmetry f of the whole surface preserves every geodesic distance (Definition 1 with U the
// whole surface), so
//   1. consensus: among the proposed correspondences (a_i -> b_i) of one orientation, a true
//      symmetry's are mutually consistent, |d(a_i, a_j) - d(b_i, b_j)| < tol(i, j) / 2 with
//      tol = tolerance r + relative_tolerance max(d(a_i, a_j), d(b_i, b_j)) (poses bend the
//      long geodesics by a few percent), for pairs farther apart than r. The leading eigenvector of the affinity
//      W_ij = exp(-((d(a_i, a_j) - d(b_i, b_j)) / tol)^2) over pairs at least 2 r apart (Leordeanu and Hebert 2005, spectral
//      matching) ranks them; a hypothesis starts from one of the `starts` best ranked and adds,
//      in rank order, every correspondence consistent with all it holds, until `landmarks`;
//   2. signatures: with landmarks l_k -> f(l_k), every sample x gets the image
//      f(x) = argmin_y sum_k (d(l_k, x) - d(f(l_k), y))^2, its residual the RMS of that sum;
//   3. refinement (`refinements` times): the landmarks become the hypothesis's start and a
//      farthest-point sample of the samples whose residual is below the median, each with its
//      current image, so that they spread over the whole surface, and step 2 repeats.
// Of all hypotheses (each correspondence set, both orientations, each start) the one with the
// lowest median residual on `scoring_samples` evenly spread samples wins, unless its landmarks
// hardly move (median d(l_k, f(l_k)) below min_motion r: the identity fits every distance).
// Samples whose residual exceeds max_residual r lie outside the map's domain. Distances are
// edge-path (Dijkstra) distances over the whole mesh, from a sample to every sample.
//
// Work: one Dijkstra per distinct candidate sample and two per landmark of each refinement,
// plus one (scoring_samples x S x landmarks) matrix product per round and hypothesis, and one
// of S x S x landmarks for the winner. Hypotheses run in parallel and are independent, so the
// result does not depend on the thread count.
#pragma once

#include <optional>
#include <vector>

#include "kernels/halfedge_mesh.h"

namespace rsym {

// A correspondence source -> target (sample indices) proposed by partial map `map` of the
// given orientation (+1 preserving, -1 reversing).
struct SampleCorrespondence {
  int source = 0;
  int target = 0;
  int orientation = 1;
  int map = 0;
};

struct LandmarkSymmetryMapOptions {
  double radius = 0;                 // r (mesh units); required > 0
  double tolerance = 0.5;            // of r: the absolute part of the consensus tolerance
  double relative_tolerance = 0.05;  // of the distance: its relative part
  int max_candidates = 200;          // per correspondence set and orientation (the first ones)
  int starts = 4;                    // hypotheses per set and orientation
  int landmarks = 24;                // landmarks per hypothesis (at least 3 needed)
  int refinements = 2;
  int scoring_samples = 1024;        // samples (evenly spread) a hypothesis is scored on
  double min_motion = 2;             // of r: see the file comment
  double max_residual = 2;           // of r: per sample, beyond it outside the domain
};

struct LandmarkSymmetryMap {
  int orientation = 1;
  std::vector<int> image;          // S: image sample of each sample, -1 outside the domain
  int domain_size = 0;
  std::vector<int> members;        // distinct `map` ids of the consensus correspondences
};

// The best dense map (see the file comment) from `candidate_sets` (each a list of
// correspondences in priority order; their source and target are sample indices into
// sample_vertex, the S sample vertices of `mesh`), or nothing when no hypothesis has 3
// consistent correspondences and moves its landmarks. Throws std::invalid_argument on a bad
// option or a sample index out of range.
std::optional<LandmarkSymmetryMap> landmark_symmetry_map(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                                         const std::vector<std::vector<SampleCorrespondence>>& candidate_sets,
                                                         const LandmarkSymmetryMapOptions& options);

}  // namespace rsym

// A global intrinsic symmetry from the Laplace-Beltrami spectrum of the whole surface: an
// involutive functional map found by searching the eigenfunctions' signs and the rotations of
// near-degenerate eigenspaces, then refined (Ovsjanikov, Sun, Guibas, "Global intrinsic
// symmetries of shapes", SGP 2008; the refinement after Melzi et al., "ZoomOut", 2019).
//
// An isometry f of the whole surface commutes with the Laplace-Beltrami operator, so it maps
// each eigenspace onto itself: phi_i o f = sum_j C_ji phi_j with C block diagonal and
// orthogonal, C = diag(+-1) on simple eigenvalues. A reflection or a half turn is an
// involution, C^2 = I, so C is also symmetric. The partial maps of region growing check
// stretch within R_t only and can miss the whole-surface symmetry of a posed shape whose
// distances bend over long paths; the spectrum sees the shape at once. The search:
//   1. Phi: the first `eigenpairs` non-constant eigenfunctions (cotangent Laplacian, lumped mass,
//      wave_kernel.h) at the samples; the embedding e(x) = (phi_i(x) / sqrt(lambda_i)), i <
//      `search_eigenpairs` (the global point signature, which weighs the smooth functions most);
//   2. every non-identity sign vector s on those, scored on `queries` random samples by the mean
//      distance of diag(s) e(x) to its nearest e(y), divided by the mean displacement
//      |diag(s) e(x) - e(x)| (undivided, a flip of one tiny coordinate scores best: the identity);
//      the `sign_candidates` best by that score and the `plain_candidates` best undivided;
//   3. on each candidate, every run of eigenvalues less than `eigenvalue_gap` apart (relative) is
//      an eigenspace a symmetry may rotate: coordinate search, `sweeps` times, over orthogonal
//      involutions of the run (+-I; reflections of the plane at `plane_angles` angles for a
//      pair; +-Householder reflections in `householder_directions` random directions for more);
//   4. refinement on up to `refinement_samples` samples: for k in `refinement_sizes`,
//      `refinement_iterations` times, T = nearest neighbour of Phi_k C w among Phi_k w (w_i =
//      1 / sqrt(lambda_i)), A = Phi_k^T M Phi_k[T] (uniform quadrature over the samples), C =
//      the symmetric orthogonal matrix nearest A (an involution);
//   5. selection: `motion_landmarks` landmarks in farthest-point order over the refinement
//      samples (the extremities); candidates that move them a median geodesic distance below
//      `min_motion` r are identity-like and dropped, and so are those that leave more than
//      `max_fixed_share` of the refinement samples on themselves (an isometry of a connected
//      surface that fixes an open set is the identity, so a mirror fixes a curve only: such a
//      candidate is the identity on part of the surface); of the rest the least distorted on the
//      refinement samples (median |d(l, y) - d(f(l), f(y))| over the first
//      `distortion_landmarks` landmarks l, as symmetry_maps.h measures whole maps) gives the
//      first map, each sample sent to the nearest neighbour of Phi C w over all samples; up to
//      `max_maps` in all, least distorted first, each giving the same image as a map before it
//      on fewer than half of the refinement samples. A shape with several involutions (the
//      reflections and the half turn of a rotational shape) has one candidate per involution
//      the search reaches.
// The map is a hypothesis like the assembled ones: the engine measures its whole-surface
// distortion (symmetry_maps.h) and keeps it only under a bound.
//
// Work: one sparse shift-invert eigensolve of the whole mesh; for the signs,
// (2^search_eigenpairs) x `queries` x S multiply-adds (Gray-code order, one flip at a time); for
// each involution of a run of b eigenvalues at most `queries` x S x b (the samples visited in
// order of a lower bound, stopping where it exceeds the nearest found); per candidate and
// refinement step one dense (m x m x k) product, m = min(S, refinement_samples);
// `motion_landmarks` whole-surface geodesic solves; one (S x S x eigenpairs) product for the
// chosen map. Deterministic: random choices come from a fixed seed, parallel loops write
// disjoint results, so the map does not depend on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/halfedge_mesh.h"

namespace rsym {

struct SpectralSymmetryOptions {
  double radius = 0;               // r (mesh units); required > 0
  int eigenpairs = 40;             // non-constant eigenfunctions of the refinement's largest k
  int search_eigenpairs = 10;      // of them, the ones the sign search flips (2^n - 1 vectors)
  int queries = 200;               // random samples a sign vector is scored on
  int sign_candidates = 4;         // best by the divided score
  int plain_candidates = 3;        // best by the undivided score
  double eigenvalue_gap = 0.1;     // relative gap under which consecutive eigenvalues share a space
  int sweeps = 2;
  int plane_angles = 36;
  int householder_directions = 100;
  std::vector<int> refinement_sizes = {12, 16, 20, 25, 30, 40};
  int refinement_iterations = 2;
  int refinement_samples = 1500;
  int motion_landmarks = 16;
  int distortion_landmarks = 3;    // the first of them, for the selection's distortion
  double min_motion = 2;           // of r (as the consensus map's, landmark_symmetry_map.h)
  double max_fixed_share = 0.3;
  int max_maps = 1;                // distinct involutions returned, least distorted first
  std::uint64_t seed = 1;
};

struct SpectralSymmetryMap {
  int orientation = 1;       // +1 preserving, -1 reversing (a majority of sample triangles)
  std::vector<int> image;    // S: the image sample of each sample
  double orthogonality = 0;  // ||A||_F^2 / k of the chosen candidate (1: an isometry of the spectrum)
  double motion = 0;         // its landmarks' median geodesic motion, in r
  double refinement_distortion = 0;  // its distortion on the refinement samples, in r
  double fixed_share = 0;    // of the refinement samples, those that are their own image
  int candidates = 0;        // distinct candidates refined
};

// The spectral involutions of the surface `mesh` on its S samples (sample_vertex: their vertex
// indices), at most options.max_maps, least distorted first; none when the mesh has fewer
// than eigenpairs + 2 vertices, more than one zero eigenvalue (several components), or every
// candidate is identity-like. Throws std::invalid_argument on a bad option and SolverException
// when the eigensolver fails.
std::vector<SpectralSymmetryMap> spectral_symmetry_maps(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                                        const SpectralSymmetryOptions& options);

}  // namespace rsym

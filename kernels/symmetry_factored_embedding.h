// Approximate equivalence classes of (eps, r)-symmetric points through the symmetry-factored
// embedding (SFE) and distance (SFD): paper, Section 4.2 and Eq. 14, after Lipman, Chen,
// Daubechies and Funkhouser 2010, "Symmetry factored embedding and distance".
//
// Pipeline (S samples, P detected pairs):
//  1. Dissimilarity (Eq. 14), with the identity counted as a symmetry of every sample:
//       S_ij = min{ min_{i' in img(j) + {j}} d(i, i'),  min_{j' in img(i) + {i}} d(j, j') },
//     img(x) = the detected images of sample x. The identity gives S_ij <= d(i, j), so
//     geodesic neighbours stay close in the embedding (our reading of Lipman et al., whose
//     symmetry set contains the identity; Eq. 14 alone does not say). Without it a sample
//     would only be similar to its images and the "diffusion" would not follow the surface;
//     with no pairs at all the SFE is the plain geodesic diffusion map.
//  2. Kernel C~_ij = exp(-(S_ij / (sigma diam))^2), kept only where S_ij <= cutoff =
//     cutoff_sigmas * sigma * diam (C~ < exp(-cutoff_sigmas^2) elsewhere; exp(-9) = 1.2e-4 by
//     default). Those entries are exactly the ones reachable through the local geodesic
//     table: S_ij <= cutoff needs j within `cutoff` of an image of i (or i of an image of j),
//     so the matrix is sparse and never S x S. The cutoff must not exceed the table's radius
//     R_t (2 r = 1.128 on area 100; the default cutoff is 3 * 0.03 * 11.28 = 1.015).
//  3. C = D^-1 C~ (rows sum to 1, D = diag of row sums; the Markov matrix of Lipman et al.).
//     Its eigenpairs come from the symmetric similar matrix A = D^-1/2 C~ D^-1/2 (same
//     eigenvalues lambda_k; right eigenvectors of C are psi_k = D^-1/2 phi_k, phi_k those of
//     A), top K by Spectra's Lanczos solver (SortRule::LargestAlge), or a dense solver for
//     blocks of <= max(ncv, 300) samples. A is block diagonal over the connected components
//     of the graph of C~; each component is solved on its own (top min(K, size) eigenpairs)
//     and the K largest eigenvalues over all components are kept (ties, e.g. the eigenvalue
//     1 of every component, by component size descending, then lowest sample). One Lanczos
//     run over all components could miss copies of an exactly repeated eigenvalue.
//  4. Embedding (diffusion-map form of the SFE, Coifman and Lafon 2006 / Lipman et al. 2010):
//       coordinate k of sample i = lambda_k^t psi_k(i),   k = 0 .. K-1,
//     with psi_k scaled so that sum_i pi_i psi_k(i)^2 = 1, pi_i = D_ii / sum D (the
//     stationary distribution of C). Then the SFD, the Euclidean distance of embedded
//     samples, is the diffusion distance of C at time t truncated to the top K eigenpairs:
//       SFD_t(i, j)^2 = sum_k lambda_k^{2t} (psi_k(i) - psi_k(j))^2
//                     ~ sum_l (C^t_il - C^t_jl)^2 / pi_l.
//     The trivial eigenvector (lambda = 1, psi = 1 on a connected sample set) is INCLUDED:
//     it adds a constant coordinate, so it changes no distance on a connected set; on a
//     sample set with several connected components (C~ block diagonal) the eigenvalue 1 has
//     one eigenvector per component and those are exactly what separates the components, so
//     skipping "the" trivial one would be wrong. K counts every eigenpair, trivial included.
//     lambda_k^t uses sign(lambda) |lambda|^t for the (unusual) negative eigenvalues.
//
// Determinism: assembly is row-parallel with every row computed independently (the minimum
// over candidates does not depend on order), the matrix-vector product sums each row
// sequentially, and Spectra starts from its fixed-seed vector, so the coordinates are
// bitwise identical for every thread count and run. Eigenvector signs: the entry of largest
// magnitude (lowest index on ties) is made positive. Eigenvectors of different components
// never mix (solved separately), so the eigenvalue-1 coordinates are exactly the component
// indicators sqrt(vol / vol_c) 1_c: two components are at SFD >= sqrt(vol/vol_a + vol/vol_b)
// (2 for equal halves), each component's internal distances are those of its own embedding.
// Within a degenerate eigenspace inside one component (rare: an exactly symmetric mesh with
// a continuous symmetry) the basis is arbitrary but deterministic, and the SFD does not
// depend on it when the whole eigenspace is among the K. With more components than K (e.g.
// many isolated samples: no neighbour within the cutoff and no pair) the smallest
// components get no coordinate and sit at the origin; the Result reports num_components.
//
// Memory: C~ (then A, normalized in place) is stored once in compressed rows with int32
// column indices and float values, 8 bytes per non-zero (+8 per row), rather than an
// Eigen::SparseMatrix<double> (12 bytes) plus the copy its assembly needs; the products
// accumulate in double, so the operator Spectra sees is exactly symmetric and float storage
// only perturbs C~ by ~6e-8 relative. Non-zeros per row ~ (1 + 2 m) * (samples within the
// cutoff), m = distinct images per sample (fewer where image neighbourhoods overlap). While
// C~ is assembled, the table symmetrized to the cutoff (8 bytes per entry, ~the no-pair
// non-zeros) and one S-float scratch per thread exist too; they are freed before the
// eigensolve, which adds (ncv + K) * S doubles. Measured, 20k samples (bumpy sphere, every
// vertex a sample, one mirror image each, ~650 neighbours within the cutoff): 1260
// non-zeros per row, 204 MB of matrix, peak added ~310 MB (~15 KB per sample). The engine's
// spacing s = 0.1 r gives ~(S / 100) * pi * cutoff^2 neighbours (~970 per row at S = 30k);
// at 60k samples with one image each, expect ~4000 non-zeros and ~32 KB per sample
// (~2 GB); lower cutoff_sigmas (2.5: C~ < 2e-3 dropped) scales this by ~0.7.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "kernels/geodesic_table.h"

namespace rsym {

// One detected discrete (eps, r)-symmetry at sample level: `image` is an image of `sample`.
// Pairs are used as given (a pair and its reverse are both expected; a sample may have
// several images; duplicates and self-pairs are harmless).
struct SymmetricPair {
  int sample;
  int image;
};

struct SymmetryFactoredEmbeddingOptions {
  double sigma = 0.03;       // kernel width as a fraction of diam (Lipman et al.'s sigma):
                             // sigma * diam = 0.34 on area 100, ~6 sample spacings, so the
                             // kernel is negligible (exp(-9)) before the table radius R_t
  double diameter = 0;       // diam = 2 R = 2 sqrt(area / pi) in mesh units; required (> 0)
  double cutoff_sigmas = 3;  // C~ entries with S_ij > cutoff_sigmas * sigma * diam dropped
  int num_eigenpairs = 10;   // K, trivial eigenvector(s) included (see above). The top 10
                             // eigenvalues are >= 0.92 on the test shapes: smooth functions
                             // constant on the classes; enough to separate classes (tests)
                             // and cheap (~5 Lanczos restarts at ncv 40)
  double diffusion_time = 1; // t in lambda_k^t; with lambda_k in [0.92, 1] t barely changes
                             // the weights, the truncation K is the effective scale
  int max_iterations = 1000; // Spectra restarts per attempt
  double tolerance = 1e-10;  // Spectra relative eigenvalue tolerance
  int krylov_dimension = 0;  // ncv; 0 = max(2 K + 1, K + 30), capped at S. On failure the
                             // solve is retried twice with ncv doubled and 2x iterations,
                             // then SolverException is thrown.
};

struct SymmetryFactoredEmbedding {
  Eigen::MatrixXd coordinates;  // S x K, row i = embedding of sample i
  Eigen::VectorXd eigenvalues;  // K eigenvalues of C, descending (lambda_0 = 1)
  std::size_t nonzeros = 0;     // non-zeros of C~ (diagonal included)
  int num_components = 0;       // connected components of the graph of C~
  int krylov_dimension = 0;     // largest ncv of a successful Spectra solve (0: dense only)
  int iterations = 0;           // Spectra restarts, summed over components
  double assembly_seconds = 0;  // steps 1-3 (wall clock)
  double solve_seconds = 0;     // steps 4-5
};

// geodesics: the S-row local geodesic table (kernels/geodesic_table.h), row i = samples k != i with d(i,k) <=
//       R_t. Distances are symmetrized as min(d(i,k), d(k,i)) over entries present in both
//       rows (one-sided entries lie at ~R_t, beyond the cutoff).
// pairs: the detected discrete symmetries (sample, image), indices in [0, S); may be empty
//       (the embedding is then the plain geodesic diffusion map of the samples).
// Throws InvalidInputException for bad options or pair indices, SolverException when the
// eigensolver does not converge after its retries. K is reduced to S when S < K.
SymmetryFactoredEmbedding compute_symmetry_factored_embedding(
    const GeodesicTable& geodesics, const std::vector<SymmetricPair>& pairs,
    const SymmetryFactoredEmbeddingOptions& options);

// SFE distance (Section 4.2) from `sample` to every sample: S values.
Eigen::VectorXd sfe_distance_from(const SymmetryFactoredEmbedding& embedding, int sample);

// SFE distance between two samples.
double sfe_distance(const SymmetryFactoredEmbedding& embedding, int a, int b);

}  // namespace rsym

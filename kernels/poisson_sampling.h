// Poisson-disk sampling of mesh vertices (paper, Section 5.1: samples with spacing s = 0.1 r).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/halfedge_mesh.h"

namespace rsym {

struct PoissonSamplingOptions {
  double spacing = 0;       // s in mesh units: no two samples closer than s geodesically
  std::uint64_t seed = 1;   // the visiting order of vertices is a permutation drawn from it
  // 0: no cap. Otherwise, when spacing s gives more samples than this, a Poisson-disk subset of
  // the samples at a larger spacing is chosen as well (PoissonSamplingResult::kept): the cost
  // of the discrete stage grows with samples x row length, i.e. as 1 / s^4 at a fixed table
  // radius, while the slippage spectra need the density of s (their sums over an r-disk's
  // sample pairs move with it).
  int max_samples = 0;
};

struct PoissonSamplingResult {
  std::vector<int> sample_vertex;     // S vertex indices, in the order they were chosen
  std::vector<int> sample_of_vertex;  // V entries: sample index of each vertex, or -1
  double spacing = 0;                 // s, the spacing of sample_vertex
  // True when every vertex became a sample because the mesh is coarser than s (no vertex
  // lies within s of another); the engine tells the user.
  bool every_vertex_is_sample = false;
  // Under options.max_samples, when S exceeds it: the samples kept, as increasing indices into
  // sample_vertex, at most max_samples of them, no two closer than kept_spacing (> spacing)
  // geodesically and every sample within kept_spacing of one. Empty: every sample is kept.
  std::vector<int> kept;
  double kept_spacing = 0;
};

// Dart throwing over a seeded random permutation of the vertices: a vertex becomes a sample
// unless an earlier sample lies within geodesic distance s; then every vertex within s is
// covered. Serial and deterministic for a seed (a distance-ordered greedy pass would give the
// same guarantees but cluster samples along the first front). Under options.max_samples the
// kept subset is the same dart throwing over the samples alone (in their own seeded order), at
// a spacing grown by 1.02 sqrt(count / max_samples) per pass (the count of a Poisson-disk set
// falls as 1 / s^2) until at most max_samples remain; deterministic too.
PoissonSamplingResult poisson_disk_sample_vertices(const HalfedgeMesh& mesh,
                                                   const PoissonSamplingOptions& options);

// The result restricted to its kept samples (sample k of the result is sample kept[k] of
// `sampled`, spacing kept_spacing, kept empty); `sampled` itself when kept is empty.
PoissonSamplingResult kept_samples(const PoissonSamplingResult& sampled);

// A portable seeded permutation of 0..n-1 (splitmix64 + Fisher-Yates), identical on every
// platform and standard library, unlike std::shuffle.
std::vector<int> seeded_permutation(int n, std::uint64_t seed);

}  // namespace rsym

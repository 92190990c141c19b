// Intrinsic slippage analysis (paper, Section 3, Eq. 3-10): for every sample s, the spectrum
// of the Gauss-Newton Hessian A of the stretch energy E_SD (Eq. 3) of the geodesic r-disk U
// around s at the identity map; an eigenvalue near zero is an infinitesimal isometry of U
// (an (eps, r)-slippage direction, Section 3.2), and the number of them (0..3) is the
// slippability of s (Section 3.3).
//
// Form of A. The paper's Section 3.1 defines d in R^{2n}: each sample moves in its own tangent
// plane. We assemble exactly that 2n x 2n form: for each unordered pair (i, k) of samples in U
// the row J_ik (length 2n) holds u_ik = (cos a, sin a), the unit direction AT x_i of the
// geodesic to x_k in x_i's tangent frame (the table's angle), in block i, and u_ki in block k;
// then (Eq. 9, second-order terms dropped)
//     A = (4 / n^2) * sum_{pairs i<k} J_ik^T J_ik,
// i.e. A_ii = (4/n^2) sum_k u_ik u_ik^T and A_ki = (4/n^2) u_ki u_ik^T. (The gradient of
// d(x_i, x_k) with respect to x_i is -u_ik; the common sign cancels in J^T J.)
// We do NOT use the paper's implementation variant (Section 5.1: 3n x 3n in a global R^3 frame
// plus quadratic normal constraints) because: (1) the matrix is 2n instead of 3n (a dense
// factorization is (3/2)^3 = 3.4x cheaper; docs/SCALING.md, "Kernel timings"); (2) there is
// no normal-penalty weight to tune, whose value would mix into the small eigenvalues we
// threshold; (3) no tangential leakage: a finite penalty lets normal motion appear as
// spurious near-zero modes, while here the space is tangent by construction. It is the
// paper's own Section 3.1 definition.
//
// Normalization. The raw eigenvalues scale like 1/n (the 4/n^2 prefactor against O(n) pair
// terms per row). Since ||u|| = 1, trace(A) =
// (4/n^2) * 2 * (number of pairs used), so the mean eigenvalue is trace(A) / (2n) ~ 2/n. We
// report
//     mu = lambda / (trace(A) / (2n))            (mean normalized eigenvalue = 1),
// which is independent of n and of the 4/n^2 convention, needs no mesh-dependent constant,
// and also corrects for skipped pairs. (n * lambda would be the same up to the constant 2
// for a complete pair set but drifts when pairs are skipped.) Measured: mu_4 ~ 0.3-0.5 on
// every smooth shape, true isometries mu_1..3 ~ 1e-9..1e-5 (discretization), approximate
// isometries in between (see slippage_threshold_for_stretch).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kernels/geodesic_table.h"

namespace rsym {

struct SlippageOptions {
  // r in mesh units: the disk U of sample s is s plus the samples k with d(s, k) <= radius
  // (read from row s, so the table's max_distance must be >= radius). Required (> 0).
  double radius = 0;
  // Number k of smallest eigenvalues reported per sample (>= 4 so the gap after the third is
  // visible; default 6).
  int num_eigenvalues = 6;
  // Disks of fewer samples are not analysed (any <= 3 points are rigid with 3 zero modes, so
  // their spectrum carries no information): their eigenvalue row is NaN (class 0).
  int min_disk_size = 10;
  // Below this matrix size 2n a full dense SelfAdjointEigenSolver (values only) is cheaper
  // than shift-invert Lanczos (measured crossover between 2n = 44 and 80 on TOSCA cat0, see
  // bench/bench_slippage.cpp).
  int dense_below = 72;
  // Shift-invert Lanczos (Spectra::SymEigsShiftSolver on an in-place Eigen Cholesky factor
  // of A - sigma I; Spectra's DenseSymShiftSolve if that factorization fails): shift
  // sigma = -shift_fraction * mean eigenvalue (A is PSD and singular), Krylov dimension ncv,
  // relative tolerance and iteration cap. If Lanczos fails, the dense solver is used; only
  // if both fail is a SolverException thrown.
  double shift_fraction = 1e-3;
  int ncv = 20;            // raised to 2k+1 if smaller, lowered to 2n
  double tolerance = 1e-10;
  int max_iterations = 1000;
  // Pairs across a cut locus are left out of A (SlippageSolver::mark_cut_locus_entries): an
  // entry a -> b is dropped when the sine of the turn from the direction to b to the direction
  // to one of b's cut_locus_neighbors nearest disk samples m exceeds
  // cut_locus_factor * d(b, m) / d(a, b). 0 keeps every pair.
  double cut_locus_factor = 3.0;
  int cut_locus_neighbors = 6;
};

struct SlippageResult {
  // S x k normalized eigenvalues mu = lambda / (trace(A) / 2n), ascending (the k smallest).
  // NaN where not computed (disk smaller than min_disk_size, or 2n < k for the missing tail).
  Eigen::MatrixXd eigenvalues;
  // The raw scale: lambda = mu * mean_eigenvalue[s] (mean_eigenvalue = trace(A) / 2n).
  std::vector<double> mean_eigenvalue;
  std::vector<int> disk_size;      // n per sample (including the sample itself)
  std::vector<int> skipped_pairs;  // pairs (i, k) of U missing from row i or from row k
};

// Per-thread solver with reusable buffers (geometry-central style): assembles A for one disk
// and computes its k smallest eigenvalues. Not thread-safe; use one per thread.
class SlippageSolver {
 public:
  explicit SlippageSolver(const SlippageOptions& options);

  // Analyse the disk of `sample`. eigenvalues_out receives k normalized eigenvalues (NaN where
  // not computed). Returns false when the disk is below min_disk_size.
  bool solve(const GeodesicTable& table, int sample, double* eigenvalues_out);

  // After solve(): the disk (sorted sample indices), its statistics, and the assembled A (full
  // symmetric, raw scale including 4/n^2; for tests and benchmarks).
  const std::vector<int>& disk() const { return disk_; }
  int skipped_pairs() const { return skipped_pairs_; }
  double mean_eigenvalue() const { return mean_eigenvalue_; }
  Eigen::MatrixXd assembled_matrix() const;
  // Which path the last solve took: 0 dense, 1 Lanczos, 2 Lanczos failed -> dense.
  int last_method() const { return last_method_; }

  // Builds the disk of `sample` and assembles A (lower triangle) into the workspace; returns n.
  int assemble(const GeodesicTable& table, int sample);

 private:
  void mark_cut_locus_entries(const GeodesicTable& table);

  SlippageOptions options_;
  std::vector<int> disk_;
  std::vector<double> cos_, sin_;  // n x n: unit direction at disk[a] toward disk[b]
  std::vector<char> present_;     // n x n: entry b in row disk[a] (1), or across a cut locus (2)
  std::vector<double> distance_;  // n x n: d(disk[a], disk[b]) (cut-locus test only)
  std::vector<int> nearest_;      // n x cut_locus_neighbors: nearest disk samples of each sample
  std::vector<int> position_;     // S: index in the disk of each sample, or -1
  std::vector<double> diag_;      // n x 3: the 2x2 diagonal blocks
  std::vector<double> matrix_;    // 2n x 2n column-major workspace (lower triangle valid)
  std::vector<double> factor_;    // 2n x 2n: Cholesky factor of A - sigma I (in place)
  int n_ = 0;
  int skipped_pairs_ = 0;
  double mean_eigenvalue_ = 0;
  int last_method_ = 0;
};

// All samples, parallel over samples (tbb::parallel_for, one SlippageSolver per thread);
// every sample is computed independently, so results are bitwise identical for any number of
// threads. table: the geodesic table with max_distance >= radius.
SlippageResult compute_slippage_spectra(const GeodesicTable& table, const SlippageOptions& options);
// The same for a subset of samples only: row j of the result is sample samples[j] (the disks
// still use every row of the table).
SlippageResult compute_slippage_spectra(const GeodesicTable& table, const SlippageOptions& options,
                                        const std::vector<int>& samples);

// A result for num_samples samples: eigenvalues NaN, statistics 0, ready for
// analyse_slippage_samples.
SlippageResult empty_slippage_result(int num_samples, const SlippageOptions& options);
// Analyses samples [begin, end) with `solver` into rows [begin, end) of `result` (sized by
// empty_slippage_result for every sample): the unit of work of the parallel drivers, which
// give each thread its own solver and each call its own range.
void analyse_slippage_samples(SlippageSolver& solver, const GeodesicTable& table, int begin, int end,
                              SlippageResult& result);
// The same for the samples samples[begin], ..., samples[end - 1] into rows [begin, end) of
// `result` (sized for samples.size()); the disks still use every row of the table.
void analyse_slippage_samples(SlippageSolver& solver, const GeodesicTable& table, const std::vector<int>& samples,
                              int begin, int end, SlippageResult& result);

// The slippage tolerance as a stretch (Section 3.2). For a motion d of the disk's samples whose
// RMS displacement is delta, the pairwise geodesic distances change, to first order, by J d;
// with lambda = E_SD(d) / |d|^2 and the normalization mu = lambda / (trace(A) / 2n),
//     RMS over the disk's pairs of |J d|  =  sqrt(mu) * delta,
// exactly (trace(A) = (4 / n^2) * 2 * pairs). So sqrt(mu) is the RMS stretch per unit of slide.
// (The paper's bound on the largest stretch, (n / sqrt 2) sqrt(lambda) for |d| = 1, is the
// same quantity taken over the worst pair.) A direction is an (epsilon, r)-slippage direction
// when sliding the disk along it by L = slide_length_factor * r stretches its distances by at
// most epsilon (RMS, first order): sqrt(mu) * L <= epsilon, i.e.
//     T = (epsilon / (slide_length_factor * r))^2,
// with the epsilon of the discrete stage (Eq. 2: a multiple of the samples' actual spacing),
// so one epsilon governs both stages, and coarse meshes, whose discretization floor is
// higher, get a larger T. slide_length_factor is chosen on whole benchmark classes
// (docs/SLIPPAGE.md). epsilon, radius in mesh units, both > 0.
double slippage_threshold_for_stretch(double epsilon, double radius, double slide_length_factor);
// One line naming the rule, stored with the results.
const char* slippage_threshold_rule_description();

// Slippability t per sample: the number of normalized eigenvalues <= threshold, capped at 3
// (Section 3.3). NaN eigenvalues never count.
std::vector<std::uint8_t> classify_slippability(const Eigen::MatrixXd& eigenvalues,
                                                double threshold);

}  // namespace rsym

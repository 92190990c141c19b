#include "kernels/slippage_analysis.h"

#include <algorithm>
#include <type_traits>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Spectra/MatOp/DenseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "kernels/errors.h"

namespace rsym {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using InPlaceLLT = Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower>;

// Spectra shift-solve operator y = (A - sigma I)^{-1} x from a Cholesky factor of A - sigma I
// computed beforehand (sigma < 0 and A PSD, so A - sigma I is positive definite; Eigen's
// blocked LLT is several times faster than a pivoted LDLT, which Spectra's own
// DenseSymShiftSolve uses).
struct CholeskyShiftSolve {
  using Scalar = double;
  const InPlaceLLT* llt;
  Eigen::Index n;
  Eigen::Index rows() const { return n; }
  Eigen::Index cols() const { return n; }
  void set_shift(double) {}  // the factor already includes the shift
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, n);
    Eigen::Map<Eigen::VectorXd> y(y_out, n);
    y = x;
    llt->matrixL().solveInPlace(y);
    llt->matrixU().solveInPlace(y);
  }
};
}  // namespace

SlippageSolver::SlippageSolver(const SlippageOptions& options) : options_(options) {
  if (!(options_.radius > 0))
    throw InvalidInputException("slippage analysis: radius must be positive");
  if (options_.num_eigenvalues < 1)
    throw InvalidInputException("slippage analysis: num_eigenvalues must be >= 1");
}

int SlippageSolver::assemble(const GeodesicTable& table, int sample) {
  const double r = options_.radius;
  // The disk U: the sample plus its row entries within r, in increasing sample index.
  const GeodesicTable::Row& row_s = table.row(sample);
  disk_.clear();
  bool inserted = false;
  for (std::size_t j = 0; j < row_s.neighbor.size(); ++j) {
    if (!(row_s.distance[j] <= r)) continue;
    const int k = row_s.neighbor[j];
    if (!inserted && k > sample) {
      disk_.push_back(sample);
      inserted = true;
    }
    disk_.push_back(k);
  }
  if (!inserted) disk_.push_back(sample);
  const int n = static_cast<int>(disk_.size());
  n_ = n;
  skipped_pairs_ = 0;

  // Direction table: for every a, scan row disk[a] and keep the entries inside the disk.
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  if (cos_.size() < nn) {
    cos_.resize(nn);
    sin_.resize(nn);
    present_.resize(nn);
  }
  if (position_.size() < static_cast<std::size_t>(table.num_rows())) position_.assign(table.num_rows(), -1);
  for (int a = 0; a < n; ++a) position_[disk_[a]] = a;
  std::fill(present_.begin(), present_.begin() + nn, 0);
  const bool cut_filter = options_.cut_locus_factor > 0;
  if (cut_filter && distance_.size() < nn) distance_.resize(nn);
  for (int a = 0; a < n; ++a) {
    const GeodesicTable::Row& row = table.row(disk_[a]);
    const std::size_t m = row.neighbor.size();
    const std::size_t base = static_cast<std::size_t>(a) * n;
    for (std::size_t j = 0; j < m; ++j) {
      const int b = position_[row.neighbor[j]];
      if (b < 0) continue;
      const double angle = row.angle[j];  // double: exactly unit directions (trace = 2 pairs)
      cos_[base + b] = std::cos(angle);
      sin_[base + b] = std::sin(angle);
      present_[base + b] = 1;
      if (cut_filter) distance_[base + b] = row.distance[j];
    }
  }
  if (cut_filter) mark_cut_locus_entries(table);
  for (int a = 0; a < n; ++a) position_[disk_[a]] = -1;

  // Eq. 9: A_aa = sum_b u_ab u_ab^T, A_ba = u_ba u_ab^T (lower triangle, b > a), times 4/n^2.
  const int dim = 2 * n;
  const std::size_t dd = static_cast<std::size_t>(dim) * dim;
  if (matrix_.size() < dd) matrix_.resize(dd);
  double* A = matrix_.data();
  auto at = [A, dim](int row, int col) -> double& {
    return A[static_cast<std::size_t>(col) * dim + row];
  };
  diag_.assign(3 * static_cast<std::size_t>(n), 0.0);  // xx, xy, yy per sample
  double* diag = diag_.data();
  int pairs_used = 0;
  for (int a = 0; a < n; ++a) {
    const std::size_t base_a = static_cast<std::size_t>(a) * n;
    double* col0 = &at(0, 2 * a);
    double* col1 = &at(0, 2 * a + 1);
    for (int b = a + 1; b < n; ++b) {
      const std::size_t base_b = static_cast<std::size_t>(b) * n;
      double* c0 = col0 + 2 * b;
      double* c1 = col1 + 2 * b;
      if (present_[base_a + b] != 1 || present_[base_b + a] != 1) {
        ++skipped_pairs_;
        c0[0] = c0[1] = c1[0] = c1[1] = 0.0;
        continue;
      }
      ++pairs_used;
      const double ux = cos_[base_a + b], uy = sin_[base_a + b];  // u_ab, at a
      const double vx = cos_[base_b + a], vy = sin_[base_b + a];  // u_ba, at b
      // Block (rows of b, columns of a) = v u^T.
      c0[0] = vx * ux;
      c0[1] = vy * ux;
      c1[0] = vx * uy;
      c1[1] = vy * uy;
      diag[3 * a] += ux * ux;
      diag[3 * a + 1] += ux * uy;
      diag[3 * a + 2] += uy * uy;
      diag[3 * b] += vx * vx;
      diag[3 * b + 1] += vx * vy;
      diag[3 * b + 2] += vy * vy;
    }
  }
  for (int a = 0; a < n; ++a) {
    at(2 * a, 2 * a) = diag[3 * a];
    at(2 * a + 1, 2 * a) = diag[3 * a + 1];
    at(2 * a, 2 * a + 1) = diag[3 * a + 1];
    at(2 * a + 1, 2 * a + 1) = diag[3 * a + 2];
  }
  const double scale = 4.0 / (static_cast<double>(n) * n);
  for (int c = 0; c < dim; ++c) {
    double* col = A + static_cast<std::size_t>(c) * dim;
    for (int r2 = c; r2 < dim; ++r2) col[r2] *= scale;
  }
  // trace(A) = scale * 2 * pairs_used (unit directions); mean eigenvalue = trace / 2n.
  mean_eigenvalue_ = scale * 2.0 * pairs_used / dim;
  return n;
}

// An entry (a -> b) whose direction disagrees with the directions from a to b's nearest disk
// samples m lies where the log map of a jumps: b is (nearly) on a's cut locus, reached by two
// geodesics of almost equal length, and the row of a and the row of b may describe different
// ones. A pair mixing two geodesics stretches under every motion, isometries included, so such
// pairs are left out (present_ = 2). On a smooth log map the turn between the directions to b
// and to m obeys sin(turn) <= d(b, m) / d(a, b) (the law of sines in the flat case), so an
// entry is dropped when sin(turn) > rho = cut_locus_factor * d(b, m) / d(a, b), or when the
// turn exceeds 90 degrees while rho < 1. Comparing the cross and dot products needs no
// trigonometry.
void SlippageSolver::mark_cut_locus_entries(const GeodesicTable& table) {
  const int n = n_;
  const int k = options_.cut_locus_neighbors;
  nearest_.assign(static_cast<std::size_t>(n) * k, -1);
  for (int b = 0; b < n; ++b) {
    const GeodesicTable::Row& row = table.row(disk_[b]);
    int found = 0;
    for (std::size_t j = 0; j < row.size() && found < k; ++j) {
      const int m = position_[row.neighbor[row.by_distance[j]]];
      if (m >= 0) nearest_[static_cast<std::size_t>(b) * k + found++] = m;
    }
  }
  const double factor = options_.cut_locus_factor;
  for (int a = 0; a < n; ++a) {
    const std::size_t base_a = static_cast<std::size_t>(a) * n;
    for (int b = 0; b < n; ++b) {
      if (present_[base_a + b] != 1) continue;
      const double ux = cos_[base_a + b], uy = sin_[base_a + b];
      const double reach = distance_[base_a + b] / factor;  // rho < 1 iff d(b, m) < reach
      const std::size_t base_b = static_cast<std::size_t>(b) * n;
      for (int q = 0; q < k; ++q) {
        const int m = nearest_[static_cast<std::size_t>(b) * k + q];
        if (m < 0) break;
        if (m == a || !present_[base_a + m] || !present_[base_b + m]) continue;
        const double dbm = distance_[base_b + m];
        if (dbm >= reach) continue;  // rho >= 1: any turn is possible
        const double vx = cos_[base_a + m], vy = sin_[base_a + m];
        const double cross = std::abs(ux * vy - uy * vx), dot = ux * vx + uy * vy;
        if (dot < 0 || cross * reach > dbm) {  // sin(turn) > rho  <=>  cross > dbm / reach
          present_[base_a + b] = 2;
          break;
        }
      }
    }
  }
}

Eigen::MatrixXd SlippageSolver::assembled_matrix() const {
  const int dim = 2 * n_;
  Eigen::Map<const Eigen::MatrixXd> A(matrix_.data(), dim, dim);
  Eigen::MatrixXd full = A.triangularView<Eigen::Lower>();
  full.triangularView<Eigen::StrictlyUpper>() = full.transpose().triangularView<Eigen::StrictlyUpper>();
  return full;
}

bool SlippageSolver::solve(const GeodesicTable& table, int sample,
                           double* eigenvalues_out) {
  const int k = options_.num_eigenvalues;
  std::fill(eigenvalues_out, eigenvalues_out + k, kNaN);
  const int n = assemble(table, sample);
  if (n < options_.min_disk_size || n < 2 || !(mean_eigenvalue_ > 0)) {
    last_method_ = -1;
    return false;
  }
  const int dim = 2 * n;
  Eigen::Map<const Eigen::MatrixXd> A(matrix_.data(), dim, dim);
  const int ncv = std::min(dim, std::max(options_.ncv, 2 * k + 1));

  Eigen::VectorXd values;
  bool done = false;
  if (dim >= options_.dense_below && k < dim && ncv > k) {
    // Shift-invert Lanczos at a small negative shift: the Cholesky factorization of
    // A - sigma I is the dominant cost; the wanted eigenvalues are the largest of
    // (A - sigma I)^{-1}. If the Cholesky factorization fails, Spectra's Bunch-Kaufman LDLT
    // is tried; if Lanczos fails, the dense solver below.
    const double sigma = -options_.shift_fraction * mean_eigenvalue_;
    const std::size_t dd = static_cast<std::size_t>(dim) * dim;
    if (factor_.size() < dd) factor_.resize(dd);
    for (int c = 0; c < dim; ++c) {
      const std::size_t off = static_cast<std::size_t>(c) * dim + c;
      std::copy(matrix_.begin() + off, matrix_.begin() + off + (dim - c), factor_.begin() + off);
      factor_[off] -= sigma;
    }
    Eigen::Map<Eigen::MatrixXd> factor_map(factor_.data(), dim, dim);
    try {
      InPlaceLLT llt(factor_map);
      // Shift-invert Lanczos for the k eigenvalues nearest sigma (the smallest).
      auto lanczos = [&](auto& op) {
        Spectra::SymEigsShiftSolver<std::decay_t<decltype(op)>> eigs(op, k, ncv, sigma);
        eigs.init();
        eigs.compute(Spectra::SortRule::LargestMagn, options_.max_iterations, options_.tolerance,
                     Spectra::SortRule::SmallestAlge);
        if (eigs.info() == Spectra::CompInfo::Successful) {
          values = eigs.eigenvalues();
          done = values.size() == k;
        }
      };
      if (llt.info() == Eigen::Success) {
        CholeskyShiftSolve op{&llt, dim};
        lanczos(op);
      } else {
        Spectra::DenseSymShiftSolve<double> op(A);
        lanczos(op);
      }
    } catch (const std::exception&) {
      done = false;
    }
    last_method_ = done ? 1 : 2;
  } else {
    last_method_ = 0;
  }
  if (!done) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
    es.compute(A, Eigen::EigenvaluesOnly);  // reads the lower triangle
    if (es.info() != Eigen::Success)
      throw SolverException("slippage analysis: eigensolver failed for sample " +
                            std::to_string(sample) + " (disk of " + std::to_string(n) +
                            " samples)");
    values = es.eigenvalues().head(std::min(k, dim));
  }
  std::sort(values.data(), values.data() + values.size());
  for (int i = 0; i < values.size(); ++i) eigenvalues_out[i] = values[i] / mean_eigenvalue_;
  return true;
}

SlippageResult empty_slippage_result(int num_samples, const SlippageOptions& options) {
  SlippageResult result;
  result.eigenvalues.setConstant(num_samples, options.num_eigenvalues, kNaN);
  result.mean_eigenvalue.assign(num_samples, 0.0);
  result.disk_size.assign(num_samples, 0);
  result.skipped_pairs.assign(num_samples, 0);
  return result;
}

namespace {

// Row `row` of result: the disk of sample `sample`.
void analyse_slippage_sample(SlippageSolver& solver, const GeodesicTable& table, int sample, int row,
                             std::vector<double>& eigenvalues, SlippageResult& result) {
  solver.solve(table, sample, eigenvalues.data());
  result.eigenvalues.row(row) = Eigen::Map<const Eigen::RowVectorXd>(eigenvalues.data(), eigenvalues.size());
  result.mean_eigenvalue[row] = solver.mean_eigenvalue();
  result.disk_size[row] = static_cast<int>(solver.disk().size());
  result.skipped_pairs[row] = solver.skipped_pairs();
}

}  // namespace

void analyse_slippage_samples(SlippageSolver& solver, const GeodesicTable& table, int begin, int end,
                              SlippageResult& result) {
  std::vector<double> eigenvalues(result.eigenvalues.cols());
  for (int sample = begin; sample < end; ++sample) analyse_slippage_sample(solver, table, sample, sample, eigenvalues, result);
}

void analyse_slippage_samples(SlippageSolver& solver, const GeodesicTable& table, const std::vector<int>& samples,
                              int begin, int end, SlippageResult& result) {
  std::vector<double> eigenvalues(result.eigenvalues.cols());
  for (int j = begin; j < end; ++j)
    analyse_slippage_sample(solver, table, samples[static_cast<std::size_t>(j)], j, eigenvalues, result);
}

SlippageResult compute_slippage_spectra(const GeodesicTable& table, const SlippageOptions& options) {
  SlippageSolver check(options);  // validates the options on the calling thread
  SlippageResult result = empty_slippage_result(table.num_rows(), options);
  tbb::enumerable_thread_specific<SlippageSolver> solvers([&options] { return SlippageSolver(options); });
  tbb::parallel_for(tbb::blocked_range<int>(0, table.num_rows(), 1), [&](const tbb::blocked_range<int>& range) {
    analyse_slippage_samples(solvers.local(), table, range.begin(), range.end(), result);
  });
  return result;
}

SlippageResult compute_slippage_spectra(const GeodesicTable& table, const SlippageOptions& options,
                                        const std::vector<int>& samples) {
  const int num_samples = static_cast<int>(samples.size());
  for (int s : samples)
    if (s < 0 || s >= table.num_rows()) throw InvalidInputException("slippage analysis: sample index out of range");
  SlippageSolver check(options);  // validates the options on the calling thread
  SlippageResult result = empty_slippage_result(num_samples, options);
  tbb::enumerable_thread_specific<SlippageSolver> solvers([&options] { return SlippageSolver(options); });
  tbb::parallel_for(tbb::blocked_range<int>(0, num_samples, 1), [&](const tbb::blocked_range<int>& range) {
    analyse_slippage_samples(solvers.local(), table, samples, range.begin(), range.end(), result);
  });
  return result;
}

const char* slippage_threshold_rule_description() {
  return "default rule T = (epsilon / (L r))^2 on mu = lambda / (trace(A) / 2n): a slide of L = "
         "slide_length_factor * r stretches the disk's distances by at most epsilon (RMS)";
}

double slippage_threshold_for_stretch(double epsilon, double radius, double slide_length_factor) {
  if (!(epsilon > 0) || !(radius > 0) || !(slide_length_factor > 0))
    throw InvalidInputException("slippage threshold: epsilon, radius and slide length must be positive");
  const double rate = epsilon / (slide_length_factor * radius);
  return rate * rate;
}

std::vector<std::uint8_t> classify_slippability(const Eigen::MatrixXd& eigenvalues,
                                                double threshold) {
  std::vector<std::uint8_t> t(eigenvalues.rows(), 0);
  const int cols = std::min<int>(3, static_cast<int>(eigenvalues.cols()));
  for (int s = 0; s < eigenvalues.rows(); ++s) {
    int count = 0;
    for (int j = 0; j < cols; ++j)
      if (eigenvalues(s, j) <= threshold) ++count;
    t[s] = static_cast<std::uint8_t>(count);
  }
  return t;
}

}  // namespace rsym

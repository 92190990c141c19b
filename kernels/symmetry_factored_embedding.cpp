// Symmetry-factored embedding (paper, Section 4.2, Eq. 14; Lipman et al. 2010). See the
// header for the formulas, the determinism argument and the memory figures.
#include "kernels/symmetry_factored_embedding.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>
#include <Spectra/SymEigsSolver.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "kernels/errors.h"
#include "kernels/union_find.h"

namespace rsym {
namespace {

// std::allocator that leaves new elements uninitialized: the arrays below are written in full
// right after they are sized, and zeroing hundreds of MB first would be a serial pass.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// Compressed rows of (column, value) with sorted columns.
struct CompressedRows {
  std::vector<std::int64_t> offsets;  // n + 1
  std::vector<std::int32_t, UninitializedAllocator<std::int32_t>> column;
  std::vector<float, UninitializedAllocator<float>> value;
};

// Builds compressed rows from a per-row generator `emit(row, scratch, sink)` that calls
// sink(column, value) in increasing column order. Rows are made in parallel, in fixed runs of
// kRowsPerRun rows: each run is emitted into its thread's reused buffers (no allocation while
// rows grow), kept in one exact-size allocation, then copied into place in parallel and freed,
// so the rows are held about once, not twice. Every row is produced independently, so the result
// does not depend on the thread count.
template <typename Scratch, typename Emit>
CompressedRows build_rows(int n, tbb::enumerable_thread_specific<Scratch>& scratch, Emit emit) {
  constexpr int kRowsPerRun = 64;
  struct Entries {  // a run's entries, or a thread's buffer for them
    std::vector<std::int32_t> column;
    std::vector<float> value;
  };
  const int num_runs = (n + kRowsPerRun - 1) / kRowsPerRun;
  std::vector<Entries> runs(static_cast<std::size_t>(num_runs));
  tbb::enumerable_thread_specific<Entries> buffers;
  CompressedRows out;
  out.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, num_runs, 1), [&](const tbb::blocked_range<int>& range) {
    Scratch& s = scratch.local();
    Entries& b = buffers.local();
    for (int r = range.begin(); r != range.end(); ++r) {
      b.column.clear();
      b.value.clear();
      for (int i = r * kRowsPerRun; i < std::min(n, (r + 1) * kRowsPerRun); ++i) {
        const std::size_t before = b.column.size();
        emit(i, s, [&b](std::int32_t c, float v) {
          b.column.push_back(c);
          b.value.push_back(v);
        });
        out.offsets[i + 1] = static_cast<std::int64_t>(b.column.size() - before);
      }
      Entries& run = runs[static_cast<std::size_t>(r)];
      run.column.assign(b.column.begin(), b.column.end());
      run.value.assign(b.value.begin(), b.value.end());
    }
  });
  for (int i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.column.resize(out.offsets[n]);
  out.value.resize(out.offsets[n]);
  tbb::parallel_for(tbb::blocked_range<int>(0, num_runs, 1), [&](const tbb::blocked_range<int>& range) {
    for (int r = range.begin(); r != range.end(); ++r) {
      Entries& run = runs[static_cast<std::size_t>(r)];
      const std::int64_t at = out.offsets[r * kRowsPerRun];
      std::copy(run.column.begin(), run.column.end(), out.column.begin() + at);
      std::copy(run.value.begin(), run.value.end(), out.value.begin() + at);
      run = Entries();
    }
  });
  return out;
}

// Index lists per sample (images or pre-images), sorted and deduplicated, self excluded.
struct IndexLists {
  std::vector<std::int64_t> offsets;
  std::vector<std::int32_t> index;
  int size(int i) const { return static_cast<int>(offsets[i + 1] - offsets[i]); }
  const std::int32_t* begin(int i) const { return index.data() + offsets[i]; }
  const std::int32_t* end(int i) const { return index.data() + offsets[i + 1]; }
};

IndexLists make_lists(int n, const std::vector<SymmetricPair>& pairs, bool forward) {
  IndexLists lists;
  lists.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const SymmetricPair& p : pairs)
    if (p.sample != p.image) ++lists.offsets[(forward ? p.sample : p.image) + 1];
  for (int i = 0; i < n; ++i) lists.offsets[i + 1] += lists.offsets[i];
  lists.index.resize(lists.offsets[n]);
  std::vector<std::int64_t> fill(lists.offsets.begin(), lists.offsets.end() - 1);
  for (const SymmetricPair& p : pairs) {
    if (p.sample == p.image) continue;
    const int from = forward ? p.sample : p.image;
    lists.index[fill[from]++] = forward ? p.image : p.sample;
  }
  // Sort and deduplicate each list, then compact.
  std::vector<std::int64_t> new_offsets(static_cast<std::size_t>(n) + 1, 0);
  std::int64_t write = 0;
  for (int i = 0; i < n; ++i) {
    auto b = lists.index.begin() + lists.offsets[i];
    auto e = lists.index.begin() + lists.offsets[i + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    new_offsets[i] = write;
    for (auto it = b; it != u; ++it) lists.index[write++] = *it;
  }
  new_offsets[n] = write;
  lists.index.resize(write);
  lists.offsets = std::move(new_offsets);
  return lists;
}

struct RowScratch {
  std::vector<float> best;           // S entries, +inf when untouched
  std::vector<std::int32_t> touched;
};

// The operator y = A x for Spectra: A in compressed rows with float values, accumulated in
// double. Each row is summed sequentially, so y is bitwise independent of the partition.
class SymmetricSparseProduct {
 public:
  using Scalar = double;
  explicit SymmetricSparseProduct(const CompressedRows& a) : a_(a) {}
  Eigen::Index rows() const { return static_cast<Eigen::Index>(a_.offsets.size()) - 1; }
  Eigen::Index cols() const { return rows(); }
  void perform_op(const double* x, double* y) const {
    const std::int64_t* outer = a_.offsets.data();
    const std::int32_t* inner = a_.column.data();
    const float* value = a_.value.data();
    tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(rows()), 512),
                      [&](const tbb::blocked_range<int>& range) {
                        for (int r = range.begin(); r != range.end(); ++r) {
                          double s = 0;
                          for (std::int64_t p = outer[r]; p < outer[r + 1]; ++p)
                            s += static_cast<double>(value[p]) * x[inner[p]];
                          y[r] = s;
                        }
                      });
  }

 private:
  const CompressedRows& a_;
};


}  // namespace

SymmetryFactoredEmbedding compute_symmetry_factored_embedding(
    const GeodesicTable& geodesics, const std::vector<SymmetricPair>& pairs,
    const SymmetryFactoredEmbeddingOptions& options) {
  if (!(options.diameter > 0) || !std::isfinite(options.diameter))
    throw InvalidInputException("symmetry-factored embedding: diameter must be positive");
  if (!(options.sigma > 0) || !std::isfinite(options.sigma))
    throw InvalidInputException("symmetry-factored embedding: sigma must be positive");
  if (!(options.cutoff_sigmas > 0) || !std::isfinite(options.cutoff_sigmas))
    throw InvalidInputException("symmetry-factored embedding: cutoff_sigmas must be positive");
  if (options.num_eigenpairs < 1)
    throw InvalidInputException("symmetry-factored embedding: num_eigenpairs must be >= 1");
  if (!(options.diffusion_time >= 0) || !std::isfinite(options.diffusion_time))
    throw InvalidInputException("symmetry-factored embedding: diffusion_time must be >= 0");
  if (options.max_iterations < 1 || !(options.tolerance > 0))
    throw InvalidInputException("symmetry-factored embedding: bad solver settings");

  const int n = geodesics.num_rows();
  SymmetryFactoredEmbedding result;
  if (n == 0) {
    result.coordinates.resize(0, 0);
    result.eigenvalues.resize(0);
    return result;
  }
  for (const SymmetricPair& p : pairs)
    if (p.sample < 0 || p.sample >= n || p.image < 0 || p.image >= n)
      throw InvalidInputException("symmetry-factored embedding: pair (" +
                                  std::to_string(p.sample) + ", " + std::to_string(p.image) +
                                  ") outside the " + std::to_string(n) + " samples");

  const auto start = std::chrono::steady_clock::now();
  const double width = options.sigma * options.diameter;
  const float cutoff = static_cast<float>(options.cutoff_sigmas * width);
  const IndexLists images = make_lists(n, pairs, true);
  const IndexLists preimages = make_lists(n, pairs, false);

  // 1. Symmetrized table within the cutoff: d'(i,k) = min(d(i,k), d(k,i)), entries present
  //    in both rows only (so the pattern and the values are exactly symmetric).
  struct NoScratch {};
  tbb::enumerable_thread_specific<NoScratch> no_scratch;
  CompressedRows table = build_rows(n, no_scratch, [&](int i, NoScratch&, auto&& sink) {
    const GeodesicTable::Row& row = geodesics.row(i);
    for (std::size_t q = 0; q < row.size(); ++q) {
      const int k = row.neighbor[q];
      if (k < 0 || k >= n || k == i) continue;
      const int back = geodesics.find(k, i);
      if (back < 0) continue;
      const float d = std::min(row.distance[q], geodesics.row(k).distance[back]);
      if (d <= cutoff) sink(k, d);
    }
  });

  // 2. Eq. 14 row by row: S_ij = min over
  //    (B) j' in {i} + img(i), j in {j'} + N'(j'):  d'(j, j')
  //    (A) i' in {i} + N'(i),  j in pre(i'):         d'(i, i')   (i' an image of j)
  //    The identity terms of (A) repeat those of (B), so (A) runs over pre-images only.
  tbb::enumerable_thread_specific<RowScratch> row_scratch([n] {
    RowScratch s;
    s.best.assign(n, std::numeric_limits<float>::infinity());
    return s;
  });
  auto dissimilarity_row = [&](int i, RowScratch& s, auto&& sink) {
    auto offer = [&s](std::int32_t j, float d) {
      float& b = s.best[j];
      if (b == std::numeric_limits<float>::infinity()) s.touched.push_back(j);
      if (d < b) b = d;
    };
    auto from_image = [&](std::int32_t jp) {  // (B) for one image j' of i
      offer(jp, 0.0f);
      for (std::int64_t p = table.offsets[jp]; p < table.offsets[jp + 1]; ++p)
        offer(table.column[p], table.value[p]);
    };
    from_image(i);
    for (const std::int32_t* jp = images.begin(i); jp != images.end(i); ++jp) from_image(*jp);
    for (const std::int32_t* j = preimages.begin(i); j != preimages.end(i); ++j) offer(*j, 0.0f);
    for (std::int64_t p = table.offsets[i]; p < table.offsets[i + 1]; ++p) {
      const std::int32_t ip = table.column[p];
      for (const std::int32_t* j = preimages.begin(ip); j != preimages.end(ip); ++j)
        offer(*j, table.value[p]);
    }
    std::sort(s.touched.begin(), s.touched.end());
    for (std::int32_t j : s.touched) {
      const float d = s.best[j];
      s.best[j] = std::numeric_limits<float>::infinity();
      if (d <= cutoff) {
        const double z = d / width;
        sink(j, static_cast<float>(std::exp(-z * z)));
      }
    }
    s.touched.clear();
  };
  CompressedRows kernel = build_rows(n, row_scratch, dissimilarity_row);
  row_scratch.clear();
  table = CompressedRows();
  result.nonzeros = kernel.column.size();

  // 3. Degrees (row sums of C~, in column order) and A = D^-1/2 C~ D^-1/2 in place. The
  //    product inv_sqrt[i] * inv_sqrt[j] is commutative, so A stays exactly symmetric.
  Eigen::VectorXd degree(n), inv_sqrt_degree(n);
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (std::int64_t p = kernel.offsets[i]; p < kernel.offsets[i + 1]; ++p) s += kernel.value[p];
    degree[i] = s;  // >= 1: the diagonal S_ii = 0 is always present
    inv_sqrt_degree[i] = 1.0 / std::sqrt(s);
  }
  CompressedRows& a = kernel;
  for (int i = 0; i < n; ++i)
    for (std::int64_t p = a.offsets[i]; p < a.offsets[i + 1]; ++p)
      a.value[p] = static_cast<float>(a.value[p] * (inv_sqrt_degree[i] * inv_sqrt_degree[a.column[p]]));
  const auto assembled = std::chrono::steady_clock::now();
  result.assembly_seconds = std::chrono::duration<double>(assembled - start).count();

  // 4. Connected components of the pattern (labels in order of their lowest sample), then
  //    the top eigenpairs of each block of A separately: A is block diagonal, so its
  //    eigenpairs are the union of the blocks' (eigenvectors zero outside their block).
  //    Solving per block keeps exactly degenerate eigenvalues (the eigenvalue 1 of every
  //    component, identical components) out of one Lanczos run, which could miss copies.
  std::vector<std::vector<int>> members;
  {
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (int i = 0; i < n; ++i)
      for (std::int64_t p = a.offsets[i]; p < a.offsets[i + 1]; ++p) unite(parent, i, a.column[p]);
    std::vector<int> label(n, -1);
    for (int i = 0; i < n; ++i) {
      const int root = find_root(parent, i);
      if (label[root] < 0) {
        label[root] = static_cast<int>(members.size());
        members.emplace_back();
      }
      members[label[root]].push_back(i);
    }
    result.num_components = static_cast<int>(members.size());
  }

  const int k = std::min(options.num_eigenpairs, n);
  struct Candidate {
    double lambda;
    int component;
    int order;  // rank within its component
    Eigen::VectorXd phi;  // on the component's members
  };
  std::vector<Candidate> candidates;
  std::vector<int> local(n, -1);
  for (int c = 0; c < static_cast<int>(members.size()); ++c) {
    const std::vector<int>& m = members[c];
    const int size = static_cast<int>(m.size());
    const int kc = std::min(k, size);
    if (size == 1) {
      candidates.push_back({1.0, c, 0, Eigen::VectorXd::Ones(1)});
      continue;
    }
    for (int q = 0; q < size; ++q) local[m[q]] = q;
    // One component (the common case): the block is A itself, no copy.
    CompressedRows block_storage;
    const CompressedRows* block = &a;
    if (members.size() > 1) {
      block_storage.offsets.assign(static_cast<std::size_t>(size) + 1, 0);
      for (int q = 0; q < size; ++q)
        block_storage.offsets[q + 1] =
            block_storage.offsets[q] + (a.offsets[m[q] + 1] - a.offsets[m[q]]);
      block_storage.column.reserve(block_storage.offsets[size]);
      block_storage.value.reserve(block_storage.offsets[size]);
      for (int q = 0; q < size; ++q)
        for (std::int64_t p = a.offsets[m[q]]; p < a.offsets[m[q] + 1]; ++p) {
          block_storage.column.push_back(local[a.column[p]]);  // increasing: m is sorted
          block_storage.value.push_back(a.value[p]);
        }
      block = &block_storage;
    }
    Eigen::VectorXd lambda;
    Eigen::MatrixXd phi;
    int ncv = options.krylov_dimension > 0 ? std::max(options.krylov_dimension, kc + 1)
                                           : std::max(2 * kc + 1, kc + 30);
    if (size <= std::max(ncv, 300)) {
      // Small block: dense solve (exact and deterministic).
      Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(size, size);
      for (int q = 0; q < size; ++q)
        for (std::int64_t p = block->offsets[q]; p < block->offsets[q + 1]; ++p)
          dense(q, block->column[p]) = block->value[p];
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(dense);
      if (solver.info() != Eigen::Success)
        throw SolverException("symmetry-factored embedding: dense eigensolver failed");
      lambda = solver.eigenvalues().reverse().head(kc);
      phi = solver.eigenvectors().rowwise().reverse().leftCols(kc);
    } else {
      SymmetricSparseProduct op(*block);
      int max_iterations = options.max_iterations;
      bool solved = false;
      for (int attempt = 0; attempt < 3 && !solved; ++attempt) {
        ncv = std::min(ncv, size);
        Spectra::SymEigsSolver<SymmetricSparseProduct> eigs(op, kc, ncv);
        eigs.init();
        eigs.compute(Spectra::SortRule::LargestAlge, max_iterations, options.tolerance,
                     Spectra::SortRule::LargestAlge);
        if (eigs.info() == Spectra::CompInfo::Successful) {
          lambda = eigs.eigenvalues();
          phi = eigs.eigenvectors();
          result.krylov_dimension = std::max(result.krylov_dimension, ncv);
          result.iterations += static_cast<int>(eigs.num_iterations());
          solved = true;
        } else if (ncv < size) {
          ncv *= 2;
          max_iterations *= 2;
        } else {
          max_iterations *= 2;
        }
      }
      if (!solved)
        throw SolverException("symmetry-factored embedding: eigensolver did not converge (" +
                              std::to_string(kc) + " eigenpairs of a component of " +
                              std::to_string(size) + " samples, ncv up to " +
                              std::to_string(ncv) + ")");
    }
    for (int q = 0; q < kc; ++q) candidates.push_back({lambda[q], c, q, phi.col(q)});
  }
  // The top K over all components: eigenvalue descending; ties (the eigenvalue 1 of every
  // component) by component size descending, then lowest sample, then rank.
  std::stable_sort(candidates.begin(), candidates.end(), [&](const Candidate& x, const Candidate& y) {
    if (x.lambda != y.lambda) return x.lambda > y.lambda;
    if (members[x.component].size() != members[y.component].size())
      return members[x.component].size() > members[y.component].size();
    if (x.component != y.component) return x.component < y.component;
    return x.order < y.order;
  });
  candidates.resize(std::min<std::size_t>(candidates.size(), k));
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - assembled).count();

  // 5. psi = sqrt(vol) D^-1/2 phi (unit norm in the stationary measure pi = D / vol), sign
  //    fixed by the largest-magnitude entry (lowest index on ties), then scaled by lambda^t.
  const double vol = degree.sum();
  const int kk = static_cast<int>(candidates.size());
  result.eigenvalues.resize(kk);
  result.coordinates = Eigen::MatrixXd::Zero(n, kk);
  for (int col = 0; col < kk; ++col) {
    const Candidate& cand = candidates[col];
    const std::vector<int>& m = members[cand.component];
    Eigen::VectorXd psi(m.size());
    for (std::size_t q = 0; q < m.size(); ++q)
      psi[q] = std::sqrt(vol) * inv_sqrt_degree[m[q]] * cand.phi[q];
    Eigen::Index arg = 0;
    for (Eigen::Index q = 1; q < psi.size(); ++q)
      if (std::abs(psi[q]) > std::abs(psi[arg])) arg = q;
    if (psi[arg] < 0) psi = -psi;
    const double l = cand.lambda;
    const double scale = (l < 0 ? -1.0 : 1.0) * std::pow(std::abs(l), options.diffusion_time);
    for (std::size_t q = 0; q < m.size(); ++q) result.coordinates(m[q], col) = scale * psi[q];
    result.eigenvalues[col] = l;
  }
  return result;
}

Eigen::VectorXd sfe_distance_from(const SymmetryFactoredEmbedding& embedding, int sample) {
  const Eigen::Index n = embedding.coordinates.rows();
  if (sample < 0 || sample >= n)
    throw InvalidInputException("sfe_distance_from: sample " + std::to_string(sample) +
                                " outside the " + std::to_string(n) + " samples");
  const Eigen::RowVectorXd x = embedding.coordinates.row(sample);
  return (embedding.coordinates.rowwise() - x).rowwise().norm();
}

double sfe_distance(const SymmetryFactoredEmbedding& embedding, int a, int b) {
  const Eigen::Index n = embedding.coordinates.rows();
  if (a < 0 || a >= n || b < 0 || b >= n)
    throw InvalidInputException("sfe_distance: sample outside the " + std::to_string(n) +
                                " samples");
  return (embedding.coordinates.row(a) - embedding.coordinates.row(b)).norm();
}

}  // namespace rsym

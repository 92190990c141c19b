#include "kernels/spectral_symmetry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "kernels/farthest_point_order.h"
#include "kernels/local_geodesics.h"
#include "kernels/nearest_sample.h"
#include "kernels/portable_random.h"
#include "kernels/wave_kernel.h"

namespace rsym {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// The squared distance from q to the row p of `dims` values, summed in coordinate order: the
// one formula of every nearest-neighbour answer here, so equal inputs give equal bits.
double squared_distance(const double* q, const double* p, int dims) {
  double d2 = 0;
  for (int d = 0; d < dims; ++d) {
    const double t = q[d] - p[d];
    d2 += t * t;
  }
  return d2;
}

// For every row of q, the row of p nearest it (ties: the lower row), by dense products over
// fixed blocks of rows (run in parallel; the blocks, hence the sums, do not depend on it).
std::vector<int> nearest_rows(const RowMatrix& q, const RowMatrix& p) {
  const Eigen::VectorXd p2 = p.rowwise().squaredNorm();
  std::vector<int> out(static_cast<std::size_t>(q.rows()), -1);
  constexpr int kBlock = 256;
  const int blocks = static_cast<int>((q.rows() + kBlock - 1) / kBlock);
  tbb::parallel_for(0, blocks, [&](int b) {
    const int begin = b * kBlock;
    const int rows = std::min<int>(kBlock, static_cast<int>(q.rows()) - begin);
    const Eigen::MatrixXd cross = q.middleRows(begin, rows) * p.transpose();
    for (int i = 0; i < rows; ++i) {
      int best = 0;
      double best_value = kInfinity;
      for (int j = 0; j < p.rows(); ++j) {
        const double value = p2(j) - 2 * cross(i, j);
        if (value < best_value) {
          best_value = value;
          best = j;
        }
      }
      out[static_cast<std::size_t>(begin + i)] = best;
    }
  });
  return out;
}

// The shortlist tolerance of the two searches below: running squared distances, summed in
// another order than squared_distance or updated in place, drift by rounding by far less than
// 1e-10 of the bound 4 max |row|^2 of every squared distance between `points` and `queries`.
double shortlist_tolerance(const RowMatrix& points, const std::vector<const RowMatrix*>& queries) {
  double largest = points.rows() > 0 ? points.rowwise().squaredNorm().maxCoeff() : 0.0;
  for (const RowMatrix* m : queries)
    if (m->rows() > 0) largest = std::max(largest, m->rowwise().squaredNorm().maxCoeff());
  return 1e-10 * 4 * largest;
}

// The distance from q to the nearest row of `points`, as an exhaustive search computes it:
// `running` (one approximate squared distance per row) shortlists the rows within `tolerance`
// of its minimum, and those are measured exactly (squared_distance).
double shortlisted_nearest(const Eigen::ArrayXd& running, double tolerance, const double* q, const RowMatrix& points) {
  const int dims = static_cast<int>(points.cols());
  const double cutoff = running.minCoeff() + tolerance;
  double best = kInfinity;
  for (int y = 0; y < static_cast<int>(points.rows()); ++y)
    if (running(y) <= cutoff)
      best = std::min(best, squared_distance(q, points.data() + static_cast<std::ptrdiff_t>(y) * dims, dims));
  return std::sqrt(std::max(0.0, best));
}

// For every non-identity sign vector v (bit i set: coordinate i flipped) and query row x of
// `queries`, the distance from diag(s_v) x to the nearest row of `points` (k columns, k < 31),
// at [(v - 1) * Q + x]: an exhaustive search's answer, without one search per vector. The
// vectors are visited in Gray-code order, so consecutive ones differ in one flip, and flipping
// coordinate i changes every squared distance by 4 s_i x_i y_i: one multiply-add per point
// instead of a search. The running values are recomputed every kRefresh vectors, so their drift
// stays far below shortlist_tolerance. Work per query: 2^k (2 S) plus S k every kRefresh vectors.
std::vector<double> sign_flip_residuals(const RowMatrix& points, const RowMatrix& queries) {
  constexpr int kRefresh = 64;
  const int num_points = static_cast<int>(points.rows()), dims = static_cast<int>(points.cols());
  const int num_queries = static_cast<int>(queries.rows());
  const int num_signs = (1 << dims) - 1;
  std::vector<double> residual(static_cast<std::size_t>(num_signs) * static_cast<std::size_t>(num_queries), kInfinity);
  if (num_points == 0) return residual;
  const Eigen::MatrixXd columns = points;  // column-major: one coordinate of every point, contiguous
  const double tolerance = shortlist_tolerance(points, {&queries});
  const auto recompute = [&](const std::vector<double>& q, Eigen::ArrayXd& d2) {
    d2.setZero();
    for (int d = 0; d < dims; ++d) d2 += (q[static_cast<std::size_t>(d)] - columns.col(d).array()).square();
  };
  tbb::parallel_for(0, num_queries, [&](int x) {
    std::vector<double> q(queries.row(x).data(), queries.row(x).data() + dims);
    Eigen::ArrayXd d2(num_points);
    recompute(q, d2);
    for (int g = 1; g <= num_signs; ++g) {
      const int bit = __builtin_ctz(static_cast<unsigned>(g));
      const double coefficient = 4 * q[static_cast<std::size_t>(bit)];
      q[static_cast<std::size_t>(bit)] = -q[static_cast<std::size_t>(bit)];
      if (g % kRefresh == 0) {
        recompute(q, d2);
      } else {
        d2 += coefficient * columns.col(bit).array();
      }
      const int v = g ^ (g >> 1);
      residual[static_cast<std::size_t>(v - 1) * static_cast<std::size_t>(num_queries) + static_cast<std::size_t>(x)] =
          shortlisted_nearest(d2, tolerance, q.data(), points);
    }
  });
  return residual;
}

// For R moved copies of the same Q queries (moved[t]: Q x k) that differ only in coordinates
// [first, first + size), the distance from each moved query to the nearest row of `points`, at
// [t * Q + x]: an exhaustive search's answer, in fewer operations. Per query, every point gets
// one lower bound on its squared distance to all the copies: the squared distance over the
// other coordinates ("outside", shared by the copies) plus (|q_B| - |y_B|)^2 over the block,
// with |q_B| the nearest of the copies' block norms (the copies are the query turned within the
// block, so their norms lie close together). The points are visited in increasing order of the
// bound, each copy adding only the block's coordinates to the outside sum, and a copy's visit
// stops at the first point whose bound exceeds its running minimum plus the shortlist
// tolerance: no later point can be the nearest or be shortlisted. The visited points within
// the tolerance are measured exactly (squared_distance), as in shortlisted_nearest, so the
// answer is the exhaustive one.
std::vector<double> block_residuals(const RowMatrix& points, const std::vector<RowMatrix>& moved, int first, int size) {
  const int num_points = static_cast<int>(points.rows()), dims = static_cast<int>(points.cols());
  const int copies = static_cast<int>(moved.size());
  const int num_queries = copies > 0 ? static_cast<int>(moved[0].rows()) : 0;
  std::vector<double> residual(static_cast<std::size_t>(copies) * static_cast<std::size_t>(num_queries), kInfinity);
  if (num_points == 0 || copies == 0) return residual;
  const Eigen::MatrixXd columns = points;  // column-major: one coordinate of every point, contiguous
  const Eigen::ArrayXd block_norm = points.middleCols(first, size).rowwise().norm().array();
  std::vector<const RowMatrix*> all_moved;
  for (const RowMatrix& m : moved) all_moved.push_back(&m);
  const double tolerance = shortlist_tolerance(points, all_moved);
  constexpr int kLanes = 8;
  const int chunk = std::max(64, num_points / 32);
  tbb::parallel_for(0, num_queries, [&](int x) {
    Eigen::ArrayXd outside = Eigen::ArrayXd::Zero(num_points);
    for (int d = 0; d < dims; ++d)
      if (d < first || d >= first + size) outside += (moved[0](x, d) - columns.col(d).array()).square();
    double low = kInfinity, high = 0;  // the copies' block norms
    for (const RowMatrix& m : moved) {
      const double norm = m.row(x).segment(first, size).norm();
      low = std::min(low, norm);
      high = std::max(high, norm);
    }
    const Eigen::ArrayXd gap = (low - block_norm).max(block_norm - high).max(0.0);
    // (bound, point), put in increasing order only as far as a visit reaches: each extension
    // selects the next chunk (nth_element) and sorts it. Beside it, the same points' outside
    // sums and block coordinates (coordinate-major), contiguous in that order.
    std::vector<std::pair<double, int>> order(static_cast<std::size_t>(num_points));
    for (int y = 0; y < num_points; ++y) order[static_cast<std::size_t>(y)] = {outside(y) + gap(y) * gap(y), y};
    const std::size_t padded = static_cast<std::size_t>(num_points + kLanes);
    std::vector<double> sorted_outside(padded, kInfinity), sorted_block(padded * static_cast<std::size_t>(size), 0.0);
    int ordered = 0;
    const auto extend = [&]() {
      const int end = std::min(num_points, ordered + std::max(chunk, ordered));
      const auto from = order.begin() + ordered, to = order.begin() + end;
      if (end < num_points) std::nth_element(from, to, order.end());
      std::sort(from, to);
      for (int j = ordered; j < end; ++j) {
        const int y = order[static_cast<std::size_t>(j)].second;
        sorted_outside[static_cast<std::size_t>(j)] = outside(y);
        for (int d = 0; d < size; ++d) sorted_block[static_cast<std::size_t>(d) * padded + static_cast<std::size_t>(j)] = points(y, first + d);
      }
      ordered = end;
    };
    std::vector<double> running(padded);
    for (int t = 0; t < copies; ++t) {
      const double* q = moved[static_cast<std::size_t>(t)].row(x).data();
      // kLanes points at a time (no dependence between them, so the loop vectorizes); the
      // padding past the points has an infinite outside sum and is never shortlisted.
      double least = kInfinity;
      int visited = 0;
      while (visited < num_points) {
        while (ordered < num_points && visited + kLanes > ordered) extend();
        if (order[static_cast<std::size_t>(visited)].first > least + tolerance) break;
        double* value = running.data() + visited;
        for (int i = 0; i < kLanes; ++i) value[i] = sorted_outside[static_cast<std::size_t>(visited + i)];
        for (int d = 0; d < size; ++d) {
          const double c = q[first + d];
          const double* b = sorted_block.data() + static_cast<std::size_t>(d) * padded + static_cast<std::size_t>(visited);
          for (int i = 0; i < kLanes; ++i) value[i] += (c - b[i]) * (c - b[i]);
        }
        for (int i = 0; i < kLanes; ++i) least = std::min(least, value[i]);
        visited = std::min(num_points, visited + kLanes);
      }
      double best = kInfinity;
      for (int j = 0; j < visited; ++j)
        if (running[static_cast<std::size_t>(j)] <= least + tolerance)
          best = std::min(best, squared_distance(q, points.row(order[static_cast<std::size_t>(j)].second).data(), dims));
      residual[static_cast<std::size_t>(t) * static_cast<std::size_t>(num_queries) + static_cast<std::size_t>(x)] =
          std::sqrt(std::max(0.0, best));
    }
  });
  return residual;
}

// The symmetric orthogonal matrix nearest A in the Frobenius norm: U sign(D) U^T for the
// eigendecomposition U D U^T of (A + A^T) / 2.
Eigen::MatrixXd nearest_involution(const Eigen::MatrixXd& a) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (a + a.transpose()));
  Eigen::VectorXd sign = eig.eigenvalues().unaryExpr([](double x) { return x < 0 ? -1.0 : 1.0; });
  return eig.eigenvectors() * sign.asDiagonal() * eig.eigenvectors().transpose();
}

// The orthogonal involutions of an eigenspace of dimension s the search tries: +-I; for s = 2
// the reflections of the plane at `angles` evenly spaced angles; for s > 2 +-(I - 2 u u^T) for
// `directions` random unit vectors u.
std::vector<Eigen::MatrixXd> involutions(int s, const SpectralSymmetryOptions& options) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(s, s);
  std::vector<Eigen::MatrixXd> out{identity, -identity};
  if (s == 2) {
    for (int j = 0; j < options.plane_angles; ++j) {
      const double t = 2 * kPi * j / options.plane_angles;
      Eigen::MatrixXd r(2, 2);
      r << std::cos(t), std::sin(t), std::sin(t), -std::cos(t);
      out.push_back(r);
    }
    return out;
  }
  std::mt19937_64 random(options.seed + static_cast<std::uint64_t>(s));
  for (int j = 0; j < options.householder_directions; ++j) {
    Eigen::VectorXd u(s);
    for (int i = 0; i < s; ++i) {  // Box-Muller: a standard normal per coordinate
      const double a = 1.0 - uniform01(random), b = uniform01(random);
      u(i) = std::sqrt(-2 * std::log(a)) * std::cos(2 * kPi * b);
    }
    if (u.norm() == 0) continue;
    u.normalize();
    const Eigen::MatrixXd h = identity - 2 * u * u.transpose();
    out.push_back(h);
    out.push_back(-h);
  }
  return out;
}

struct Candidate {
  Eigen::MatrixXd c;       // search_eigenpairs x search_eigenpairs, then the refined k x k
  std::vector<int> image;  // on the refinement samples: index into them
  double orthogonality = 0;
  double motion = 0;
  double distortion = 0;
  double fixed = 0;  // share of the refinement samples that are their own image
};

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

// +1 when the map keeps the orientation of most sample triangles (s, t1, t2) with t1, t2 at
// Euclidean distance r/2 to r from s and about a right angle apart, -1 when it reverses it.
int map_orientation(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex, const std::vector<int>& image,
                    double radius) {
  const int num_samples = static_cast<int>(sample_vertex.size());
  const int probes = std::min(num_samples, 400);
  const auto at = [&](int s) { return mesh.position(sample_vertex[static_cast<std::size_t>(s)]); };
  const auto turn = [&](int a, int b, int c) {
    const Eigen::Vector3d n = mesh.vertex_normal(sample_vertex[static_cast<std::size_t>(a)]);
    return n.dot((at(b) - at(a)).cross(at(c) - at(a)));
  };
  long long vote = 0;
  for (int k = 0; k < probes; ++k) {
    const int s = static_cast<int>(static_cast<long long>(k) * num_samples / probes);
    const Eigen::Vector3d p = at(s);
    const Eigen::Vector3d n = mesh.vertex_normal(sample_vertex[static_cast<std::size_t>(s)]);
    int t1 = -1;
    double t1_gap = kInfinity;
    std::vector<int> ring;
    for (int t = 0; t < num_samples; ++t) {
      const double d = (at(t) - p).norm();
      if (d < 0.5 * radius || d > radius) continue;
      ring.push_back(t);
      if (std::abs(d - 0.75 * radius) < t1_gap) {
        t1_gap = std::abs(d - 0.75 * radius);
        t1 = t;
      }
    }
    if (t1 < 0) continue;
    const Eigen::Vector3d u = ((at(t1) - p) - n.dot(at(t1) - p) * n).normalized();
    int t2 = -1;
    double t2_cos = 0.7;  // at least 45 degrees from t1
    for (const int t : ring) {
      const Eigen::Vector3d v = ((at(t) - p) - n.dot(at(t) - p) * n).normalized();
      if (std::abs(u.dot(v)) < t2_cos) {
        t2_cos = std::abs(u.dot(v));
        t2 = t;
      }
    }
    if (t2 < 0) continue;
    const int a = image[static_cast<std::size_t>(s)], b = image[static_cast<std::size_t>(t1)],
              c = image[static_cast<std::size_t>(t2)];
    if (a == b || a == c || b == c) continue;
    const double before = turn(s, t1, t2), after = turn(a, b, c);
    if (before != 0 && after != 0) vote += (before > 0) == (after > 0) ? 1 : -1;
  }
  return vote >= 0 ? 1 : -1;
}

}  // namespace

std::vector<SpectralSymmetryMap> spectral_symmetry_maps(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                                        const SpectralSymmetryOptions& options) {
  if (!(options.radius > 0) || !std::isfinite(options.radius))
    throw std::invalid_argument("spectral_symmetry_maps: radius must be finite and > 0");
  if (options.eigenpairs < 2 || options.search_eigenpairs < 1 || options.search_eigenpairs > options.eigenpairs ||
      options.search_eigenpairs > 20)
    throw std::invalid_argument("spectral_symmetry_maps: need 1 <= search_eigenpairs <= min(20, eigenpairs)");
  if (options.queries < 1 || options.sign_candidates < 0 || options.plain_candidates < 0 || options.sweeps < 0 ||
      options.plane_angles < 1 || options.householder_directions < 0 || options.refinement_iterations < 1 ||
      options.refinement_samples < 2 || options.max_maps < 1 || options.motion_landmarks < 1 || options.distortion_landmarks < 1 || !(options.min_motion >= 0) ||
      !(options.max_fixed_share >= 0 && options.max_fixed_share <= 1) ||
      !(options.eigenvalue_gap >= 0))
    throw std::invalid_argument("spectral_symmetry_maps: a count or a bound is out of range");
  for (const int k : options.refinement_sizes)
    if (k < 1) throw std::invalid_argument("spectral_symmetry_maps: refinement sizes must be >= 1");

  const TriangleMesh& triangles = mesh.mesh();
  const int n = triangles.num_vertices();
  const int num_samples = static_cast<int>(sample_vertex.size());
  const int num_pairs = options.eigenpairs;
  if (n < num_pairs + 2 || num_samples < 4) return {};

  // 1. The spectrum, at the samples.
  LaplaceSpectrumOptions spectrum_options;
  spectrum_options.max_eigenpairs = num_pairs + 1;
  const LaplaceSpectrum spectrum = laplace_spectrum(triangles, spectrum_options);
  const Eigen::VectorXd& all_values = spectrum.eigenvalues;
  if (all_values.size() < num_pairs + 1 || !(all_values(1) > 1e-8 * all_values.cwiseAbs().maxCoeff()))
    return {};  // several components: the spectrum mixes their constants
  const Eigen::VectorXd values = all_values.segment(1, num_pairs);
  const Eigen::VectorXd weight = values.cwiseSqrt().cwiseInverse();
  RowMatrix phi(num_samples, num_pairs);
  for (int s = 0; s < num_samples; ++s)
    phi.row(s) = spectrum.eigenvectors.row(sample_vertex[static_cast<std::size_t>(s)]).segment(1, num_pairs);

  // 2. Signs, scored on random samples against the embedding of every sample.
  const int k0 = options.search_eigenpairs;
  const RowMatrix embedding = phi.leftCols(k0) * weight.head(k0).asDiagonal();
  std::mt19937_64 random(options.seed);
  std::vector<int> pool(static_cast<std::size_t>(num_samples));
  std::iota(pool.begin(), pool.end(), 0);
  const int num_queries = std::min(options.queries, num_samples);
  for (int i = 0; i < num_queries; ++i) {  // a partial Fisher-Yates shuffle
    const int j = i + static_cast<int>(uniform01(random) * (num_samples - i));
    std::swap(pool[static_cast<std::size_t>(i)], pool[static_cast<std::size_t>(j)]);
  }
  RowMatrix query_phi(num_queries, k0), query_embedding(num_queries, k0);
  for (int i = 0; i < num_queries; ++i) {
    query_phi.row(i) = phi.row(pool[static_cast<std::size_t>(i)]).head(k0);
    query_embedding.row(i) = embedding.row(pool[static_cast<std::size_t>(i)]);
  }
  // The queries moved by C (Q x k0, in the embedding's weights).
  const auto move = [&](const Eigen::MatrixXd& c) { return RowMatrix(query_phi * c * weight.head(k0).asDiagonal()); };
  // (divided score, undivided residual) of the moved queries; residual_of[i]: the distance from
  // moved query i to the nearest embedded sample (sign_flip_residuals, block_residuals).
  const auto score_of = [&](const RowMatrix& moved, const double* residual_of) {
    double residual = 0, displacement = 0;
    for (int i = 0; i < num_queries; ++i) {
      residual += residual_of[i];
      displacement += (moved.row(i) - query_embedding.row(i)).norm();
    }
    residual /= num_queries;
    displacement /= num_queries;
    return std::pair<double, double>{displacement > 0 ? residual / displacement : kInfinity, residual};
  };
  const int num_signs = (1 << k0) - 1;  // sign vector v: bit i set flips phi_i; v = 0 is the identity
  std::vector<std::pair<double, double>> sign_score(static_cast<std::size_t>(num_signs));
  const auto sign_matrix = [k0](int v) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Identity(k0, k0);
    for (int i = 0; i < k0; ++i)
      if (v & (1 << i)) c(i, i) = -1;
    return c;
  };
  // diag(s) e(x) is the moved query of the sign matrix exactly, so these are its residuals.
  const std::vector<double> flip_residual = sign_flip_residuals(embedding, query_embedding);
  tbb::parallel_for(1, num_signs + 1, [&](int v) {
    sign_score[static_cast<std::size_t>(v - 1)] =
        score_of(move(sign_matrix(v)), flip_residual.data() + static_cast<std::ptrdiff_t>(v - 1) * num_queries);
  });
  std::vector<int> by_divided(static_cast<std::size_t>(num_signs)), by_plain;
  std::iota(by_divided.begin(), by_divided.end(), 1);
  by_plain = by_divided;
  std::stable_sort(by_divided.begin(), by_divided.end(), [&](int a, int b) {
    return sign_score[static_cast<std::size_t>(a - 1)].first < sign_score[static_cast<std::size_t>(b - 1)].first;
  });
  std::stable_sort(by_plain.begin(), by_plain.end(), [&](int a, int b) {
    return sign_score[static_cast<std::size_t>(a - 1)].second < sign_score[static_cast<std::size_t>(b - 1)].second;
  });
  std::vector<int> starts;
  for (int i = 0; i < std::min(options.sign_candidates, num_signs); ++i) starts.push_back(by_divided[static_cast<std::size_t>(i)]);
  for (int i = 0; i < std::min(options.plain_candidates, num_signs); ++i) starts.push_back(by_plain[static_cast<std::size_t>(i)]);

  // 3. Near-degenerate eigenspaces, searched as blocks.
  std::vector<std::pair<int, int>> blocks;  // (first, size) of runs of more than one eigenvalue
  for (int i = 0; i < k0;) {
    int j = i + 1;
    while (j < k0 && (values(j) - values(j - 1)) / values(j - 1) < options.eigenvalue_gap) ++j;
    if (j - i > 1) blocks.emplace_back(i, j - i);
    i = j;
  }
  std::vector<std::vector<Eigen::MatrixXd>> block_involutions;
  for (const auto& [first, size] : blocks) block_involutions.push_back(involutions(size, options));
  std::vector<Eigen::MatrixXd> searched(starts.size());
  tbb::parallel_for(std::size_t(0), starts.size(), [&](std::size_t i) {
    Eigen::MatrixXd c = sign_matrix(starts[i]);
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(k0, k0);
    for (int sweep = 0; sweep < options.sweeps; ++sweep)
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        const auto [first, size] = blocks[b];
        // Every involution of the block that does not make C the identity, moved queries and all.
        const Eigen::MatrixXd start_block = c.block(first, first, size, size);
        std::vector<const Eigen::MatrixXd*> tried;
        std::vector<RowMatrix> moved;
        for (const Eigen::MatrixXd& r : block_involutions[b]) {
          c.block(first, first, size, size) = r;
          if ((c - identity).cwiseAbs().maxCoeff() < 1e-12) continue;
          tried.push_back(&r);
          moved.push_back(move(c));
        }
        const std::vector<double> residual = block_residuals(embedding, moved, first, size);
        double best = kInfinity;
        Eigen::MatrixXd chosen = start_block;
        for (std::size_t t = 0; t < tried.size(); ++t) {
          const double e = score_of(moved[t], residual.data() + static_cast<std::ptrdiff_t>(t) * num_queries).first;
          if (e < best) {
            best = e;
            chosen = *tried[t];
          }
        }
        c.block(first, first, size, size) = chosen;
      }
    searched[i] = c;
  });
  // Each start both as searched and as its plain signs: the search over an eigenspace can
  // settle on a rotation that undoes the start's flips there and turns it into the identity.
  std::vector<Eigen::MatrixXd> proposals;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    proposals.push_back(searched[i]);
    proposals.push_back(sign_matrix(starts[i]));
  }
  std::vector<Candidate> candidates;
  for (const Eigen::MatrixXd& c : proposals) {
    bool repeated = false;
    for (const Candidate& kept : candidates) repeated = repeated || (c - kept.c).cwiseAbs().maxCoeff() < 0.3;
    if (!repeated) candidates.push_back({c, {}, 0, 0});
  }

  // 4. Refinement on evenly spread samples (their order is random, poisson_sampling.h), uniform quadrature.
  const int m = std::min(num_samples, options.refinement_samples);
  std::vector<int> refined(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) refined[static_cast<std::size_t>(i)] = static_cast<int>(static_cast<long long>(i) * num_samples / m);
  RowMatrix phi_refined(m, num_pairs);
  for (int i = 0; i < m; ++i) phi_refined.row(i) = phi.row(refined[static_cast<std::size_t>(i)]);
  // Quadrature: each refinement sample weighs the lumped mass of the vertices nearest it.
  std::vector<int> refined_vertex(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) refined_vertex[static_cast<std::size_t>(i)] = sample_vertex[static_cast<std::size_t>(refined[static_cast<std::size_t>(i)])];
  const std::vector<int> owner = nearest_sample_of_vertex(mesh, refined_vertex);
  const Eigen::VectorXd vertex_mass = laplace_operator(triangles).mass;
  Eigen::VectorXd quadrature = Eigen::VectorXd::Zero(m);
  for (int v = 0; v < n; ++v)
    if (owner[static_cast<std::size_t>(v)] >= 0) quadrature(owner[static_cast<std::size_t>(v)]) += vertex_mass(v);
  const auto correlation = [&](int k, const std::vector<int>& image) {  // A = Phi_k^T M Phi_k[T]
    RowMatrix moved(m, k);
    for (int i = 0; i < m; ++i) moved.row(i) = phi_refined.row(image[static_cast<std::size_t>(i)]).head(k);
    return Eigen::MatrixXd(phi_refined.leftCols(k).transpose() * quadrature.asDiagonal() * moved);
  };
  // Landmarks for the motion test: a farthest-point order over the refinement samples (the
  // extremities, which every non-identity isometry moves far), with whole-surface geodesic
  // distances to every refinement sample.
  const FarthestPointOrder landmarks = farthest_point_order(mesh, refined_vertex, std::min(options.motion_landmarks, m));
  const std::vector<int>& landmark = landmarks.order;
  const std::vector<std::vector<double>>& landmark_distance = landmarks.distance;
  std::vector<int> sizes;
  for (const int k : options.refinement_sizes)
    if (k > k0 && k <= num_pairs && (sizes.empty() || k > sizes.back())) sizes.push_back(k);
  if (sizes.empty() || sizes.back() != num_pairs) sizes.push_back(num_pairs);
  tbb::parallel_for(std::size_t(0), candidates.size(), [&](std::size_t i) {
    Candidate& candidate = candidates[i];
    const Eigen::VectorXd w0 = weight.head(k0);
    candidate.image = nearest_rows(phi_refined.leftCols(k0) * candidate.c * w0.asDiagonal(),
                                   phi_refined.leftCols(k0) * w0.asDiagonal());
    for (const int k : sizes) {
      const Eigen::VectorXd w = weight.head(k);
      const RowMatrix target = phi_refined.leftCols(k) * w.asDiagonal();
      for (int it = 0; it < options.refinement_iterations; ++it) {
        candidate.c = nearest_involution(correlation(k, candidate.image));
        candidate.image = nearest_rows(phi_refined.leftCols(k) * candidate.c * w.asDiagonal(), target);
      }
    }
    candidate.orthogonality = correlation(num_pairs, candidate.image).squaredNorm() / num_pairs;
    std::vector<double> moved;
    for (std::size_t j = 0; j < landmark.size(); ++j) {
      const int l = landmark[j];
      moved.push_back(landmark_distance[j][static_cast<std::size_t>(candidate.image[static_cast<std::size_t>(l)])]);
    }
    candidate.motion = median(moved) / options.radius;
    // Distortion on the refinement samples, as symmetry_maps.h measures it on all of them:
    // median |d(l, y) - d(f(l), f(y))| over the first distortion_landmarks landmarks.
    LocalGeodesicSolver local(mesh);
    std::vector<double> stretch;
    for (std::size_t j = 0; j < landmark.size() && j < static_cast<std::size_t>(options.distortion_landmarks); ++j) {
      const int image_of_l = candidate.image[static_cast<std::size_t>(landmark[j])];
      local.solve(refined_vertex[static_cast<std::size_t>(image_of_l)], kInfinity);
      for (int y = 0; y < m; ++y)
        stretch.push_back(std::abs(landmark_distance[j][static_cast<std::size_t>(y)] -
                                   local.distance(refined_vertex[static_cast<std::size_t>(candidate.image[static_cast<std::size_t>(y)])])));
    }
    candidate.distortion = median(stretch) / options.radius;
    int fixed = 0;
    for (int y = 0; y < m; ++y) fixed += candidate.image[static_cast<std::size_t>(y)] == y;
    candidate.fixed = static_cast<double>(fixed) / m;
  });

  // 5. Selection, and the maps on every sample: the acceptable candidates least distorted
  // first, each unlike those chosen before it (refinements from different starts that reach
  // one symmetry give the same nearest neighbours on most refinement samples).
  std::vector<const Candidate*> acceptable;
  for (const Candidate& candidate : candidates)
    if (candidate.motion >= options.min_motion && candidate.fixed <= options.max_fixed_share) acceptable.push_back(&candidate);
  std::stable_sort(acceptable.begin(), acceptable.end(),
                   [](const Candidate* a, const Candidate* b) { return a->distortion < b->distortion; });
  std::vector<const Candidate*> chosen;
  for (const Candidate* candidate : acceptable) {
    if (static_cast<int>(chosen.size()) >= options.max_maps) break;
    bool repeated = false;
    for (const Candidate* other : chosen) {
      int same = 0;
      for (int y = 0; y < m; ++y) same += candidate->image[static_cast<std::size_t>(y)] == other->image[static_cast<std::size_t>(y)];
      repeated = repeated || 2 * same >= m;
    }
    if (!repeated) chosen.push_back(candidate);
  }
  std::vector<SpectralSymmetryMap> maps;
  for (const Candidate* candidate : chosen) {
    SpectralSymmetryMap map;
    map.candidates = static_cast<int>(candidates.size());
    map.orthogonality = candidate->orthogonality;
    map.motion = candidate->motion;
    map.refinement_distortion = candidate->distortion;
    map.fixed_share = candidate->fixed;
    const int k = static_cast<int>(candidate->c.rows());
    const Eigen::VectorXd w = weight.head(k);
    map.image = nearest_rows(phi.leftCols(k) * candidate->c * w.asDiagonal(), phi.leftCols(k) * w.asDiagonal());
    map.orientation = map_orientation(mesh, sample_vertex, map.image, options.radius);
    maps.push_back(std::move(map));
  }
  return maps;
}

}  // namespace rsym

// Local WKS / WKM; see wave_kernel.h for the defaults and why (arms_body tip-tip vs tip-other
// distances, solver crossover); tests/kernels/test_wave_kernel.cpp prints the distance table.
#include "kernels/wave_kernel.h"

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include "kernels/angles.h"
#include "kernels/errors.h"

namespace rsym {

namespace {

// First non-zero Neumann eigenvalue of the unit flat disk: (j'_{1,1})^2, j'_{1,1} = 1.84118.
constexpr double kFirstNeumannZero = 1.8411837813406593;

}  // namespace

// ---------------------------------------------------------------------------------------------

GeodesicPatch extract_geodesic_patch(const HalfedgeMesh& mesh, const LocalGeodesicSolver& solved,
                                     double radius, const GeodesicPatchOptions& options) {
  GeodesicPatch patch;
  const std::vector<int>& reached = solved.reached();
  if (reached.empty()) throw InvalidInputException("extract_geodesic_patch: the solver has not been solved");
  if (!(radius >= 0)) throw InvalidInputException("extract_geodesic_patch: negative radius");
  const int center_vertex = reached.front();  // the source is accepted first (distance 0)
  const TriangleMesh& m = mesh.mesh();
  auto inside = [&](int v) { return solved.distance(v) <= radius; };
  auto inside_count = [&](int f) {
    return int(inside(m.faces(f, 0))) + int(inside(m.faces(f, 1))) + int(inside(m.faces(f, 2)));
  };
  const bool clip = options.clip_at_radius;
  auto face_used = [&](int f) { return clip ? inside_count(f) > 0 : inside_count(f) == 3; };
  // Two used faces are adjacent if their pieces share a segment: the common edge has an
  // inside endpoint (clipping) or both (whole faces; then both endpoints are inside anyway).
  auto edge_shared = [&](int h) {
    return clip ? (inside(mesh.tail(h)) || inside(mesh.head(h))) : true;
  };

  // Candidate faces around the vertices within the radius (sorted: membership by bisection).
  std::vector<int> candidates;
  for (int v : reached) {
    if (!inside(v)) continue;
    for (const int* h = mesh.outgoing_begin(v); h != mesh.outgoing_end(v); ++h) {
      const int f = HalfedgeMesh::face(*h);
      if (face_used(f)) candidates.push_back(f);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  auto candidate_index = [&](int f) {
    auto it = std::lower_bound(candidates.begin(), candidates.end(), f);
    return (it != candidates.end() && *it == f) ? static_cast<int>(it - candidates.begin()) : -1;
  };

  // Faces connected to the centre's fan.
  std::vector<char> kept(candidates.size(), 0);
  std::vector<int> stack;
  for (const int* h = mesh.outgoing_begin(center_vertex); h != mesh.outgoing_end(center_vertex); ++h) {
    const int c = candidate_index(HalfedgeMesh::face(*h));
    if (c >= 0 && !kept[c]) {
      kept[c] = 1;
      stack.push_back(c);
    }
  }
  while (!stack.empty()) {
    const int f = candidates[stack.back()];
    stack.pop_back();
    for (int corner = 0; corner < 3; ++corner) {
      const int h = 3 * f + corner;
      const int t = mesh.twin(h);
      if (t < 0 || !edge_shared(h)) continue;
      const int c = candidate_index(HalfedgeMesh::face(t));
      if (c >= 0 && !kept[c]) {
        kept[c] = 1;
        stack.push_back(c);
      }
    }
  }

  // Vertex keys: a mesh vertex v is (v, -1); a cut point on edge (u inside, w outside) is
  // (u, w) unless it snaps onto u. Polygons are built on keys, then keys are numbered: mesh
  // vertices first (ascending), cut points after (ascending (u, w)) -- deterministic.
  using Key = std::pair<int, int>;
  auto cut_key = [&](int u, int w) -> Key {
    const double du = solved.distance(u), dw = solved.distance(w);
    const double t = std::isfinite(dw) && dw > du ? (radius - du) / (dw - du) : 0.0;
    if (t <= options.snap_fraction) return {u, -1};
    return {u, w};
  };
  std::vector<std::array<Key, 3>> triangles;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (!kept[c]) continue;
    const int f = candidates[c];
    const int v[3] = {m.faces(f, 0), m.faces(f, 1), m.faces(f, 2)};
    const bool in[3] = {inside(v[0]), inside(v[1]), inside(v[2])};
    const int count = int(in[0]) + int(in[1]) + int(in[2]);
    if (count == 3) {
      triangles.push_back({Key{v[0], -1}, Key{v[1], -1}, Key{v[2], -1}});
    } else if (count == 1) {
      int a = 0;
      while (!in[a]) ++a;
      const int b = (a + 1) % 3, cc = (a + 2) % 3;
      triangles.push_back({Key{v[a], -1}, cut_key(v[a], v[b]), cut_key(v[a], v[cc])});
    } else {  // two inside: a, b inside, cc outside, in the face's cyclic order
      int cc = 0;
      while (in[cc]) ++cc;
      const int a = (cc + 1) % 3, b = (cc + 2) % 3;
      const Key ka{v[a], -1}, kb{v[b], -1}, kbc = cut_key(v[b], v[cc]), kac = cut_key(v[a], v[cc]);
      // Quad a, b, bc, ac: split along the shorter diagonal.
      auto pos = [&](const Key& k) -> Eigen::Vector3d {
        if (k.second < 0) return mesh.position(k.first);
        const double du = solved.distance(k.first), dw = solved.distance(k.second);
        const double t = (radius - du) / (dw - du);
        return (1 - t) * mesh.position(k.first) + t * mesh.position(k.second);
      };
      if ((pos(ka) - pos(kbc)).squaredNorm() <= (pos(kb) - pos(kac)).squaredNorm()) {
        triangles.push_back({ka, kb, kbc});
        triangles.push_back({ka, kbc, kac});
      } else {
        triangles.push_back({ka, kb, kac});
        triangles.push_back({kb, kbc, kac});
      }
    }
  }
  // Drop triangles made degenerate by snapping.
  triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                 [](const std::array<Key, 3>& t) {
                                   return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
                                 }),
                  triangles.end());

  std::vector<Key> keys;
  for (const auto& t : triangles) keys.insert(keys.end(), t.begin(), t.end());
  keys.push_back({center_vertex, -1});
  auto key_less = [](const Key& x, const Key& y) {
    const bool xc = x.second >= 0, yc = y.second >= 0;
    if (xc != yc) return !xc;  // mesh vertices first
    return x < y;
  };
  std::sort(keys.begin(), keys.end(), key_less);
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  auto local = [&](const Key& k) {
    return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), k, key_less) - keys.begin());
  };

  const int n = static_cast<int>(keys.size());
  patch.mesh.vertices.resize(n, 3);
  patch.mesh_vertex.assign(n, -1);
  patch.num_mesh_vertices = 0;
  for (int i = 0; i < n; ++i) {
    const Key& k = keys[i];
    if (k.second < 0) {
      patch.mesh.vertices.row(i) = m.vertices.row(k.first);
      patch.mesh_vertex[i] = k.first;
      ++patch.num_mesh_vertices;
    } else {
      const double du = solved.distance(k.first), dw = solved.distance(k.second);
      const double t = (radius - du) / (dw - du);
      patch.mesh.vertices.row(i) = (1 - t) * m.vertices.row(k.first) + t * m.vertices.row(k.second);
      patch.cut_edge.push_back({k.first, k.second});
      patch.cut_weight.push_back(t);
    }
  }
  patch.mesh.faces.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int corner = 0; corner < 3; ++corner) patch.mesh.faces(i, corner) = local(triangles[i][corner]);
  patch.center = local({center_vertex, -1});
  return patch;
}

// ---------------------------------------------------------------------------------------------

LaplaceOperator laplace_operator(const TriangleMesh& patch) {
  const int n = patch.num_vertices();
  const int nf = patch.num_faces();
  if (nf == 0) throw InvalidInputException("laplace_operator: the patch has no faces");
  LaplaceOperator op;
  op.mass = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(nf) * 12);
  for (int f = 0; f < nf; ++f) {
    int idx[3];
    Eigen::Vector3d p[3];
    for (int c = 0; c < 3; ++c) {
      idx[c] = patch.faces(f, c);
      if (idx[c] < 0 || idx[c] >= n) throw InvalidInputException("laplace_operator: face index out of range");
      p[c] = patch.vertices.row(idx[c]).transpose();
    }
    const double double_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(double_area > 0)) throw InvalidInputException("laplace_operator: degenerate face");
    const double area = 0.5 * double_area;
    double cot[3], len2[3];  // cot of the angle at corner c; squared length of the edge opposite c
    bool obtuse_at = false;
    int obtuse_corner = -1;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d a = p[(c + 1) % 3] - p[c];
      const Eigen::Vector3d b = p[(c + 2) % 3] - p[c];
      cot[c] = a.dot(b) / double_area;
      len2[c] = (p[(c + 2) % 3] - p[(c + 1) % 3]).squaredNorm();
      if (a.dot(b) < 0) {
        obtuse_at = true;
        obtuse_corner = c;
      }
    }
    // Stiffness: edge opposite corner c gets weight cot[c] / 2.
    for (int c = 0; c < 3; ++c) {
      const int i = idx[(c + 1) % 3], j = idx[(c + 2) % 3];
      const double w = 0.5 * cot[c];
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
    // Mixed Voronoi areas (Meyer et al. 2003, Fig. 4): Voronoi region for non-obtuse
    // triangles, else half the area to the obtuse corner and a quarter to the others.
    if (!obtuse_at) {
      for (int c = 0; c < 3; ++c) {
        // Voronoi area at corner c: (|e_b|^2 cot(angle at the corner opposite e_b) + ...) / 8,
        // over the two edges incident to c (opposite corners c+1 and c+2).
        const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        op.mass[idx[c]] += (len2[c1] * cot[c1] + len2[c2] * cot[c2]) / 8.0;
      }
    } else {
      for (int c = 0; c < 3; ++c) op.mass[idx[c]] += (c == obtuse_corner ? 0.5 : 0.25) * area;
    }
  }
  op.stiffness.resize(n, n);
  op.stiffness.setFromTriplets(triplets.begin(), triplets.end());
  for (int v = 0; v < n; ++v)
    if (!(op.mass[v] > 0)) throw InvalidInputException("laplace_operator: a vertex is used by no face");
  return op;
}

namespace {

// (A - sigma I)^-1 for Spectra, by Eigen's SimplicialLDLT (A sparse symmetric).
class SparseLdltShiftSolve {
 public:
  using Scalar = double;
  explicit SparseLdltShiftSolve(const Eigen::SparseMatrix<double>& a) : a_(a) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> identity(a_.rows(), a_.cols());
    identity.setIdentity();
    const Eigen::SparseMatrix<double> shifted = a_ - sigma * identity;
    ldlt_.compute(shifted);
    if (ldlt_.info() != Eigen::Success)
      throw SolverException("laplace_spectrum: LDLT factorization of the shifted Laplacian failed");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> xs(x, a_.rows());
    Eigen::Map<Eigen::VectorXd> ys(y, a_.rows());
    ys = ldlt_.solve(xs);
  }

 private:
  const Eigen::SparseMatrix<double>& a_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

}  // namespace

namespace {

// The k smallest eigenpairs of the PSD sparse matrix a by shift-invert Lanczos (unsorted).
bool lanczos(const Eigen::SparseMatrix<double>& a, int k, const LaplaceSpectrumOptions& options,
             Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  const int n = static_cast<int>(a.rows());
  SparseLdltShiftSolve shift_op(a);
  const int ncv = std::min(n, std::max(options.ncv, 2 * k + 1));
  // A is PSD and singular (constant mode): shift slightly below 0 so A - sigma I is SPD.
  const double sigma = -1e-4 * a.diagonal().mean();
  Spectra::SymEigsShiftSolver<SparseLdltShiftSolve> solver(shift_op, k, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                 Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful) return false;
  values = solver.eigenvalues();
  vectors = solver.eigenvectors();
  return true;
}

// Length of the patch's boundary (edges used by one face).
double rim_length(const TriangleMesh& patch) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * static_cast<std::size_t>(patch.num_faces()));
  for (int f = 0; f < patch.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int i = patch.faces(f, c), j = patch.faces(f, (c + 1) % 3);
      edges.emplace_back(std::min(i, j), std::max(i, j));
    }
  std::sort(edges.begin(), edges.end());
  double length = 0;
  for (std::size_t e = 0; e < edges.size();) {
    std::size_t end = e + 1;
    while (end < edges.size() && edges[end] == edges[e]) ++end;
    if (end - e == 1) length += (patch.vertices.row(edges[e].first) - patch.vertices.row(edges[e].second)).norm();
    e = end;
  }
  return length;
}

}  // namespace

LaplaceSpectrum laplace_spectrum(const TriangleMesh& patch, const LaplaceSpectrumOptions& options) {
  const LaplaceOperator op = laplace_operator(patch);
  const int n = patch.num_vertices();
  const Eigen::VectorXd d = op.mass.cwiseSqrt().cwiseInverse();  // M^-1/2
  // A = M^-1/2 L M^-1/2: L phi = lambda M phi  <=>  A psi = lambda psi, phi = M^-1/2 psi; the
  // psi are orthonormal, so the phi are M-orthonormal.
  Eigen::SparseMatrix<double> a = d.asDiagonal() * op.stiffness * d.asDiagonal();
  a.makeCompressed();

  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  bool done = false;
  if (n >= options.dense_below && options.max_eigenpairs > 0 && options.max_eigenpairs < n - 1) {
    if (!lanczos(a, options.max_eigenpairs, options, values, vectors))
      throw SolverException("laplace_spectrum: shift-invert Lanczos did not converge (n = " + std::to_string(n) +
                            ", k = " + std::to_string(options.max_eigenpairs) + ")");
    done = true;
  } else if (n >= options.dense_below && options.max_eigenpairs <= 0 && options.max_eigenvalue > 0) {
    // Weyl's law with the Neumann boundary term: N(lambda) ~ A lambda / (4 pi) + P sqrt(lambda) / (4 pi).
    const double area = op.mass.sum(), perimeter = rim_length(patch);
    const double weyl = (area * options.max_eigenvalue + perimeter * std::sqrt(options.max_eigenvalue)) / (4 * kPi);
    int k = static_cast<int>(std::ceil(1.25 * weyl)) + 8;
    while (k < n - 1) {
      if (!lanczos(a, k, options, values, vectors))
        throw SolverException("laplace_spectrum: shift-invert Lanczos did not converge (n = " + std::to_string(n) +
                              ", k = " + std::to_string(k) + ")");
      if (values.maxCoeff() > options.max_eigenvalue) {
        done = true;
        break;
      }
      k *= 2;
    }
  }
  if (!done) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(a), Eigen::ComputeEigenvectors);
    if (solver.info() != Eigen::Success) throw SolverException("laplace_spectrum: dense eigensolver failed");
    const int k = options.max_eigenpairs > 0 ? std::min(options.max_eigenpairs, n) : n;
    values = solver.eigenvalues().head(k);
    vectors = solver.eigenvectors().leftCols(k);
  }

  // Ascending order (Lanczos returns its own order), phi = M^-1/2 psi, and a deterministic sign
  // per eigenvector (largest-magnitude entry positive; the WKS and WKM are sign-free, but fixed
  // signs keep the eigenvectors themselves reproducible).
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return values[i] < values[j]; });
  LaplaceSpectrum result;
  result.eigenvalues.resize(values.size());
  result.eigenvectors.resize(n, values.size());
  for (std::size_t j = 0; j < order.size(); ++j) {
    result.eigenvalues[j] = values[order[j]];
    Eigen::Index arg = 0;
    vectors.col(order[j]).cwiseAbs().maxCoeff(&arg);
    const double sign = vectors(arg, order[j]) < 0 ? -1.0 : 1.0;
    result.eigenvectors.col(j) = sign * d.asDiagonal() * vectors.col(order[j]);
  }
  return result;
}

// ---------------------------------------------------------------------------------------------

WaveKernelEnergies wave_kernel_energies(double radius, double mean_edge_length, const WaveKernelOptions& options) {
  if (!(radius > 0) || !(mean_edge_length > 0) || !std::isfinite(radius) || !std::isfinite(mean_edge_length))
    throw InvalidInputException("wave_kernel_energies: radius and mean edge length must be positive");
  if (options.num_energies < 2) throw InvalidInputException("wave_kernel_energies: need at least 2 energies");
  if (!(options.wks_variance > 0) || !(options.max_energy_factor > 0) || !(options.max_energy_radius_factor > 0))
    throw InvalidInputException("wave_kernel_energies: wks_variance and the energy factors must be positive");
  const double lo = 2.0 * std::log(kFirstNeumannZero / radius);
  double hi = std::min(std::log(options.max_energy_factor) - 2.0 * std::log(mean_edge_length),
                       2.0 * std::log(options.max_energy_radius_factor / radius));
  if (!(hi > lo + std::log(2.0))) hi = lo + std::log(2.0);
  WaveKernelEnergies energies;
  energies.log_energy = Eigen::VectorXd::LinSpaced(options.num_energies, lo, hi);
  energies.sigma = options.wks_variance * (hi - lo) / (options.num_energies - 1);
  energies.max_eigenvalue = std::exp(hi + 4 * energies.sigma);
  return energies;
}

namespace {

// K x M band weights C_e w_k(e) over the non-zero eigenvalues (column e sums to 1), and the
// indices of those eigenvalues.
Eigen::MatrixXd normalized_band_weights(const LaplaceSpectrum& spectrum, const WaveKernelEnergies& energies,
                                        std::vector<int>& used) {
  const Eigen::VectorXd& lambda = spectrum.eigenvalues;
  used.clear();
  const double cutoff = lambda.size() > 0 ? 1e-8 * lambda.cwiseAbs().maxCoeff() : 0;
  for (Eigen::Index k = 0; k < lambda.size(); ++k)
    if (lambda[k] > cutoff) used.push_back(static_cast<int>(k));
  const int num_e = static_cast<int>(energies.log_energy.size());
  Eigen::MatrixXd w(used.size(), num_e);
  if (used.empty()) return w;
  const double inv_two_var = 1.0 / (2.0 * energies.sigma * energies.sigma);
  for (int e = 0; e < num_e; ++e) {
    // Subtract the smallest exponent before exponentiating (the ratio C_e w_k is unchanged), so
    // energies far from every eigenvalue do not underflow to 0 / 0.
    double min_exponent = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < used.size(); ++j) {
      const double t = energies.log_energy[e] - std::log(lambda[used[j]]);
      w(j, e) = t * t * inv_two_var;
      min_exponent = std::min(min_exponent, w(j, e));
    }
    double sum = 0;
    for (std::size_t j = 0; j < used.size(); ++j) {
      w(j, e) = std::exp(min_exponent - w(j, e));
      sum += w(j, e);
    }
    w.col(e) /= sum;
  }
  return w;
}

}  // namespace

Eigen::VectorXd wave_kernel_signature(const LaplaceSpectrum& spectrum, int vertex, const WaveKernelEnergies& energies) {
  if (vertex < 0 || vertex >= spectrum.eigenvectors.rows())
    throw InvalidInputException("wave_kernel_signature: vertex out of range");
  std::vector<int> used;
  const Eigen::MatrixXd w = normalized_band_weights(spectrum, energies, used);
  Eigen::VectorXd phi2(used.size());
  for (std::size_t j = 0; j < used.size(); ++j) {
    const double v = spectrum.eigenvectors(vertex, used[j]);
    phi2[j] = v * v;
  }
  if (used.empty()) return Eigen::VectorXd::Zero(energies.log_energy.size());
  return w.transpose() * phi2;
}

Eigen::MatrixXd wave_kernel_map(const LaplaceSpectrum& spectrum, int center, const WaveKernelEnergies& energies) {
  const Eigen::Index n = spectrum.eigenvectors.rows();
  if (center < 0 || center >= n) throw InvalidInputException("wave_kernel_map: center out of range");
  std::vector<int> used;
  const Eigen::MatrixXd w = normalized_band_weights(spectrum, energies, used);
  if (used.empty()) return Eigen::MatrixXd::Zero(n, energies.log_energy.size());
  Eigen::MatrixXd phi(n, used.size());
  for (std::size_t j = 0; j < used.size(); ++j) phi.col(j) = spectrum.eigenvectors.col(used[j]);
  // WKM = Phi diag(phi(center)) W.
  const Eigen::VectorXd phi_c = phi.row(center).transpose();
  return phi * (phi_c.asDiagonal() * w);
}

double wave_kernel_signature_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) throw InvalidInputException("wave_kernel_signature_distance: size mismatch");
  const double scale = a.norm() + b.norm();
  return scale > 0 ? (a - b).norm() / scale : 0.0;
}

}  // namespace rsym

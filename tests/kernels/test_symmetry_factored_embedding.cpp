// Symmetry-factored embedding (paper, Section 4.2, Eq. 14; Lipman et al. 2010): symmetric
// points collapse in the embedding, the plain diffusion follows geodesic distance, the arm
// tips of the arms body form one class (paper, Fig. 5), determinism, and scale.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <unordered_map>

#include <Eigen/Geometry>
#include <tbb/global_control.h>

#include "kernels/angles.h"
#include "kernels/errors.h"
#include "kernels/geodesic_table.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"
#include "kernels/symmetry_factored_embedding.h"

using namespace rsym;

namespace {

const double kR = std::sqrt(100.0 / kPi);
const double kRt = 0.2 * kR;  // 2 r with r = 0.1 R

// Scale factor that brings a validated mesh to area 100.
double area_100_scale(const TriangleMesh& m) { return std::sqrt(100.0 / HalfedgeMesh(m).total_area()); }

// Every vertex a sample.
struct Prepared {
  std::unique_ptr<HalfedgeMesh> mesh;
  std::vector<int> samples;
  GeodesicTable rows;
  double scale = 1;
  std::vector<int> original_vertex;
};

std::unique_ptr<Prepared> prepare(const TriangleMesh& input) {
  auto p = std::make_unique<Prepared>();
  MeshValidationResult valid = validate_and_orient(input);
  p->scale = area_100_scale(valid.mesh);
  valid.mesh.vertices *= p->scale;
  p->original_vertex = valid.original_vertex;
  p->mesh = std::make_unique<HalfedgeMesh>(valid.mesh);
  p->samples.resize(p->mesh->num_vertices());
  std::iota(p->samples.begin(), p->samples.end(), 0);
  p->rows = compute_geodesic_table(*p->mesh, p->samples, {kRt});
  return p;
}

// Nearest vertex to a query point, by a uniform bucket grid.
class NearestVertex {
 public:
  NearestVertex(const HalfedgeMesh& mesh, double cell) : mesh_(mesh), cell_(cell) {
    for (int v = 0; v < mesh.num_vertices(); ++v) grid_[key(cell_of(mesh.position(v)))].push_back(v);
  }
  int operator()(const Eigen::Vector3d& q) const {
    const Eigen::Vector3i c = cell_of(q);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring < 64; ++ring) {
      for (int dx = -ring; dx <= ring; ++dx)
        for (int dy = -ring; dy <= ring; ++dy)
          for (int dz = -ring; dz <= ring; ++dz) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
            auto it = grid_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
            if (it == grid_.end()) continue;
            for (int v : it->second) {
              const double d = (mesh_.position(v) - q).norm();
              if (d < best_d || (d == best_d && v < best)) best_d = d, best = v;
            }
          }
      // Everything within ring * cell has been seen.
      if (best >= 0 && best_d <= ring * cell_) break;
    }
    return best;
  }

 private:
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return Eigen::Vector3i(int(std::floor(p.x() / cell_)), int(std::floor(p.y() / cell_)),
                           int(std::floor(p.z() / cell_)));
  }
  static long long key(const Eigen::Vector3i& c) {
    return ((long long)(c.x() + 100000) * 200003LL + (c.y() + 100000)) * 200003LL + (c.z() + 100000);
  }
  const HalfedgeMesh& mesh_;
  double cell_;
  std::unordered_map<long long, std::vector<int>> grid_;
};

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<int> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    for (std::size_t q = i; q <= j; ++q) r[order[q]] = 0.5 * (i + j);
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n;
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

SymmetryFactoredEmbeddingOptions default_options() {
  SymmetryFactoredEmbeddingOptions o;
  o.diameter = 2 * kR;
  return o;
}

const Prepared& ellipsoid_shape() {
  static std::unique_ptr<Prepared> p = prepare(ellipsoid(1.2, 0.9, 0.6, 3000));
  return *p;
}

// Mirror across x = 0: the image of vertex v is the vertex nearest to (-x, y, z).
// jitter > 0 displaces the mirrored point by a deterministic offset of that length (mesh
// units) first, emulating the error of detected (eps, r)-symmetries.
std::vector<SymmetricPair> mirror_pairs(const Prepared& p, double jitter = 0) {
  NearestVertex nearest(*p.mesh, 0.3);
  std::vector<SymmetricPair> pairs;
  for (int v = 0; v < p.mesh->num_vertices(); ++v) {
    Eigen::Vector3d q = p.mesh->position(v);
    q.x() = -q.x();
    q += jitter * Eigen::Vector3d(std::cos(2.4 * v), std::sin(2.4 * v), std::cos(1.3 * v)).normalized();
    const int w = nearest(q);
    pairs.push_back({v, w});
    pairs.push_back({w, v});
  }
  return pairs;
}

// Peak and current resident memory in MB (Linux /proc; 0 elsewhere).
double proc_status_mb(const char* field) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  double kb = 0;
  const std::size_t len = std::strlen(field);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, field, len) == 0) kb = std::atof(line + len + 1);
  std::fclose(f);
  return kb / 1024;
}

double elapsed(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST_CASE("SFE: mirror images collapse, other points at the same geodesic distance do not",
          "[sfe]") {
  const Prepared& p = ellipsoid_shape();
  // Exact mirror pairs, and pairs with an error of ~1.5 edge lengths (the eps of detection).
  const double jitter = GENERATE(0.0, 0.25);
  const std::vector<SymmetricPair> pairs = mirror_pairs(p, jitter);
  const auto start = std::chrono::steady_clock::now();
  const SymmetryFactoredEmbedding e = compute_symmetry_factored_embedding(p.rows, pairs, default_options());
  std::printf("ellipsoid, mirror pairs with jitter %.2f, %d samples: nnz %zu (%.0f per row), ncv %d, %d restarts, %.2f s, "
              "lambda %.5f .. %.5f\n",
              jitter, p.mesh->num_vertices(), e.nonzeros, double(e.nonzeros) / p.mesh->num_vertices(),
              e.krylov_dimension, e.iterations, elapsed(start), e.eigenvalues[0],
              e.eigenvalues[e.eigenvalues.size() - 1]);
  REQUIRE(e.coordinates.rows() == p.mesh->num_vertices());
  REQUIRE(e.coordinates.cols() == 10);
  CHECK(e.num_components == 1);
  CHECK(e.eigenvalues[0] == Approx(1.0).epsilon(1e-8));
  for (int k = 1; k < e.eigenvalues.size(); ++k) CHECK(e.eigenvalues[k] <= e.eigenvalues[k - 1]);

  NearestVertex nearest(*p.mesh, 0.3);
  LocalGeodesicSolver solver(*p.mesh);
  double max_x = 0;
  for (int v = 0; v < p.mesh->num_vertices(); ++v) max_x = std::max(max_x, p.mesh->position(v).x());
  int tested = 0;
  double worst_ratio = std::numeric_limits<double>::infinity(), max_mirror = 0;
  double min_other = std::numeric_limits<double>::infinity();
  for (int v = 0; v < p.mesh->num_vertices(); v += 37) {
    const Eigen::Vector3d x = p.mesh->position(v);
    if (x.x() < 0.3 * max_x) continue;
    Eigen::Vector3d q = x;
    q.x() = -q.x();
    const int m = nearest(q);
    solver.solve(v, std::numeric_limits<double>::infinity());
    const double g = solver.distance(m);
    const Eigen::VectorXd sfd = sfe_distance_from(e, v);
    double nearest_other = std::numeric_limits<double>::infinity();
    int candidates = 0;
    for (int y = 0; y < p.mesh->num_vertices(); ++y) {
      if (std::abs(solver.distance(y) - g) > 0.03 * g) continue;
      if ((p.mesh->position(y) - p.mesh->position(m)).norm() < 0.5 * (x - p.mesh->position(m)).norm())
        continue;
      ++candidates;
      nearest_other = std::min(nearest_other, sfd[y]);
    }
    if (candidates == 0) continue;
    ++tested;
    worst_ratio = std::min(worst_ratio, sfd[m] > 0 ? nearest_other / sfd[m]
                                                   : std::numeric_limits<double>::infinity());
    max_mirror = std::max(max_mirror, sfd[m]);
    min_other = std::min(min_other, nearest_other);
  }
  std::printf("  %d sources: SFD(x, mirror) max %.3g; SFD(x, other at the same geodesic "
              "distance) min %.3g; worst per-source ratio %.3g\n",
              tested, max_mirror, min_other, worst_ratio);
  REQUIRE(tested >= 10);
  CHECK(worst_ratio >= 5);
}

TEST_CASE("SFE: without pairs the embedding distance follows geodesic distance", "[sfe]") {
  const Prepared& p = ellipsoid_shape();
  const SymmetryFactoredEmbedding e = compute_symmetry_factored_embedding(p.rows, {}, default_options());
  CHECK(e.num_components == 1);
  std::vector<double> per_source;
  std::vector<double> all_g, all_s;
  for (int v = 0; v < p.mesh->num_vertices(); v += 29) {
    const GeodesicTable::Row& row = p.rows.row(v);
    const Eigen::VectorXd sfd = sfe_distance_from(e, v);
    std::vector<double> g, s;
    for (std::size_t q = 0; q < row.neighbor.size(); ++q) {
      g.push_back(row.distance[q]);
      s.push_back(sfd[row.neighbor[q]]);
    }
    all_g.insert(all_g.end(), g.begin(), g.end());
    all_s.insert(all_s.end(), s.begin(), s.end());
    per_source.push_back(spearman(g, s));
  }
  std::sort(per_source.begin(), per_source.end());
  const double median = per_source[per_source.size() / 2];
  const double pooled = spearman(all_g, all_s);
  std::printf("no pairs: Spearman(geodesic, SFD) within R_t: per source min %.3f median %.3f, "
              "pooled %.3f (%zu sources)\n", per_source.front(), median, pooled, per_source.size());
  CHECK(median > 0.8);
  CHECK(pooled > 0.8);
}

TEST_CASE("SFE: the five arm tips of the arms body form one class (paper, Fig. 5)", "[sfe]") {
  const ArmsBody arms = arms_body(5, 1, 4000, {});
  const auto p = prepare(arms.mesh);
  std::vector<int> new_vertex(arms.mesh.num_vertices(), -1);
  for (int v = 0; v < static_cast<int>(p->original_vertex.size()); ++v) new_vertex[p->original_vertex[v]] = v;
  std::vector<int> tip;
  std::vector<Eigen::Vector3d> tip_point;
  for (std::size_t i = 0; i < arms.tip_vertices.size(); ++i) {
    tip.push_back(new_vertex[arms.tip_vertices[i]]);
    tip_point.push_back(p->scale * arms.tip_points[i]);
  }
  REQUIRE(tip.size() == 5);
  // Axis: through the centroid of the tips, normal to their plane, oriented so that the
  // rotation by +2 pi / 5 takes tip i to tip i + 1.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& t : tip_point) centre += t / 5.0;
  const Eigen::Vector3d axis = (tip_point[0] - centre).cross(tip_point[1] - centre).normalized();
  auto rotate = [&](const Eigen::Vector3d& x, int steps) {
    const Eigen::AngleAxisd rot(2 * kPi * steps / 5.0, axis);
    return Eigen::Vector3d(centre + rot * (x - centre));
  };
  for (int i = 0; i < 5; ++i)
    REQUIRE((rotate(tip_point[i], 1) - tip_point[(i + 1) % 5]).norm() < 1e-6 * p->scale * 4);

  // Pairs: the points within r of each tip, mapped to every other arm by the rotation.
  const double r = 0.1 * kR;
  NearestVertex nearest(*p->mesh, 0.3);
  std::vector<SymmetricPair> pairs;
  for (int i = 0; i < 5; ++i) {
    std::vector<int> region{tip[i]};
    const GeodesicTable::Row& row = p->rows.row(tip[i]);
    for (std::size_t q = 0; q < row.neighbor.size(); ++q)
      if (row.distance[q] <= r) region.push_back(row.neighbor[q]);
    for (int v : region)
      for (int j = 0; j < 5; ++j)
        if (j != i) pairs.push_back(SymmetricPair{v, nearest(rotate(p->mesh->position(v), (j - i + 5) % 5))});
  }
  const auto start = std::chrono::steady_clock::now();
  const SymmetryFactoredEmbedding e = compute_symmetry_factored_embedding(p->rows, pairs, default_options());
  std::printf("arms body %d samples, %zu pairs: nnz %zu, %.2f s\n", p->mesh->num_vertices(),
              pairs.size(), e.nonzeros, elapsed(start));

  double tip_tip = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (i != j) tip_tip = std::max(tip_tip, sfe_distance(e, tip[i], tip[j]));
  // Body: every sample at least 2 r (geodesically, bounded below by Euclidean) from all tips.
  double tip_body = std::numeric_limits<double>::infinity();
  int body = 0;
  for (int v = 0; v < p->mesh->num_vertices(); ++v) {
    bool far = true;
    for (const auto& t : tip_point) far = far && (p->mesh->position(v) - t).norm() > 2 * r;
    if (!far) continue;
    ++body;
    for (int i = 0; i < 5; ++i) tip_body = std::min(tip_body, sfe_distance(e, tip[i], v));
  }
  std::printf("  max tip-tip SFD %.4g, min tip-to-body SFD %.4g (ratio %.1f, %d body samples)\n",
              tip_tip, tip_body, tip_body / tip_tip, body);
  REQUIRE(body > 1000);
  CHECK(tip_tip * 5 < tip_body);

  // Without the pairs the tips are far apart (the class comes from the symmetries).
  const SymmetryFactoredEmbedding plain = compute_symmetry_factored_embedding(p->rows, {}, default_options());
  double plain_tip_tip = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) plain_tip_tip = std::min(plain_tip_tip, sfe_distance(plain, tip[i], tip[j]));
  std::printf("  without pairs: min tip-tip SFD %.4g\n", plain_tip_tip);
  CHECK(plain_tip_tip > 5 * tip_tip);
}

TEST_CASE("SFE: deterministic across thread counts and runs", "[sfe]") {
  const Prepared& p = ellipsoid_shape();
  const std::vector<SymmetricPair> pairs = mirror_pairs(p);
  SymmetryFactoredEmbedding one, two, again;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_symmetry_factored_embedding(p.rows, pairs, default_options());
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = compute_symmetry_factored_embedding(p.rows, pairs, default_options());
    again = compute_symmetry_factored_embedding(p.rows, pairs, default_options());
  }
  CHECK(one.nonzeros == two.nonzeros);
  CHECK(one.coordinates == two.coordinates);
  CHECK(one.eigenvalues == two.eigenvalues);
  CHECK(two.coordinates == again.coordinates);
}

TEST_CASE("SFE: several components, isolated samples, bad input", "[sfe]") {
  // Two separate ellipsoids (one mesh with two components): eigenvalue 1 twice, the
  // components far apart in the embedding, each one's interior distances unaffected.
  const TriangleMesh a = ellipsoid(1.2, 0.9, 0.6, 1500);
  TriangleMesh both;
  both.vertices.resize(2 * a.num_vertices(), 3);
  both.faces.resize(2 * a.num_faces(), 3);
  both.vertices.topRows(a.num_vertices()) = a.vertices;
  both.vertices.bottomRows(a.num_vertices()) = a.vertices;
  both.vertices.bottomRows(a.num_vertices()).col(0).array() += 5.0;
  both.faces.topRows(a.num_faces()) = a.faces;
  both.faces.bottomRows(a.num_faces()) = a.faces.array() + a.num_vertices();
  const auto p = prepare(both);
  const int n = p->mesh->num_vertices();
  const SymmetryFactoredEmbedding e = compute_symmetry_factored_embedding(p->rows, {}, default_options());
  CHECK(e.num_components == 2);
  CHECK(e.eigenvalues[0] == Approx(1.0).epsilon(1e-8));
  CHECK(e.eigenvalues[1] == Approx(1.0).epsilon(1e-8));
  CHECK(e.eigenvalues[2] < 1 - 1e-6);
  // The eigenvalue-1 coordinates are the component indicators sqrt(vol / vol_c): copies of
  // a sample in the two halves are at SFD >= 2; inside each half the distances agree with
  // the other half's (the components are solved separately, never mixed).
  const int half = n / 2;
  REQUIRE(half == a.num_vertices());
  double min_across = std::numeric_limits<double>::infinity(), worst = 0, max_within = 0;
  for (int v = 0; v < half; v += 17) {
    min_across = std::min(min_across, sfe_distance(e, v, v + half));
    for (int w = 0; w < half; w += 101) {
      const double da = sfe_distance(e, v, w), db = sfe_distance(e, v + half, w + half);
      worst = std::max(worst, std::abs(da - db));
      max_within = std::max(max_within, da);
    }
  }
  std::printf("two components: min SFD between copies %.6f, max within %.4g, max |within A - "
              "within B| %.3g\n", min_across, max_within, worst);
  CHECK(min_across >= 2 - 1e-6);
  CHECK(worst < 1e-3 * max_within);

  // An isolated sample (no neighbours, no pairs) is a component of its own; nothing breaks.
  std::vector<GeodesicRow> rows;
  for (int i = 0; i < p->rows.num_rows(); ++i) rows.push_back(p->rows.copy_row(i));
  const int lone = 7;
  for (GeodesicRow& row : rows) {
    auto it = std::lower_bound(row.neighbor.begin(), row.neighbor.end(), lone);
    if (it != row.neighbor.end() && *it == lone) {
      const auto q = it - row.neighbor.begin();
      row.neighbor.erase(row.neighbor.begin() + q);
      row.distance.erase(row.distance.begin() + q);
      row.angle.erase(row.angle.begin() + q);
    }
  }
  rows[lone] = GeodesicRow();
  const GeodesicTable lone_table = GeodesicTable::from_rows(rows, p->rows.max_distance());
  const SymmetryFactoredEmbedding iso = compute_symmetry_factored_embedding(lone_table, {}, default_options());
  CHECK(iso.num_components == 3);
  CHECK(iso.coordinates.allFinite());
  CHECK(iso.eigenvalues[2] == Approx(1.0).epsilon(1e-8));  // the lone sample (smallest comes last)
  CHECK(iso.coordinates(lone, 2) > 0);
  CHECK(iso.coordinates.col(2).cwiseAbs().sum() == Approx(iso.coordinates(lone, 2)));
  // Paired to its old neighbour, the lone sample rejoins the big component.
  const SymmetryFactoredEmbedding rejoined =
      compute_symmetry_factored_embedding(lone_table, {{lone, lone + 1}, {lone + 1, lone}}, default_options());
  CHECK(rejoined.num_components == 2);
  CHECK(sfe_distance(rejoined, lone, lone + 1) < 0.1 * sfe_distance(iso, lone, lone + 1));

  // Tiny inputs take the dense path.
  std::vector<GeodesicRow> small(rows.begin(), rows.begin() + 5);
  for (GeodesicRow& row : small) {
    GeodesicRow kept;
    for (std::size_t q = 0; q < row.neighbor.size(); ++q)
      if (row.neighbor[q] < 5) {
        kept.neighbor.push_back(row.neighbor[q]);
        kept.distance.push_back(row.distance[q]);
        kept.angle.push_back(row.angle[q]);
      }
    row = kept;
  }
  const SymmetryFactoredEmbedding tiny = compute_symmetry_factored_embedding(
      GeodesicTable::from_rows(small, p->rows.max_distance()), {{0, 4}, {4, 0}}, default_options());
  CHECK(tiny.coordinates.rows() == 5);
  CHECK(tiny.coordinates.cols() == 5);
  CHECK(tiny.coordinates.allFinite());

  SymmetryFactoredEmbeddingOptions bad = default_options();
  bad.diameter = 0;
  CHECK_THROWS_AS(compute_symmetry_factored_embedding(lone_table, {}, bad), InvalidInputException);
  CHECK_THROWS_AS(compute_symmetry_factored_embedding(lone_table, {{0, n}}, default_options()),
                  InvalidInputException);
}

// The time is printed, not checked (speed is measured in bench/, and a sanitizer build runs this
// several times slower); what is checked is that C~ stays sparse, far from S x S.
TEST_CASE("SFE: 20k samples run with a sparse kernel matrix", "[sfe][scale]") {
  const auto start = std::chrono::steady_clock::now();
  const auto p = prepare(bumpy_sphere(1.0, 12, 0.15, 1, 20000));
  const int n = p->mesh->num_vertices();
  const double prep = elapsed(start);
  const std::vector<SymmetricPair> pairs = mirror_pairs(*p);  // not a symmetry: just load
  const double rss_before = proc_status_mb("VmRSS"), peak_before = proc_status_mb("VmHWM");
  const auto t0 = std::chrono::steady_clock::now();
  const SymmetryFactoredEmbedding e = compute_symmetry_factored_embedding(p->rows, pairs, default_options());
  const double t = elapsed(t0);
  const double peak_after = proc_status_mb("VmHWM");
  std::printf("memory: resident before %.0f MB, peak before %.0f MB, peak after %.0f MB -> the "
              "SFE added <= %.0f MB (%.1f KB per sample)\n", rss_before, peak_before, peak_after,
              peak_after - rss_before, 1024 * (peak_after - rss_before) / n);
  std::printf("bumpy sphere %d samples, %zu pairs: geodesic rows %.2f s; SFE nnz %zu (%.0f per row, "
              "%.1f MB of matrix at 8 B/nnz), ncv %d, %d restarts, %.2f s (assembly %.2f s, eigensolve "
              "%.2f s)\n",
              n, pairs.size(), prep, e.nonzeros, double(e.nonzeros) / n, 8e-6 * e.nonzeros,
              e.krylov_dimension, e.iterations, t, e.assembly_seconds, e.solve_seconds);
  CHECK(n >= 18000);
  CHECK(e.coordinates.allFinite());
  CHECK(double(e.nonzeros) / n < 2000);
}

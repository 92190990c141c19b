// Intrinsic slippage analysis (paper, Section 3): eigenvalues agree with a dense solver, the
// normalized spectrum classifies known shapes at a strict tolerance (meshes scaled to area
// 100, R = sqrt(100 / pi), r = f R, geodesic rows to 2 r, counted only on samples whose disk
// does not touch the boundary), and results do not depend on the thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <tbb/global_control.h>

#include "kernels/angles.h"
#include "kernels/errors.h"
#include "kernels/geodesic_table.h"
#include "kernels/mesh_validation.h"
#include "kernels/poisson_sampling.h"
#include "kernels/shape_generators.h"
#include "kernels/slippage_analysis.h"

using namespace rsym;

namespace {

const double kR = std::sqrt(100.0 / kPi);

struct Prepared {
  std::unique_ptr<HalfedgeMesh> mesh;
  std::vector<int> sample_vertex;  // every vertex, or Poisson samples with s = 0.1 r
  GeodesicTable rows;   // to R_t = 2 r
  double r = 0;
};

TriangleMesh scaled_to_area_100(const TriangleMesh& input) {
  TriangleMesh m = validate_and_orient(input).mesh;
  const HalfedgeMesh probe(m);
  m.vertices *= std::sqrt(100.0 / probe.total_area());
  return m;
}

TriangleMesh make_shape(const std::string& name, int vertices) {
  if (name == "sphere") return icosphere(1.0, vertices);
  if (name == "plane") return plane_patch(2.0, 1.0, vertices);
  if (name == "cylinder") return cylinder(0.5, 2.0, vertices);
  if (name == "wavy") return wavy_sheet(2.0, 1.0, 0.1, 1.0, vertices);
  if (name == "wavy-flat") return wavy_sheet_flat_domain(2.0, 1.0, 0.1, 1.0, vertices);
  if (name == "torus") return torus(1.0, 0.35, vertices);
  if (name == "ellipsoid-revolution") return ellipsoid(1.0, 1.0, 0.6, vertices);
  if (name == "ellipsoid-triaxial") return ellipsoid(1.2, 0.9, 0.6, vertices);
  // The built-in bumpy sphere: 120 bumps finer than r (kernels/builtin_shapes.cpp).
  if (name == "bumpy-sphere") return bumpy_sphere(1.0, 120, 0.05, 1, vertices, 0.12);
  if (name == "cube") return cube(1.0, vertices);
  FAIL("unknown shape " << name);
  return {};
}

// Meshes are cached: several test cases use the same shape and radius. poisson: samples with
// spacing s = 0.1 r (Section 5.1) instead of every vertex.
const Prepared& prepared(const std::string& name, int vertices, double f, bool poisson = false) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  const std::string key = name + "/" + std::to_string(vertices) + "/" + std::to_string(f) +
                          (poisson ? "/poisson" : "");
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto p = std::make_unique<Prepared>();
  p->mesh = std::make_unique<HalfedgeMesh>(scaled_to_area_100(make_shape(name, vertices)));
  p->r = f * kR;
  if (poisson) {
    p->sample_vertex = poisson_disk_sample_vertices(*p->mesh, {0.1 * p->r, 1}).sample_vertex;
  } else {
    p->sample_vertex.resize(p->mesh->num_vertices());
    for (int v = 0; v < p->mesh->num_vertices(); ++v) p->sample_vertex[v] = v;
  }
  p->rows = compute_geodesic_table(*p->mesh, p->sample_vertex, {2 * p->r});
  return *cache.emplace(key, std::move(p)).first->second;
}

// About `count` samples spread over the mesh whose disk does not touch the boundary.
std::vector<int> interior_subset(const Prepared& p, int count) {
  std::vector<int> interior;
  for (int i = 0; i < static_cast<int>(p.rows.num_rows()); ++i)
    if (p.rows[i].boundary_distance > p.r) interior.push_back(i);
  std::vector<int> subset;
  const double step = std::max(1.0, static_cast<double>(interior.size()) / count);
  for (double x = 0; x < interior.size(); x += step) subset.push_back(interior[static_cast<int>(x)]);
  return subset;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

// A strict tolerance, a decade above the true-isometry floor of these fine generated meshes at
// every r: what "exactly slippable" means here (the product's default is the stretch rule of
// slippage_threshold_for_stretch, tested on the cube and the benchmark meshes).
double strict_threshold(double f) { return 2e-5 * (f / 0.3) * (f / 0.3); }

struct Classified {
  SlippageResult result;
  std::vector<std::uint8_t> t;
  double fraction[4] = {0, 0, 0, 0};
};

Classified classify(const Prepared& p, double f, const std::vector<int>& subset, double threshold = -1,
                    const SlippageOptions& base = SlippageOptions()) {
  SlippageOptions options = base;
  options.radius = p.r;
  Classified c;
  c.result = compute_slippage_spectra(p.rows, options, subset);
  c.t = classify_slippability(c.result.eigenvalues, threshold >= 0 ? threshold : strict_threshold(f));
  for (std::uint8_t t : c.t) c.fraction[t] += 1.0 / c.t.size();
  return c;
}

void print_summary(const std::string& name, double f, const Classified& c) {
  const Eigen::MatrixXd& e = c.result.eigenvalues;
  std::vector<double> m[4], n(c.result.disk_size.begin(), c.result.disk_size.end());
  for (int j = 0; j < 4; ++j)
    for (int s = 0; s < e.rows(); ++s) m[j].push_back(e(s, j));
  std::printf("%-22s r=%.1fR S=%zu n=%.0f mu1..4 %.1e %.1e %.1e %.2f | t0..3 %.0f %.0f %.0f %.0f %%\n",
              name.c_str(), f, c.t.size(), percentile(n, 0.5), percentile(m[0], 0.5),
              percentile(m[1], 0.5), percentile(m[2], 0.5), percentile(m[3], 0.5),
              100 * c.fraction[0], 100 * c.fraction[1], 100 * c.fraction[2], 100 * c.fraction[3]);
}

// Meshes giving ~80-250 samples per disk. Flat and developable shapes have exact geodesics
// on any mesh; on curved ones the true-isometry floor grows like (edge length)^2 (measured:
// sphere mu_3 at 0.3 R 1.3e-5 on 3k vertices, 2.2e-6 on 20k, 7.7e-7 on 60k), so the curved
// meshes must keep it a few times below T(r).
const Prepared& test_mesh(const std::string& name, double f) {
  const bool curved = name != "plane" && name != "cylinder" && name != "wavy";
  if (f < 0.15) return prepared(name, 8000, f);
  if (f < 0.25) return prepared(name, curved ? 5000 : 4000, f);
  return curved ? prepared(name, 6000, f, true) : prepared(name, 2500, f);
}

}  // namespace

TEST_CASE("slippage eigenvalues agree with a dense SelfAdjointEigenSolver", "[slippage]") {
  for (double f : {0.1, 0.3}) {
    const Prepared& p = prepared("torus", 2500, f);
    SlippageOptions options;
    options.radius = p.r;
    SlippageSolver solver(options);
    std::vector<double> mu(options.num_eigenvalues);
    int lanczos = 0, dense = 0;
    for (int s = 0; s < static_cast<int>(p.rows.num_rows()); s += 250) {
      REQUIRE(solver.solve(p.rows, s, mu.data()));
      (solver.last_method() == 1 ? lanczos : dense) += 1;
      const Eigen::MatrixXd A = solver.assembled_matrix();
      REQUIRE(A.rows() == 2 * static_cast<int>(solver.disk().size()));
      const Eigen::VectorXd ref = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
      const double largest = ref.maxCoeff();
      // The normalization: mean eigenvalue trace / 2n.
      CHECK(solver.mean_eigenvalue() == Approx(A.trace() / A.rows()).epsilon(1e-12));
      for (int j = 0; j < options.num_eigenvalues; ++j)
        CHECK(std::abs(mu[j] * solver.mean_eigenvalue() - ref[j]) <= 1e-6 * largest);
    }
    // r = 0.1 R on 2500 vertices: small disks, dense path; r = 0.3 R: 2n ~ 450, Lanczos.
    if (f < 0.2) CHECK(dense > 0);
    else CHECK(lanczos > 0);
  }
}

TEST_CASE("the exact isometries of a flat disk are the null space of A", "[slippage]") {
  const Prepared& p = prepared("plane", 2500, 0.2);
  const std::vector<int> subset = interior_subset(p, 20);
  REQUIRE(subset.size() >= 10);
  SlippageOptions options;
  options.radius = p.r;
  const SlippageResult res = compute_slippage_spectra(p.rows, options, subset);
  for (int s = 0; s < res.eigenvalues.rows(); ++s) {
    CHECK(res.eigenvalues(s, 2) < 1e-10);
    CHECK(res.eigenvalues(s, 3) > 0.1);
    CHECK(res.skipped_pairs[s] == 0);
  }
}

TEST_CASE("sphere, plane, cylinder and wavy sheet are 3-slippable at every radius", "[slippage]") {
  for (const char* name : {"sphere", "plane", "cylinder", "wavy"}) {
    for (double f : {0.1, 0.2, 0.3}) {
      const Prepared& p = test_mesh(name, f);
      const std::vector<int> subset = interior_subset(p, 220);
      REQUIRE(subset.size() >= 200);
      const Classified c = classify(p, f, subset);
      print_summary(name, f, c);
      std::vector<double> gap, mu4;
      for (int s = 0; s < c.result.eigenvalues.rows(); ++s) {
        gap.push_back(c.result.eigenvalues(s, 3) / c.result.eigenvalues(s, 2));
        mu4.push_back(c.result.eigenvalues(s, 3));
      }
      std::printf("    gap mu4/mu3: 5th percentile %.2e, median %.2e\n", percentile(gap, 0.05),
                  percentile(gap, 0.5));
      INFO(name << " at r = " << f << " R");
      CHECK(c.fraction[3] >= 0.95);
      CHECK(percentile(gap, 0.05) >= 1000);
      // Normalization: the first stretching mode is O(1) whatever n (80..200 here).
      CHECK(percentile(mu4, 0.5) > 0.3);
      CHECK(percentile(mu4, 0.5) < 0.7);
    }
  }
}

namespace {
// At r = 0.3 R, at least 90 % of the interior samples of `p` are `expected`-slippable.
void require_class_at_03R(const Prepared& p, const char* name, int expected) {
  const Classified c = classify(p, 0.3, interior_subset(p, 250));
  print_summary(name, 0.3, c);
  REQUIRE(c.t.size() >= 200);
  CHECK(c.fraction[expected] >= 0.90);
}
}  // namespace

TEST_CASE("a torus of revolution is 1-slippable at r = 0.3 R", "[slippage]") {
  require_class_at_03R(prepared("torus", 8000, 0.3, true), "torus", 1);
}

TEST_CASE("a bumpy sphere (bumps finer than r) is 0-slippable at r = 0.3 R", "[slippage]") {
  require_class_at_03R(prepared("bumpy-sphere", 8000, 0.3, true), "bumpy-sphere", 0);
}

// The cube (Fig. 1) at the default stretch rule, every vertex a sample as in the product for a
// mesh coarser than s. Intrinsically a corner is a cone point: rotation about it is an exact
// isometry of any disk around it, so an intrinsic analysis finds one slippage direction there,
// never three; the faces (flat, edges included) are 3-slippable.
TEST_CASE("cube: faces 3-slippable, disks at a corner at most 1-slippable (stretch rule)", "[slippage]") {
  const double f = 0.1;
  const Prepared& p = prepared("cube", 8000, f);
  const HalfedgeMesh& mesh = *p.mesh;
  double h = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) h = std::max(h, mesh.position(v).cwiseAbs().maxCoeff());
  std::vector<double> corner_distance(mesh.num_vertices(), 1e300);
  LocalGeodesicSolver solver(mesh);
  int corners = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.position(v).cwiseAbs().minCoeff() < h * (1 - 1e-9)) continue;
    ++corners;
    solver.solve(v, 3 * p.r);
    for (int u : solver.reached()) corner_distance[u] = std::min(corner_distance[u], solver.distance(u));
  }
  REQUIRE(corners == 8);
  std::vector<int> faces, at_corner;
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    if (corner_distance[i] > 2 * p.r) faces.push_back(i);
    else if (corner_distance[i] <= 0.5 * p.r) at_corner.push_back(i);
  }
  std::vector<int> face_subset;
  for (std::size_t j = 0; j < faces.size(); j += std::max<std::size_t>(1, faces.size() / 220))
    face_subset.push_back(faces[j]);
  const double epsilon = 2 * effective_sample_spacing(p.rows);
  const double threshold = slippage_threshold_for_stretch(epsilon, p.r, 12.0);
  const Classified cf = classify(p, f, face_subset, threshold);
  const Classified cc = classify(p, f, at_corner, threshold);
  print_summary("cube faces", f, cf);
  print_summary("cube corner disks", f, cc);
  REQUIRE(face_subset.size() >= 200);
  CHECK(cf.fraction[3] >= 0.9);
  REQUIRE(at_corner.size() >= 40);
  CHECK(cc.fraction[0] + cc.fraction[1] >= 0.9);
  std::vector<double> mu2;
  for (int s = 0; s < cc.result.eigenvalues.rows(); ++s) mu2.push_back(cc.result.eigenvalues(s, 1));
  CHECK(percentile(mu2, 0.1) > 3 * threshold);
}

// Pairs across a cut locus mix two geodesics and stretch under every motion: leaving them out
// recovers the rotation about a cube corner (an exact isometry) as a much smaller mu1.
TEST_CASE("leaving out cut-locus pairs recovers the rotation about a cone point", "[slippage]") {
  const Prepared& p = prepared("cube", 8000, 0.1);
  const HalfedgeMesh& mesh = *p.mesh;
  double h = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) h = std::max(h, mesh.position(v).cwiseAbs().maxCoeff());
  std::vector<int> corner_samples;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.position(v).cwiseAbs().minCoeff() >= h * (1 - 1e-9)) corner_samples.push_back(v);
  REQUIRE(corner_samples.size() == 8);
  SlippageOptions all_pairs;
  all_pairs.cut_locus_factor = 0;
  const Classified with = classify(p, 0.1, corner_samples);
  const Classified without = classify(p, 0.1, corner_samples, -1, all_pairs);
  for (int s = 0; s < 8; ++s) {
    INFO("corner " << s << ": mu1 " << with.result.eigenvalues(s, 0) << " without the filter "
                   << without.result.eigenvalues(s, 0));
    CHECK(with.result.eigenvalues(s, 0) < 0.5 * without.result.eigenvalues(s, 0));
    CHECK(with.result.eigenvalues(s, 3) > 0.1);  // the stretching modes keep their scale
  }
}

TEST_CASE("the wavy sheet and its flat domain get the same class per sample", "[slippage]") {
  const double f = 0.2;
  const Prepared& wavy = prepared("wavy", 4000, f);
  const Prepared& flat = prepared("wavy-flat", 4000, f);
  REQUIRE(wavy.rows.num_rows() == flat.rows.num_rows());
  std::vector<int> subset;
  for (int i : interior_subset(wavy, 300))
    if (flat.rows[i].boundary_distance > flat.r) subset.push_back(i);
  REQUIRE(subset.size() >= 200);
  const Classified a = classify(wavy, f, subset);
  const Classified b = classify(flat, f, subset);
  CHECK(a.t == b.t);
}

TEST_CASE("slippage spectra are bitwise identical for 1 and 2 threads", "[slippage]") {
  const Prepared& p = prepared("torus", 8000, 0.3, true);
  std::vector<int> subset;
  for (int i = 0; i < static_cast<int>(p.rows.num_rows()); i += 10) subset.push_back(i);
  SlippageOptions options;
  options.radius = p.r;
  SlippageResult one, two;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_slippage_spectra(p.rows, options, subset);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    two = compute_slippage_spectra(p.rows, options, subset);
  }
  REQUIRE(one.eigenvalues.size() == two.eigenvalues.size());
  CHECK(std::memcmp(one.eigenvalues.data(), two.eigenvalues.data(),
                    sizeof(double) * one.eigenvalues.size()) == 0);
  CHECK(one.disk_size == two.disk_size);
  CHECK(one.skipped_pairs == two.skipped_pairs);
  // Row j of a subset's result is the disk of sample subset[j], as the whole table's pass
  // computes it (the unit the engine uses for a sample cap's kept samples).
  SlippageResult whole = empty_slippage_result(p.rows.num_rows(), options);
  SlippageSolver solver(options);
  for (std::size_t j = 0; j < subset.size(); j += 7) {
    analyse_slippage_samples(solver, p.rows, subset[j], subset[j] + 1, whole);
    CHECK(std::memcmp(whole.eigenvalues.row(subset[j]).eval().data(), one.eigenvalues.row(j).eval().data(),
                      sizeof(double) * one.eigenvalues.cols()) == 0);
    CHECK(whole.disk_size[subset[j]] == one.disk_size[j]);
  }
}

TEST_CASE("small disks are not analysed and invalid options are rejected", "[slippage]") {
  const Prepared& p = prepared("sphere", 2500, 0.3);
  SlippageOptions options;
  options.radius = 0.02 * kR;  // smaller than an edge: the disk is the sample alone
  const SlippageResult res = compute_slippage_spectra(p.rows, options, {0, 1});
  CHECK(res.disk_size[0] < options.min_disk_size);
  CHECK(std::isnan(res.eigenvalues(0, 0)));
  CHECK(classify_slippability(res.eigenvalues, 1.0)[0] == 0);
  SlippageOptions bad;
  CHECK_THROWS_AS(SlippageSolver(bad), InvalidInputException);
  CHECK_THROWS_AS(compute_slippage_spectra(p.rows, options, {-1}), InvalidInputException);
  CHECK(slippage_threshold_for_stretch(0.2, 1.0, 10.0) == Approx(4e-4));
  CHECK_THROWS_AS(slippage_threshold_for_stretch(0.0, 1.0, 10.0), InvalidInputException);
}

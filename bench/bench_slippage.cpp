// Benchmark of the intrinsic slippage analysis (paper, Section 3; kernels/slippage_analysis.h).
//
// Setting (paper, Section 5): the mesh is scaled to area 100 (R = sqrt(100 / pi)), every vertex
// is a sample, geodesic rows to R_t = 2 r.
//   (a) per-sample cost at the paper's density (a disk of ~360 samples, 2n ~ 720): r is chosen
//       so that the median disk holds ~360 samples on the benchmark mesh; for ~50 samples the
//       full SlippageSolver::solve (assembly + k = 6 smallest eigenvalues) is timed against ONE
//       dense Eigen::LDLT of the same matrix; the median ratio is reported (target <= 1.5).
//       Also: assembly alone, full dense SelfAdjointEigenSolver, and the crossover between
//       dense and shift-invert Lanczos over disk sizes (which sets dense_below).
//   (b) the whole stage (compute_slippage_spectra) at r = 0.1 R: samples per second per core
//       with 1 thread, and the parallel efficiency 1 -> 2 threads (tbb::global_control).
//
// Usage: bench_slippage [--mesh PATH] [--samples N]
//   --mesh PATH   mesh file (default: TOSCA cat0, 5k vertices; an icosphere if absent)
//   --samples N   samples timed in (a) (default 50)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <tbb/global_control.h>

#include "io/mesh_reader.h"
#include "kernels/angles.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/geodesic_table.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"
#include "kernels/slippage_analysis.h"

#ifndef RSYM_BENCH_DEFAULT_MESH
#define RSYM_BENCH_DEFAULT_MESH ""
#endif

namespace {

using Clock = std::chrono::steady_clock;
using rsym::kPi;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Best of `reps` timings of f() (robust against the other users of the machine).
template <typename F>
double best_time(int reps, F&& f) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const auto t = Clock::now();
    f();
    best = std::min(best, seconds_since(t));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mesh_path = RSYM_BENCH_DEFAULT_MESH;
  int num_timed = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mesh" && i + 1 < argc) {
      mesh_path = argv[++i];
    } else if (a == "--samples" && i + 1 < argc) {
      num_timed = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: bench_slippage [--mesh PATH] [--samples N]\n");
      return 2;
    }
  }

  rsym::TriangleMesh input;
  if (!mesh_path.empty() && std::filesystem::exists(mesh_path)) {
    input = rsym::read_mesh(mesh_path).mesh;
  } else {
    std::printf("mesh %s not found: using an icosphere (5000 vertices)\n", mesh_path.c_str());
    mesh_path = "icosphere";
    input = rsym::icosphere(1.0, 5000);
  }
  rsym::TriangleMesh tm = rsym::validate_and_orient(input).mesh;
  {
    const rsym::HalfedgeMesh probe(tm);
    tm.vertices *= std::sqrt(100.0 / probe.total_area());
  }
  const rsym::HalfedgeMesh mesh(tm);
  const int V = mesh.num_vertices();
  const double R = std::sqrt(100.0 / kPi);
  std::vector<int> sample_vertex(V);
  for (int v = 0; v < V; ++v) sample_vertex[v] = v;
  std::printf("mesh: %s, %d vertices, area 100, R = %.3f, every vertex a sample\n",
              mesh_path.c_str(), V, R);

  // ---------------------------------------------------------------- (a) per-sample cost
  // Disk area pi r^2 holds ~V * r^2 / R^2 vertices: r/R = sqrt(360 / V) targets n ~ 360.
  const double f_a = std::min(0.5, std::sqrt(360.0 / V));
  const double r_a = f_a * R;
  auto t0 = Clock::now();
  const rsym::GeodesicTable rows_a =
      rsym::compute_geodesic_table(mesh, sample_vertex, {2 * r_a});
  std::printf("\n(a) r = %.3f R (%.3f), geodesic rows to 2r in %.2f s\n", f_a, r_a,
              seconds_since(t0));
  rsym::SlippageOptions options;
  options.radius = r_a;
  rsym::SlippageSolver solver(options);
  std::vector<double> mu(options.num_eigenvalues);
  std::vector<double> ratio, t_solve, t_ldlt, t_assembly, t_dense, sizes;
  int lanczos = 0;
  const int stride = std::max(1, V / num_timed);
  for (int s = 0; s < V && static_cast<int>(ratio.size()) < num_timed; s += stride) {
    if (!(rows_a[s].boundary_distance > r_a)) continue;
    const double ts = best_time(3, [&] { solver.solve(rows_a, s, mu.data()); });
    lanczos += solver.last_method() == 1;
    const double ta = best_time(3, [&] { solver.assemble(rows_a, s); });
    const Eigen::MatrixXd A = solver.assembled_matrix();
    Eigen::LDLT<Eigen::MatrixXd> ldlt(A.rows());
    const double tl = best_time(3, [&] { ldlt.compute(A); });
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A.rows());
    const double td = best_time(1, [&] { es.compute(A, Eigen::EigenvaluesOnly); });
    ratio.push_back(ts / tl);
    t_solve.push_back(ts);
    t_ldlt.push_back(tl);
    t_assembly.push_back(ta);
    t_dense.push_back(td);
    sizes.push_back(static_cast<double>(solver.disk().size()));
  }
  std::printf("    %zu samples, median n = %.0f (2n = %.0f), %d via Lanczos\n", ratio.size(),
              median(sizes), 2 * median(sizes), lanczos);
  std::printf("    median per sample: solve %.2f ms (assembly %.2f ms), one LDLT %.2f ms, "
              "full dense eigensolver %.2f ms\n",
              1e3 * median(t_solve), 1e3 * median(t_assembly), 1e3 * median(t_ldlt),
              1e3 * median(t_dense));
  std::printf("    RATIO solve / LDLT: median %.2f (target <= 1.5)\n", median(ratio));

  // Crossover dense vs Lanczos over disk sizes (same mesh, smaller radii).
  std::printf("\n    crossover (median over 15 samples, eigen part only = solve - assembly):\n");
  std::printf("    %6s %6s %12s %12s\n", "r/R", "2n", "dense ms", "lanczos ms");
  for (double f : {0.06, 0.08, 0.1, 0.12, 0.14, 0.17}) {
    const double r = f * R;
    const rsym::GeodesicTable rows = rsym::compute_geodesic_table(mesh, sample_vertex, {r});
    rsym::SlippageOptions dense_opt, lanczos_opt;
    dense_opt.radius = lanczos_opt.radius = r;
    dense_opt.dense_below = 1 << 30;
    lanczos_opt.dense_below = 0;
    rsym::SlippageSolver dense_solver(dense_opt), lanczos_solver(lanczos_opt);
    std::vector<double> td, tl, dims;
    for (int s = 0, count = 0; s < V && count < 15; s += std::max(1, V / 15)) {
      if (!(rows[s].boundary_distance > r)) continue;
      ++count;
      const double ta = best_time(3, [&] { dense_solver.assemble(rows, s); });
      td.push_back(best_time(3, [&] { dense_solver.solve(rows, s, mu.data()); }) - ta);
      tl.push_back(best_time(3, [&] { lanczos_solver.solve(rows, s, mu.data()); }) - ta);
      dims.push_back(2.0 * dense_solver.disk().size());
    }
    std::printf("    %6.2f %6.0f %12.3f %12.3f\n", f, median(dims), 1e3 * median(td),
                1e3 * median(tl));
  }

  // ---------------------------------------------------------------- (b) the whole stage
  const double r_b = 0.1 * R;
  const rsym::GeodesicTable rows_b =
      rsym::compute_geodesic_table(mesh, sample_vertex, {2 * r_b});
  options.radius = r_b;
  double time1 = 0, time2 = 0;
  rsym::SlippageResult res1, res2;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    time1 = best_time(2, [&] { res1 = rsym::compute_slippage_spectra(rows_b, options); });
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    time2 = best_time(2, [&] { res2 = rsym::compute_slippage_spectra(rows_b, options); });
  }
  std::vector<double> n_b(res1.disk_size.begin(), res1.disk_size.end());
  const bool identical = res1.eigenvalues.cwiseEqual(res2.eigenvalues).count() +
                             (res1.eigenvalues.array().isNaN() && res2.eigenvalues.array().isNaN()).count() ==
                         res1.eigenvalues.size();
  std::printf("\n(b) whole stage at r = 0.1 R: %d samples, median n = %.0f\n", V, median(n_b));
  std::printf("    1 thread: %.2f s = %.0f samples/s per core\n", time1, V / time1);
  std::printf("    2 threads: %.2f s, speed-up %.2f, parallel efficiency %.0f %%\n", time2,
              time1 / time2, 100.0 * time1 / time2 / 2.0);
  std::printf("    1 vs 2 threads bitwise identical: %s\n", identical ? "yes" : "NO");
  std::printf("csv,mesh,V,n_a,ratio_solve_ldlt,ms_solve,ms_ldlt,ms_dense,samples_per_s_1t,efficiency_2t\n");
  std::printf("csv,%s,%d,%.0f,%.3f,%.3f,%.3f,%.3f,%.1f,%.3f\n", mesh_path.c_str(), V,
              median(sizes), median(ratio), 1e3 * median(t_solve), 1e3 * median(t_ldlt),
              1e3 * median(t_dense), V / time1, time1 / time2 / 2.0);
  return identical ? 0 : 1;
}

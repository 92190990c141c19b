// Benchmark of the local geodesic table (the geodesic input of Sections 3 and 4 of the paper):
// rsym's front propagation against CGAL's Heat method, for speed, and both against CGAL's
// exact polyhedral geodesics, for accuracy.
//
// Setting (paper, Section 5): the mesh is scaled to area 100 (R = sqrt(100 / pi)) and the table
// radius is R_t = 2 r = 0.2 R. The samples are, by default, the ones `rsym detect` draws at its
// defaults (the mesh prepared and Poisson-disk sampled at s = 0.01 R by the same functions), so
// the kernel, CGAL and the product's geodesic stage build the same table; `--samples vertices`
// makes every vertex a sample instead (no product run).
//
// Usage: bench_geodesic_tables [--mesh PATH] [--samples detect|vertices] [--sources-subset K]
//                              [--accuracy-sources N] [--no-product]
//   --mesh PATH           mesh file (any format io/mesh_reader.h reads); default: Watertight
//                         mesh 123 (15,493 vertices), or a subdivided icosphere (10,242
//                         vertices) when the data set is not present
//   --samples WHICH       detect (default): rsym detect's samples, and the product's geodesic
//                         stage timed in the same run (`rsym detect` at the defaults, 1 thread
//                         and all threads, its file written to the temporary directory and
//                         removed); vertices: every vertex a sample, the kernel and CGAL only
//   --sources-subset K    time the Heat method on every K-th sample only and extrapolate;
//                         default: all samples, unless a probe predicts more than 10 minutes
//   --accuracy-sources N  number of sources checked against the exact oracle (default 20)
//   --no-product          with --samples detect: the kernel and CGAL only (the product's two
//                         whole runs take minutes on a large mesh)
//
// Prints a report, then two lines "csv,<header>" and "csv,<values>".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/detect_graph.h"
#include "engine/kernel_options.h"
#include "io/mesh_preparation.h"
#include "io/mesh_reader.h"
#include "kernels/angles.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/geodesic_table.h"
#include "kernels/poisson_sampling.h"
#include "tests/support/cgal_reference.h"

#ifndef RSYM_BENCH_DEFAULT_MESH
#define RSYM_BENCH_DEFAULT_MESH ""
#endif

namespace {

using rsym::kPi;
constexpr double kTargetArea = 100.0;              // Section 5
constexpr double kHeatTimeBudgetSeconds = 600.0;   // beyond this the Heat method is sampled
constexpr int kHeatProbeSources = 10;              // solves timed to predict the full run
constexpr double kMinimumSeparationInEdges = 3.0;  // accuracy pairs: exact d >= 3 mean edges

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct BenchOptions {
  std::string mesh_path;    // empty: the default benchmark mesh
  bool detect_samples = true;  // rsym detect's samples and the product's stage; false: every vertex
  bool product = true;         // time rsym detect's geodesic stage (with detect_samples)
  int sources_subset = 0;   // 0: automatic (all sources unless too slow), K >= 1: every K-th
  int accuracy_sources = 20;
};

[[noreturn]] void usage_error(const std::string& problem) {
  std::cerr << "bench_geodesic_tables: " << problem << "\n"
            << "usage: bench_geodesic_tables [--mesh PATH] [--samples detect|vertices] "
               "[--sources-subset K] [--accuracy-sources N] [--no-product]\n";
  std::exit(2);
}

int parse_positive_int(const std::string& flag, const std::string& text) {
  try {
    std::size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size() && value >= 1) return value;
  } catch (const std::exception&) {
  }
  usage_error(flag + " expects a positive integer, got '" + text + "'");
}

BenchOptions parse_arguments(int argc, char** argv) {
  BenchOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") usage_error("help requested");
    if (flag == "--no-product") {
      options.product = false;
      continue;
    }
    if (i + 1 >= argc) usage_error("missing value after " + flag);
    const std::string value = argv[++i];
    if (flag == "--mesh") {
      options.mesh_path = value;
    } else if (flag == "--samples") {
      if (value != "detect" && value != "vertices") usage_error("--samples expects detect or vertices, got '" + value + "'");
      options.detect_samples = value == "detect";
    } else if (flag == "--sources-subset") {
      options.sources_subset = parse_positive_int(flag, value);
    } else if (flag == "--accuracy-sources") {
      options.accuracy_sources = parse_positive_int(flag, value);
    } else {
      usage_error("unknown option " + flag);
    }
  }
  return options;
}

// Icosahedron subdivided `levels` times with every vertex pushed to the unit sphere
// (10 * 4^levels + 2 vertices), faces counter-clockwise seen from outside.
rsym::TriangleMesh subdivided_icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {
      {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : points) p.normalize();
  std::vector<Eigen::Vector3i> triangles = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint_of_edge;
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = midpoint_of_edge.find(key);
      if (found != midpoint_of_edge.end()) return found->second;
      points.push_back((points[a] + points[b]).normalized());
      const int index = static_cast<int>(points.size()) - 1;
      midpoint_of_edge.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(4 * triangles.size());
    for (const auto& tri : triangles) {
      const int ab = midpoint(tri[0], tri[1]);
      const int bc = midpoint(tri[1], tri[2]);
      const int ca = midpoint(tri[2], tri[0]);
      finer.emplace_back(tri[0], ab, ca);
      finer.emplace_back(tri[1], bc, ab);
      finer.emplace_back(tri[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    triangles = std::move(finer);
  }
  rsym::TriangleMesh mesh;
  mesh.vertices.resize(static_cast<int>(points.size()), 3);
  for (int v = 0; v < static_cast<int>(points.size()); ++v)
    mesh.vertices.row(v) = points[v].transpose();
  mesh.faces.resize(static_cast<int>(triangles.size()), 3);
  for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
    mesh.faces.row(f) = triangles[f].transpose();
  return mesh;
}

// Linear-interpolated quantile q in [0, 1] of `values` (NaN when empty).
double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

// Wraps an angle difference into [-pi, pi].
double wrapped_angle(double difference) {
  difference = std::fmod(difference, 2 * kPi);
  if (difference > kPi) difference -= 2 * kPi;
  if (difference < -kPi) difference += 2 * kPi;
  return difference;
}

struct TableTiming {
  rsym::GeodesicTable table;
  double seconds = 0;
  int threads = 0;
};

TableTiming time_rsym_table(const rsym::HalfedgeMesh& mesh, const std::vector<int>& samples,
                            double table_radius, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  TableTiming timing;
  timing.threads = threads;
  rsym::GeodesicTableOptions options;
  options.max_distance = table_radius;
  const auto start = Clock::now();
  timing.table = rsym::compute_geodesic_table(mesh, samples, options);
  timing.seconds = seconds_since(start);
  return timing;
}

bool tables_identical(const rsym::GeodesicTable& a, const rsym::GeodesicTable& b) {
  if (a.num_rows() != b.num_rows()) return false;
  for (int i = 0; i < a.num_rows(); ++i) {
    const rsym::GeodesicTable::Row &x = a.row(i), &y = b.row(i);
    if (x.size() != y.size() || !std::equal(x.neighbor.begin(), x.neighbor.end(), y.neighbor.begin()) ||
        !std::equal(x.distance.begin(), x.distance.end(), y.distance.begin()) ||
        !std::equal(x.angle.begin(), x.angle.end(), y.angle.begin()))
      return false;
  }
  return true;
}

struct HeatTiming {
  double setup_seconds = 0;
  double solve_seconds = 0;         // over the sources actually solved
  int sources_solved = 0;
  int source_stride = 1;            // every source_stride-th vertex was solved
  bool stride_chosen_automatically = false;
  long long entries_counted = 0;    // table entries (d <= R_t, k != i) of the solved sources
  double projected_total_seconds = 0;  // setup + solves extrapolated to all sources
  double projected_entries = 0;
};

// One Heat solve per sample (sample_vertex[i]); a table entry is another sample within R_t.
HeatTiming time_heat_table(rsym::reference::HeatMethodDistances& heat, double setup_seconds,
                           const std::vector<int>& sample_vertex, double table_radius, int requested_stride) {
  const int num_samples = static_cast<int>(sample_vertex.size());
  HeatTiming timing;
  timing.setup_seconds = setup_seconds;
  timing.source_stride = requested_stride;
  if (requested_stride == 0) {
    // Probe a few evenly spread sources (not counted) to predict the full run.
    const int probes = std::min(kHeatProbeSources, num_samples);
    const auto start = Clock::now();
    for (int j = 0; j < probes; ++j)
      heat.from_vertex(sample_vertex[static_cast<long long>(j) * num_samples / probes]);
    const double predicted = seconds_since(start) / probes * num_samples;
    timing.source_stride =
        predicted <= kHeatTimeBudgetSeconds
            ? 1
            : static_cast<int>(std::ceil(predicted / kHeatTimeBudgetSeconds));
    timing.stride_chosen_automatically = true;
  }
  const auto start = Clock::now();
  for (int i = 0; i < num_samples; i += timing.source_stride) {
    const std::vector<double> distance = heat.from_vertex(sample_vertex[i]);
    for (int k = 0; k < num_samples; ++k)
      if (k != i && distance[sample_vertex[k]] <= table_radius) ++timing.entries_counted;
    ++timing.sources_solved;
  }
  timing.solve_seconds = seconds_since(start);
  const double coverage = static_cast<double>(num_samples) / timing.sources_solved;
  timing.projected_total_seconds = timing.setup_seconds + timing.solve_seconds * coverage;
  timing.projected_entries = static_cast<double>(timing.entries_counted) * coverage;
  return timing;
}

struct AccuracySummary {
  std::vector<double> rsym_relative_error;
  std::vector<double> rsym_direction_error_degrees;
  std::vector<double> heat_relative_error;
  long long exact_pairs_within_radius = 0;    // exact d <= R_t among the union of both tables
  long long rsym_missing_within_radius = 0;   // ... of which absent from rsym's table
  long long heat_missing_within_radius = 0;   // ... of which absent from the Heat table
  double oracle_seconds = 0;
};

// Rows of `table` are samples (sample_vertex[i]); targets are the other samples that either
// table lists within R_t.
AccuracySummary measure_accuracy(const rsym::HalfedgeMesh& mesh,
                                 const rsym::GeodesicTable& table, const std::vector<int>& sample_vertex,
                                 rsym::reference::HeatMethodDistances& heat, double table_radius,
                                 int num_sources) {
  AccuracySummary summary;
  const int num_samples = static_cast<int>(sample_vertex.size());
  const double minimum_distance = kMinimumSeparationInEdges * mesh.mean_edge_length();
  num_sources = std::min(num_sources, num_samples);
  std::vector<int> rsym_entry_of_sample(num_samples, -1);
  for (int j = 0; j < num_sources; ++j) {
    // Sources at the middle of num_sources equal blocks of the sample numbering.
    const int i = static_cast<int>((2LL * j + 1) * num_samples / (2LL * num_sources));
    const int source = sample_vertex[i];
    const rsym::GeodesicTable::Row& row = table.row(i);
    for (std::size_t e = 0; e < row.size(); ++e) rsym_entry_of_sample[row.neighbor[e]] = static_cast<int>(e);

    const std::vector<double> heat_distance = heat.from_vertex(source);
    std::vector<int> target_samples, targets;
    for (int k = 0; k < num_samples; ++k)
      if (k != i && (rsym_entry_of_sample[k] >= 0 || heat_distance[sample_vertex[k]] <= table_radius)) {
        target_samples.push_back(k);
        targets.push_back(sample_vertex[k]);
      }

    const auto start = Clock::now();
    const rsym::reference::ExactGeodesics exact =
        rsym::reference::exact_geodesics_from_vertex(mesh.mesh(), source, targets);
    summary.oracle_seconds += seconds_since(start);

    for (std::size_t t = 0; t < targets.size(); ++t) {
      const double exact_distance = exact.distance[t];
      const int rsym_entry = rsym_entry_of_sample[target_samples[t]];
      const bool in_heat_table = heat_distance[targets[t]] <= table_radius;
      if (exact_distance <= table_radius) {
        ++summary.exact_pairs_within_radius;
        if (rsym_entry < 0) ++summary.rsym_missing_within_radius;
        if (!in_heat_table) ++summary.heat_missing_within_radius;
      }
      if (exact_distance < minimum_distance) continue;
      if (rsym_entry >= 0) {
        const int e = rsym_entry;
        summary.rsym_relative_error.push_back(std::abs(row.distance[e] - exact_distance) /
                                              exact_distance);
        const double exact_angle = mesh.tangent_angle_of_vector(source, exact.first_direction[t]);
        summary.rsym_direction_error_degrees.push_back(
            std::abs(wrapped_angle(row.angle[e] - exact_angle)) * 180.0 / kPi);
      }
      if (in_heat_table)
        summary.heat_relative_error.push_back(std::abs(heat_distance[targets[t]] - exact_distance) /
                                              exact_distance);
    }
    for (std::size_t e = 0; e < row.size(); ++e) rsym_entry_of_sample[row.neighbor[e]] = -1;
  }
  return summary;
}

// The product's geodesic stage: `rsym detect` of the mesh at the defaults on `threads` threads
// (the whole run; its file goes to the temporary directory and is removed).
struct ProductTiming {
  double geodesic_seconds = 0;
  long long entries = 0;
  int samples = 0;
  double run_seconds = 0;
};

ProductTiming time_product_stage(const std::string& mesh_path, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  rsym::ShapeJob job;
  job.name = std::filesystem::path(mesh_path).filename().string();
  job.input = mesh_path;
  job.output_path = (std::filesystem::temp_directory_path() /
                     ("bench_geodesic_tables." + std::to_string(threads) + ".h5")).string();
  job.command_line = "bench_geodesic_tables";
  rsym::DetectGraphOptions graph;
  graph.max_shapes_in_flight = 1;
  graph.print_warnings = false;
  const auto start = Clock::now();
  const std::vector<rsym::ShapePtr> shapes = rsym::run_detect_graph({job}, graph);
  ProductTiming timing;
  timing.run_seconds = seconds_since(start);
  const rsym::ShapeState& shape = *shapes.front();
  std::filesystem::remove(job.output_path);
  if (shape.failed()) throw std::runtime_error("rsym detect " + mesh_path + ": " + shape.error());
  timing.geodesic_seconds = shape.stage_seconds[rsym::kStageGeodesics];
  timing.entries = shape.table_entries;
  timing.samples = static_cast<int>(shape.samples.sample_vertex.size());
  return timing;
}

std::string format_double(double value, int precision = 4) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  const BenchOptions options = parse_arguments(argc, argv);
  try {
    // Mesh.
    std::string mesh_name;
    rsym::TriangleMesh input;
    std::string mesh_path = options.mesh_path;
    if (mesh_path.empty() && std::filesystem::exists(RSYM_BENCH_DEFAULT_MESH))
      mesh_path = RSYM_BENCH_DEFAULT_MESH;
    if (!mesh_path.empty()) {
      input = rsym::read_mesh(mesh_path).mesh;
      mesh_name = std::filesystem::path(mesh_path).filename().string();
    } else {
      input = subdivided_icosphere(5);
      mesh_name = "icosphere5";
      std::printf("default mesh %s not found: using a subdivided icosphere\n",
                  RSYM_BENCH_DEFAULT_MESH);
    }

    // The mesh and samples rsym detect uses at its defaults, or every vertex of the mesh scaled
    // to area 100.
    const rsym::DetectParameters defaults;
    rsym::MeshPreparationOptions preparation = rsym::mesh_preparation_options(defaults);
    if (!options.detect_samples) {
      preparation.target_area = kTargetArea;
      preparation.remesh_edge_length = 0;
    }
    const rsym::PreparedMesh prepared = rsym::prepare_mesh(input, preparation);
    const rsym::HalfedgeMesh mesh(prepared.mesh);
    const int num_vertices = mesh.num_vertices();
    std::vector<int> samples(num_vertices);
    for (int v = 0; v < num_vertices; ++v) samples[v] = v;
    if (options.detect_samples)
      samples = rsym::poisson_disk_sample_vertices(mesh, rsym::poisson_sampling_options(defaults)).sample_vertex;
    const int num_samples = static_cast<int>(samples.size());

    const double shape_radius = defaults.intrinsic_radius();  // R (area 100)
    const double table_radius = defaults.table_radius();      // R_t = 2 r, r = 0.1 R
    std::printf("mesh %s: %d vertices, %d faces, %d component(s); area %.1f, R = %.4f, "
                "R_t = 0.2 R = %.4f\n",
                mesh_name.c_str(), num_vertices, mesh.num_faces(), mesh.num_components(),
                mesh.total_area(), shape_radius, table_radius);
    if (options.detect_samples)
      std::printf("mean edge length %.4f; %d samples, rsym detect's at its defaults (s = %.4f)\n\n",
                  mesh.mean_edge_length(), num_samples, defaults.spacing());
    else
      std::printf("mean edge length %.4f: all %d vertices are samples\n\n", mesh.mean_edge_length(),
                  num_vertices);

    // (a) rsym, one thread and all threads.
    const int all_threads = tbb::info::default_concurrency();
    const TableTiming rsym_one = time_rsym_table(mesh, samples, table_radius, 1);
    const TableTiming rsym_all = time_rsym_table(mesh, samples, table_radius, all_threads);
    const double nnz = static_cast<double>(rsym_one.table.num_entries());
    const double rate_one = nnz / rsym_one.seconds;
    const double rate_all_per_core = nnz / (rsym_all.seconds * all_threads);
    const double parallel_efficiency = rsym_one.seconds / (all_threads * rsym_all.seconds);
    std::printf("(a) rsym compute_geodesic_table\n");
    std::printf("    1 thread : %8.3f s, %.0f entries, %.3g entries/s/core\n", rsym_one.seconds,
                nnz, rate_one);
    std::printf("    %d threads: %8.3f s, %.3g entries/s/core, parallel efficiency %.2f\n",
                all_threads, rsym_all.seconds, rate_all_per_core, parallel_efficiency);
    std::printf("    tables bitwise identical across thread counts: %s\n",
                tables_identical(rsym_one.table, rsym_all.table) ? "yes" : "NO");
    std::printf("    mean entries per row %.1f\n\n", nnz / num_samples);

    // (a') The product: rsym detect's geodesic stage (rows computed, linked and in the file).
    ProductTiming product_one, product_all;
    const bool product = options.detect_samples && options.product;
    if (product) {
      product_one = time_product_stage(mesh_path, 1);
      product_all = time_product_stage(mesh_path, all_threads);
      if (product_one.samples != num_samples || product_one.entries != static_cast<long long>(nnz) ||
          product_all.entries != product_one.entries)
        throw std::runtime_error("the product's table (" + std::to_string(product_one.samples) + " samples, " +
                                 std::to_string(product_one.entries) + " entries) is not the bench's");
      std::printf("(a') rsym detect, geodesic stage (the same %d samples and %lld entries)\n", num_samples,
                  product_one.entries);
      std::printf("    1 thread : %8.3f s, %.3g entries/s/core (kernel / stage: %.2f); whole run %.1f s\n",
                  product_one.geodesic_seconds, nnz / product_one.geodesic_seconds,
                  product_one.geodesic_seconds / rsym_one.seconds, product_one.run_seconds);
      std::printf("    %d threads: %8.3f s, %.3g entries/s/core (kernel / stage: %.2f), parallel efficiency %.2f; "
                  "whole run %.1f s\n\n",
                  all_threads, product_all.geodesic_seconds, nnz / (all_threads * product_all.geodesic_seconds),
                  product_all.geodesic_seconds / rsym_all.seconds,
                  product_one.geodesic_seconds / (all_threads * product_all.geodesic_seconds),
                  product_all.run_seconds);
    }

    // (b) CGAL Heat method, one solver, one source per solve (single-threaded).
    const auto heat_setup_start = Clock::now();
    rsym::reference::HeatMethodDistances heat(prepared.mesh);
    const double heat_setup_seconds = seconds_since(heat_setup_start);
    const HeatTiming heat_timing = time_heat_table(heat, heat_setup_seconds, samples,
                                                   table_radius, options.sources_subset);
    const bool heat_extrapolated = heat_timing.source_stride > 1;
    std::printf("(b) CGAL Heat_method_3 (Direct), table = entries with d <= R_t\n");
    std::printf("    setup %.3f s, %.2f ms per source over %d sources\n",
                heat_timing.setup_seconds,
                1e3 * heat_timing.solve_seconds / heat_timing.sources_solved,
                heat_timing.sources_solved);
    if (heat_extrapolated) {
      std::printf("    EXTRAPOLATED: solved every %d-th sample only (%s), scaled by %d / %d\n",
                  heat_timing.source_stride,
                  heat_timing.stride_chosen_automatically
                      ? "a probe predicted more than 10 minutes for all"
                      : "--sources-subset",
                  num_samples, heat_timing.sources_solved);
    }
    std::printf("    all %d sources: %.3f s (setup included)%s, %.0f entries, %.3g entries/s\n",
                num_samples, heat_timing.projected_total_seconds,
                heat_extrapolated ? " extrapolated" : "", heat_timing.projected_entries,
                heat_timing.projected_entries / heat_timing.projected_total_seconds);
    const double speed_ratio_one = heat_timing.projected_total_seconds / rsym_one.seconds;
    const double speed_ratio_all = heat_timing.projected_total_seconds / rsym_all.seconds;
    std::printf("    speed ratio CGAL-heat / rsym kernel: %.1fx (1 thread), %.1fx (%d threads)\n",
                speed_ratio_one, speed_ratio_all, all_threads);
    double product_ratio_one = 0, product_ratio_all = 0;
    if (product) {
      product_ratio_one = heat_timing.projected_total_seconds / product_one.geodesic_seconds;
      product_ratio_all = heat_timing.projected_total_seconds / product_all.geodesic_seconds;
      std::printf("    speed ratio CGAL-heat / rsym detect's geodesic stage: %.1fx (1 thread), %.1fx (%d threads)\n",
                  product_ratio_one, product_ratio_all, all_threads);
    }
    std::printf("\n");

    // (c) Accuracy against the exact oracle.
    const AccuracySummary accuracy = measure_accuracy(mesh, rsym_all.table, samples, heat, table_radius,
                                                      options.accuracy_sources);
    const int accuracy_sources = std::min(options.accuracy_sources, num_samples);
    const double rsym_median = quantile(accuracy.rsym_relative_error, 0.5);
    const double rsym_p95 = quantile(accuracy.rsym_relative_error, 0.95);
    const double direction_median = quantile(accuracy.rsym_direction_error_degrees, 0.5);
    const double direction_p95 = quantile(accuracy.rsym_direction_error_degrees, 0.95);
    const double heat_median = quantile(accuracy.heat_relative_error, 0.5);
    const double heat_p95 = quantile(accuracy.heat_relative_error, 0.95);
    std::printf("(c) accuracy vs CGAL Surface_mesh_shortest_path on %d sources "
                "(pairs with exact d >= %.0f mean edges = %.4f; oracle %.1f s)\n",
                accuracy_sources, kMinimumSeparationInEdges,
                kMinimumSeparationInEdges * mesh.mean_edge_length(), accuracy.oracle_seconds);
    std::printf("    rsym: %zu pairs, relative distance error median %.3g, p95 %.3g; "
                "direction error median %.3g deg, p95 %.3g deg\n",
                accuracy.rsym_relative_error.size(), rsym_median, rsym_p95, direction_median,
                direction_p95);
    std::printf("    heat: %zu pairs, relative distance error median %.3g, p95 %.3g\n",
                accuracy.heat_relative_error.size(), heat_median, heat_p95);
    std::printf("    pairs with exact d <= R_t (in either table): %lld; missing from rsym %lld, "
                "from heat %lld\n\n",
                accuracy.exact_pairs_within_radius, accuracy.rsym_missing_within_radius,
                accuracy.heat_missing_within_radius);

    std::printf(
        "csv,mesh,vertices,faces,samples,table_radius,nnz,rsym_1t_s,threads,rsym_all_s,"
        "rsym_entries_per_s_per_core_1t,parallel_efficiency,product_1t_s,product_all_s,"
        "product_parallel_efficiency,heat_setup_s,heat_total_s,"
        "heat_source_stride,heat_extrapolated,speed_ratio_1t,speed_ratio_all,"
        "product_speed_ratio_1t,product_speed_ratio_all,"
        "accuracy_sources,rsym_rel_err_median,rsym_rel_err_p95,rsym_dir_err_median_deg,"
        "rsym_dir_err_p95_deg,heat_rel_err_median,heat_rel_err_p95\n");
    const double product_efficiency =
        product ? product_one.geodesic_seconds / (all_threads * product_all.geodesic_seconds) : 0;
    std::printf("csv,%s,%d,%d,%d,%s,%.0f,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%d,%d,%s,%s,%s,%s,%d,%s,%s,%s,%s,%s,%s\n",
                mesh_name.c_str(), num_vertices, mesh.num_faces(), num_samples,
                format_double(table_radius, 6).c_str(), nnz,
                format_double(rsym_one.seconds).c_str(), all_threads,
                format_double(rsym_all.seconds).c_str(), format_double(rate_one).c_str(),
                format_double(parallel_efficiency, 3).c_str(),
                format_double(product_one.geodesic_seconds).c_str(),
                format_double(product_all.geodesic_seconds).c_str(),
                format_double(product_efficiency, 3).c_str(),
                format_double(heat_timing.setup_seconds).c_str(),
                format_double(heat_timing.projected_total_seconds).c_str(),
                heat_timing.source_stride, heat_extrapolated ? 1 : 0,
                format_double(speed_ratio_one, 3).c_str(),
                format_double(speed_ratio_all, 3).c_str(), format_double(product_ratio_one, 3).c_str(),
                format_double(product_ratio_all, 3).c_str(), accuracy_sources,
                format_double(rsym_median, 3).c_str(), format_double(rsym_p95, 3).c_str(),
                format_double(direction_median, 3).c_str(),
                format_double(direction_p95, 3).c_str(), format_double(heat_median, 3).c_str(),
                format_double(heat_p95, 3).c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_geodesic_tables: %s\n", error.what());
    return 1;
  }
  return 0;
}

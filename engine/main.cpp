// The rsym command line: `rsym detect MESH -o OUT.h5`, `rsym reclassify`, `rsym export`,
// `rsym render`, `rsym shapes`, `rsym --version`.
// Exit codes are in engine/exit_codes.h and the README.
#include <array>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/detect_graph.h"
#include "engine/exit_codes.h"
#include "engine/render_command.h"
#include "engine/results_commands.h"
#include "kernels/shape_generators.h"

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_signal(int) { g_interrupted = true; }

std::string joined_command_line(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i) line += ' ';
    line += argv[i];
  }
  return line;
}

int exit_code_for(rsym::ShapeStatus status) {
  switch (status) {
    case rsym::ShapeStatus::kDone: return rsym::kExitSuccess;
    case rsym::ShapeStatus::kInvalidInput: return rsym::kExitInvalidInput;
    case rsym::ShapeStatus::kOutputFailed: return rsym::kExitOutputFailed;
    case rsym::ShapeStatus::kSolverFailed: return rsym::kExitSolverFailed;
    case rsym::ShapeStatus::kCancelled: return rsym::kExitInterrupted;
    case rsym::ShapeStatus::kRunning: break;
  }
  return rsym::kExitSolverFailed;
}

void print_summary(const rsym::ShapeState& shape) {
  const rsym::DetectParameters& p = shape.job.parameters;
  const auto& mesh = shape.prepared.mesh;
  const std::size_t samples = shape.samples.sample_vertex.size();
  std::printf("rsym detect: %s -> %s\n", shape.job.input.c_str(), shape.job.output_path.c_str());
  std::printf("  mesh       %d vertices, %d faces, %d component(s), area scale %.6g%s\n",
              mesh.num_vertices(), mesh.num_faces(), shape.prepared.num_components,
              shape.prepared.area_scale,
              shape.prepared.remesh_edge_length_used > 0 ? " (remeshed)" : "");
  std::printf("  scales     R = %.4f, r = %.4f, s = %.4f, R_t = %.4f (area %.0f)\n",
              p.intrinsic_radius(), p.radius(), p.spacing(), p.table_radius(), p.target_area);
  std::printf("  samples    %zu%s\n", samples,
              shape.samples.every_vertex_is_sample ? " (every vertex: mesh coarser than s)" : "");
  std::printf("  geodesics  %lld table entries, %.1f per sample\n", shape.table_entries,
              samples ? double(shape.table_entries) / samples : 0.0);
  std::array<long, 4> classes{};
  for (std::uint8_t t : shape.slippability) ++classes[std::min<int>(t, 3)];
  std::printf("  slippage   threshold %.3g: %ld / %ld / %ld / %ld samples 0- / 1- / 2- / 3-slippable\n",
              p.effective_slippage_threshold(), classes[0], classes[1], classes[2], classes[3]);
  std::printf("  time       ");
  double total = 0;
  for (int s = 0; s < rsym::kNumStages; ++s) {
    std::printf("%s%s %.3f s", s ? ", " : "", rsym::stage_name(s), shape.stage_seconds[s]);
    total += shape.stage_seconds[s];
  }
  std::printf(" (total %.3f s)\n", total);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rsym: partial intrinsic symmetries of surfaces (r-symmetries)"};
  app.set_version_flag("--version", std::string("rsym ") + RSYM_VERSION);
  app.require_subcommand(1);

  rsym::ShapeJob job;
  int threads = 0;
  bool quiet = false;
  CLI::App* detect = app.add_subcommand(
      "detect", "Analyse one mesh (OFF, OBJ, PLY, STL, or builtin:NAME) into an HDF5 file");
  detect->add_option("mesh", job.input, "Mesh file, or builtin:NAME (see `rsym shapes`)")->required();
  detect->add_option("-o,--output", job.output_path, "Output HDF5 file (written as OUT.tmp, then renamed)")
      ->required();
  rsym::DetectParameters& p = job.parameters;
  detect->add_option("--radius-fraction", p.radius_fraction, "r as a fraction of R = sqrt(area/pi)")
      ->check(CLI::Range(1e-4, 1.0))->capture_default_str();
  detect->add_option("--spacing-fraction", p.spacing_fraction, "sample spacing s as a fraction of r")
      ->check(CLI::Range(1e-3, 10.0))->capture_default_str();
  detect->add_option("--table-radius-factor", p.table_radius_factor,
                     "geodesic table radius R_t as a multiple of r")
      ->check(CLI::Range(0.1, 10.0))->capture_default_str();
  detect->add_option("--seed", p.seed, "seed of the Poisson-disk sampling")->capture_default_str();
  detect->add_option("--remesh-edge-length", p.remesh_edge_length,
                     "isotropic remeshing to this edge length (area-100 units; 0 = off)")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  detect->add_option("--max-faces", p.max_faces, "cap on the remeshed face count")
      ->check(CLI::Range(100, 100000000))->capture_default_str();
  detect->add_option("--threads", threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 4096))->capture_default_str();
  detect->add_option("--slippage-threshold", p.slippage_threshold,
                     "threshold on the normalized slippage eigenvalues (default: the r-dependent rule)")
      ->check(CLI::Range(0.0, 1e6));
  detect->add_flag("-q,--quiet", quiet, "no progress line and no summary");

  std::string results_path, field = "slippability", ply_path;
  double new_threshold = 0;
  CLI::App* reclassify = app.add_subcommand(
      "reclassify", "Relabel slippability from the stored eigenvalues with a new threshold");
  reclassify->add_option("results", results_path, "rsym results file (.h5)")->required();
  reclassify->add_option("--threshold", new_threshold, "threshold on the normalized eigenvalues")
      ->required()->check(CLI::Range(0.0, 1e6));

  CLI::App* export_ply = app.add_subcommand("export", "Write a PLY whose vertex colours show a field");
  export_ply->add_option("results", results_path, "rsym results file (.h5)")->required();
  export_ply->add_option("--field", field, "field to colour: slippability")->capture_default_str();
  export_ply->add_option("-o,--output", ply_path, "output PLY")->required();

  rsym::RenderCommandLine render_line;
  CLI::App* render = rsym::add_render_subcommand(app, render_line);

  CLI::App* shapes = app.add_subcommand("shapes", "List the built-in example shapes");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? rsym::kExitSuccess : rsym::kExitUsage;
  }

  if (reclassify->parsed()) return rsym::run_reclassify(results_path, new_threshold);
  if (export_ply->parsed()) return rsym::run_export(results_path, field, ply_path);
  if (render->parsed()) return rsym::run_render(render_line);
  if (shapes->parsed()) {
    for (const rsym::ShapeInfo& info : rsym::builtin_shapes())
      std::printf("builtin:%-22s %s\n", info.name.c_str(), info.description.c_str());
    return rsym::kExitSuccess;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const int parallelism = threads > 0 ? threads : tbb::info::default_concurrency();
  tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism, parallelism);

  job.name = job.input;
  job.command_line = joined_command_line(argc, argv);
  if (!quiet) {
    std::printf("rsym %s: detect %s -o %s, threads %d, parameters %s\n", RSYM_VERSION,
                job.input.c_str(), job.output_path.c_str(), parallelism, p.to_json().c_str());
    std::fflush(stdout);
  }
  rsym::ProgressLine progress(!quiet);
  rsym::DetectGraphOptions options;
  options.max_shapes_in_flight = 1;
  options.progress = &progress;
  options.interrupted = &g_interrupted;
  const std::vector<rsym::ShapePtr> results = rsym::run_detect_graph({job}, options);
  const rsym::ShapeState& shape = *results.front();
  if (shape.status() != rsym::ShapeStatus::kDone) {
    std::fprintf(stderr, "rsym: error: %s\n", shape.error().c_str());
    return exit_code_for(shape.status());
  }
  if (!quiet) print_summary(shape);
  return rsym::kExitSuccess;
}

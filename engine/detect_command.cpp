#include "engine/detect_command.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/cli_help.h"
#include "engine/detect_graph.h"
#include "engine/detect_options.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

// printf into a string.
template <class... Args>
void append(std::string& out, const char* format, Args... args) {
  char line[1024];
  std::snprintf(line, sizeof line, format, args...);
  out += line;
}

// The summary of the shape's scale in progress (detect prints one per scale after the run).
std::string scale_summary(const ShapeState& shape) {
  std::string out;
  const DetectParameters& p = shape.job.parameters;
  const auto& mesh = shape.prepared.mesh;
  const std::size_t samples = shape.samples.sample_vertex.size();
  const int scale = shape.scale;
  if (scale == 0) append(out, "rsym detect: %s -> %s\n", shape.job.input.c_str(), shape.job.output_path.c_str());
  if (p.scales().size() > 1) {
    const std::string where = scale == 0 ? std::string(" at the file's root") : " in the group /scales/" + std::to_string(scale);
    append(out, "scale %d of %zu (radius fraction %g)%s\n", scale + 1, p.scales().size(), p.radius_fraction, where.c_str());
  }
  append(out, "  mesh       %d vertices, %d faces, %d component(s), area scale %.6g%s\n",
              mesh.num_vertices(), mesh.num_faces(), shape.prepared.num_components,
              shape.prepared.area_scale,
              shape.prepared.remesh_edge_length_used > 0 ? " (remeshed)" : "");
  append(out, "  scales     R = %.4f, r = %.4f, s = %.4f, R_t = %.4f (area %.0f)\n",
              p.intrinsic_radius(), p.radius(), p.spacing(), p.table_radius(), p.target_area);
  if (static_cast<int>(samples) < shape.samples_at_spacing)
    append(out, "  samples    %zu kept of %d, %.4f apart (--max-samples %d; the slippage disks use all %d)\n",
                samples, shape.samples_at_spacing, shape.samples.spacing, p.max_samples, shape.samples_at_spacing);
  else
    append(out, "  samples    %zu%s\n", samples,
                shape.samples.every_vertex_is_sample ? " (every vertex: mesh coarser than s)" : "");
  append(out, "  geodesics  %lld table entries, %.1f per sample\n", shape.table_entries,
              samples ? double(shape.table_entries) / samples : 0.0);
  std::array<long, 4> classes{};
  for (std::uint8_t t : shape.slippability) ++classes[std::min<int>(t, 3)];
  append(out, "  slippage   threshold %.3g: %ld / %ld / %ld / %ld samples 0- / 1- / 2- / 3-slippable\n",
              shape.slippage_threshold, classes[0], classes[1], classes[2], classes[3]);
  const DiscreteCandidates& c = shape.candidates;
  append(out, "  candidates %d non-slippable, %zu entered, matched against %d; pairs: %lld farther than 2r, "
              "%lld within tau, %lld k-best, %zu kept; %zu seeds\n",
              shape.non_slippable_samples, c.candidate_samples.size(), c.target_samples, c.pairs_considered,
              c.pairs_within_tau, c.pairs_best_k, c.pairs_after_descriptor.size(), c.seeds.size());
  append(out, "  growing    %lld seeds grown, %lld explained by earlier maps, %lld maps with pairs, "
              "%lld (epsilon, r)-symmetric pairs (epsilon %.4g)\n",
              shape.seeds_grown, shape.seeds_explained, shape.maps_found, shape.pairs_found, shape.epsilon);
  append(out, "  time       ");
  double total = 0;
  for (int s = 0; s < kNumStages; ++s) {
    const double seconds = shape.stage_seconds[s] - shape.scale_started_seconds[s];
    append(out, "%s%s %.3f s", s ? ", " : "", stage_name(s), seconds);
    total += seconds;
  }
  append(out, " (total %.3f s)\n", total);
  return out;
}

}  // namespace

std::string joined_command_line(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i) line += ' ';
    line += argv[i];
  }
  return line;
}

int exit_code_for(ShapeStatus status) {
  switch (status) {
    case ShapeStatus::kDone: return kExitSuccess;
    case ShapeStatus::kInvalidInput: return kExitInvalidInput;
    case ShapeStatus::kOutputFailed: return kExitOutputFailed;
    case ShapeStatus::kSolverFailed: return kExitSolverFailed;
    case ShapeStatus::kCancelled: return kExitInterrupted;
    case ShapeStatus::kRunning: break;
  }
  return kExitSolverFailed;
}

void add_detect_command(CLI::App& app, DetectCommand& detect) {
  CLI::App* command = app.add_subcommand(
      "detect", "Analyse one mesh (OFF, OBJ, PLY, STL, or builtin:NAME) into an HDF5 file");
  command->add_option("mesh", detect.job.input, "Mesh file, or builtin:NAME (see `rsym shapes`)")
      ->required();
  command->add_option("-o,--output", detect.job.output_path,
                      "Output HDF5 file (written as OUT.tmp.<pid>.<random>, then renamed)")
      ->required();
  add_detect_parameter_options(*command, detect.job.parameters);
  command->add_option("--threads", detect.threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 4096))->capture_default_str()->group(kPerformanceGroup);
  command->add_flag("-q,--quiet", detect.quiet, "no progress line and no summary");
  command->add_flag("-v,--verbose", detect.verbose, "also print every parameter (as JSON) at the start");
  set_help_examples(*command,
                    {{"rsym detect builtin:cube -o cube.h5", "a generated shape (see rsym shapes)"},
                     {"rsym detect cat0.off -o cat0.h5", "the defaults: r = 0.1 R, parts like fingers"},
                     {"rsym detect cat0.off -o cat0-r3.h5 --radius-fraction 0.3", "larger parts (limbs)"},
                     {"rsym detect cat0.off -o cat0-3r.h5 --radius-fraction 0.1,0.2,0.3",
                      "three scales into one file (read one with --scale 1)"},
                     {"rsym detect scan.ply -o scan.h5 --max-samples 5000", "a large mesh, in less time"}},
                    "Most runs set only -o and --radius-fraction; the defaults follow the paper (Section 5).\n"
                    "Then: rsym render, rsym export, rsym view on the output (README, Quick start).");
  detect.command = command;
}

int run_detect_command(DetectCommand& detect, const std::string& command_line) {
  const std::atomic<bool>& interrupted = install_interrupt_handlers();
  const int parallelism = detect.threads > 0 ? detect.threads : tbb::info::default_concurrency();
  tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism, parallelism);

  ShapeJob& job = detect.job;
  try {
    check_output_is_not_input(job.output_path, {job.input});
  } catch (const InvalidInputException& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitInvalidInput;
  }
  job.name = job.input;
  job.command_line = command_line;
  if (!detect.quiet) {
    std::printf("rsym %s: detect %s -o %s, threads %d", RSYM_VERSION, job.input.c_str(), job.output_path.c_str(),
                parallelism);
    if (detect.verbose) std::printf(", parameters %s", job.parameters.to_json().c_str());
    std::printf("\n");
    std::fflush(stdout);
  }
  const ShapePtr running = std::make_shared<ShapeState>(job);
  const auto start = std::chrono::steady_clock::now();
  ProgressTicker progress(!detect.quiet, [&] {
    return "rsym: " + job.name + ": " + stage_progress_text(shape_progress(*running)) + ", elapsed " +
           format_duration(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  });
  DetectGraphOptions options;
  options.max_shapes_in_flight = 1;
  options.progress = &progress.line();
  options.interrupted = &interrupted;
  std::string summary;
  options.on_scale_written = [&](const ShapeState& shape) { summary += scale_summary(shape); };
  progress.start();
  run_detect_graph(std::vector<ShapePtr>{running}, options);
  progress.stop();
  const ShapeState& shape = *running;
  if (shape.status() == ShapeStatus::kCancelled) {
    std::fprintf(stderr, "rsym: %s\n", interrupted_message(job.output_path).c_str());
    return kExitInterrupted;
  }
  if (shape.status() != ShapeStatus::kDone) {
    std::fprintf(stderr, "rsym: error: %s\n", shape.error().c_str());
    return exit_code_for(shape.status());
  }
  if (!detect.quiet) std::fputs(summary.c_str(), stdout);
  return kExitSuccess;
}

}  // namespace rsym

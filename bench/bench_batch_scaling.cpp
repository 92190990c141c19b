// Scalability benchmark of a whole batch (docs/SCALING.md): a fixed subset of datasets.txt
// through the detect flow graph (engine/detect_graph.h), in-process, at 1..P threads
// (tbb::global_control), each thread count repeated R times in rounds (1, 2, .., P, 1, 2, ..)
// so that drifting machine load spreads over every thread count.
//
// Reports per thread count p: the median wall time of the batch, speedup S = T1 / Tp,
// parallel efficiency S / p, shapes per hour and the Karp-Flatt serial fraction
// e = (1/S - 1/p) / (1 - 1/p); whether every shape's results are identical at every thread
// count (SHA-256 of its result datasets); per shape the stage costs of the 1-thread runs; and a
// projection of the speedup to 16, 32 and 64 cores (the model is documented at
// project_speedup() and in docs/SCALING.md).
//
// Writes into --output-dir: scaling_runs.csv (one line per run), scaling_summary.csv (one line
// per thread count, measured and projected), shape_costs.csv (per shape and stage), the plot
// scaling_speedup.png and the report scaling_report.md. The results files of each run go to a
// temporary directory that is deleted after hashing.
//
// Usage: bench_batch_scaling [--manifest datasets.txt] [--data-root DIR] [--shapes a/b,c/d |
//        --only GLOB] [--repeats 3] [--max-threads P] [--shapes-in-flight 2]
//        [--output-dir bench/results] [detect parameter options, e.g. --max-seeds-grown 200]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/batch_command.h"
#include "engine/dataset_manifest.h"
#include "engine/detect_graph.h"
#include "engine/detect_options.h"
#include "io/charts.h"
#include "io/hdf5_file.h"
#include "io/raster_image.h"
#include "io/sha256.h"

#ifndef RSYM_BENCH_DEFAULT_MANIFEST
#define RSYM_BENCH_DEFAULT_MANIFEST "datasets.txt"
#endif
#ifndef RSYM_BENCH_DEFAULT_OUTPUT_DIR
#define RSYM_BENCH_DEFAULT_OUTPUT_DIR "bench/results"
#endif

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using rsym::ShapeState;

// The default subset: 8 Watertight shapes (six classes) and 6 TOSCA 5k-vertex poses (six
// classes), ordered most expensive first (1-thread seconds measured on the project machine,
// docs/SCALING.md), so that the batch does not end on one big shape running alone. About
// 2.5 min at 1 thread. The subset is fixed, without SCAPE, so that runs stay comparable with
// the measurements in docs/SCALING.md ("What it measures").
const std::vector<std::string> kDefaultSubset = {
    "watertight/octopus127",  "watertight/ant82",        "watertight/ant89",
    "watertight/plier210",    "watertight/human4",       "watertight/plier203",
    "tosca_isometric/michael3", "tosca_isometric/david13", "tosca_isometric/cat2",
    "tosca_isometric/dog7",   "tosca_isometric/centaur5", "tosca_isometric/horse10",
    "watertight/bird241",     "watertight/hand185",
};

// The result datasets whose bytes must not depend on the thread count (docs/FORMAT.md).
const std::vector<std::string> kHashedDatasets = {
    "/geodesics/distance", "/slippage/eigenvalues", "/discrete/pairs/sample", "/discrete/pairs/image",
    "/discrete/pairs/map", "/sfe/embedding",
};

struct BenchOptions {
  std::string manifest = RSYM_BENCH_DEFAULT_MANIFEST;
  std::string data_root;       // empty: default_data_root(manifest)
  std::vector<std::string> shapes;  // set/shape keys; empty: kDefaultSubset (unless --only)
  std::string only;            // glob on set/shape instead of a list
  int repeats = 3;             // runs per thread count
  int max_threads = 0;         // P; 0: all cores
  int shapes_in_flight = 2;    // DetectGraphOptions::max_shapes_in_flight at p >= 2
  std::string output_dir = RSYM_BENCH_DEFAULT_OUTPUT_DIR;
  rsym::DetectParameters parameters;  // manifest overrides apply on top, as in rsym batch
};

// What one shape left after one run.
struct ShapeRecord {
  std::string key;
  std::string status;
  std::array<double, rsym::kNumStages> stage_seconds{};
  int geodesic_blocks = 0;  // parallel jobs of the geodesic stage
  int slippage_blocks = 0;  // parallel jobs of the slippage stage
  int waves = 0;            // seed waves of region growing (each <= seeds_per_wave jobs)
  int seeds_per_wave = 0;
  long long seeds_grown = 0;
  std::string digest;       // SHA-256 over kHashedDatasets; empty when the shape failed
};

struct RunRecord {
  int threads = 0;
  int repeat = 0;
  int order = 0;  // position in the sequence of runs
  double seconds = 0;
  std::vector<ShapeRecord> shapes;  // job order
  std::vector<double> close_seconds;  // when each shape closed, in closing order
  // The end of the batch with a single shape left (after the next-to-last one closed): where
  // whole-shape parallelism has run out and only the last shape's own parallelism is left.
  double tail_seconds() const {
    return close_seconds.size() < 2 ? seconds : seconds - close_seconds[close_seconds.size() - 2];
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// SHA-256 over the hashed datasets of a results file: each present dataset's name, dimensions
// and values (converted to float64, exact for every stored type).
std::string results_digest(const std::string& path) {
  const rsym::Hdf5Reader file(path);
  std::string text;
  for (const std::string& name : kHashedDatasets) {
    if (!file.has(name)) {
      text += name + ":absent\n";
      continue;
    }
    std::string dims;
    for (std::size_t d : file.shape(name)) dims += std::to_string(d) + "x";
    const std::vector<double> values = file.read<double>(name);
    text += name + ":" + dims + ":" + rsym::sha256_hex(values.data(), values.size() * sizeof(double)) + "\n";
  }
  return rsym::sha256_hex(text.data(), text.size());
}

// One pass of the whole batch at `threads` threads; results files go to `scratch` (created and
// removed here). Only run_detect_graph is timed.
RunRecord run_batch_once(const std::vector<rsym::ShapeJob>& templates, int threads, int shapes_in_flight,
                         const fs::path& scratch) {
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  std::vector<rsym::ShapeJob> jobs = templates;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    jobs[i].output_path = (scratch / (std::to_string(i) + ".h5")).string();

  rsym::DetectGraphOptions options;
  options.max_shapes_in_flight = shapes_in_flight;
  options.print_warnings = false;
  options.release_closed_shapes = true;  // as rsym batch: memory bounded by the shapes in flight
  RunRecord run;
  run.threads = threads;
  const auto start = Clock::now();
  // One short line per closed shape (from the serial writer node; negligible next to a shape).
  options.on_shape_closed = [&start, &run](const ShapeState& shape) {
    run.close_seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    std::fprintf(stderr, "    %6.1f s  %s closed\n", run.close_seconds.back(), shape.job.name.c_str());
  };
  std::vector<rsym::ShapePtr> states;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    states = rsym::run_detect_graph(jobs, options);
    run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    const ShapeState& state = *states[i];
    ShapeRecord record;
    record.key = state.job.name;
    record.status = state.status() == rsym::ShapeStatus::kDone ? "done" : "failed: " + state.error();
    record.stage_seconds = state.stage_seconds;
    record.geodesic_blocks = state.num_blocks;
    record.slippage_blocks = state.num_slippage_blocks;
    record.waves = state.waves_done;
    record.seeds_per_wave = state.job.parameters.seeds_per_wave;
    record.seeds_grown = state.seeds_grown;
    if (state.status() == rsym::ShapeStatus::kDone) record.digest = results_digest(jobs[i].output_path);
    run.shapes.push_back(record);
  }
  fs::remove_all(scratch);
  return run;
}

// Per-shape cost of the 1-thread runs (one shape in flight, so each stage's wall time is its
// work): the median over repeats of each stage, with the shape's parallel widths.
struct ShapeCost {
  std::string key;
  std::array<double, rsym::kNumStages> seconds{};
  int geodesic_blocks = 0, slippage_blocks = 0, waves = 0, seeds_per_wave = 1;
  double total() const { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }
  // Work on the serial read and write nodes, which every shape of the batch shares.
  double shared_serial() const { return seconds[rsym::kStageRead] + seconds[rsym::kStageWrite]; }
  // The shape's critical path with p workers: stages that are one task (read, prepare, sample,
  // write) at full cost; block stages split over min(p, blocks); region growing over
  // min(p, seeds_per_wave) seeds per wave; candidates and embedding (internal parallel_for)
  // over p. A lower bound: every parallel piece is taken as perfectly balanced.
  double critical_path(int p) const {
    using namespace rsym;
    const auto width = [p](int jobs) { return static_cast<double>(std::max(1, std::min(p, jobs))); };
    return seconds[kStageRead] + seconds[kStagePrepare] + seconds[kStageSample] + seconds[kStageWrite] +
           seconds[kStageGeodesics] / width(geodesic_blocks) + seconds[kStageSlippage] / width(slippage_blocks) +
           seconds[kStageRegionGrowing] / width(waves > 0 ? seeds_per_wave : 1) +
           (seconds[kStageCandidates] + seconds[kStageEmbedding]) / p;
  }
};

std::vector<ShapeCost> shape_costs(const std::vector<RunRecord>& runs) {
  std::vector<ShapeCost> costs;
  std::vector<const RunRecord*> serial;
  for (const RunRecord& run : runs)
    if (run.threads == 1) serial.push_back(&run);
  if (serial.empty()) return costs;
  for (std::size_t s = 0; s < serial.front()->shapes.size(); ++s) {
    const ShapeRecord& first = serial.front()->shapes[s];
    ShapeCost cost;
    cost.key = first.key;
    cost.geodesic_blocks = first.geodesic_blocks;
    cost.slippage_blocks = first.slippage_blocks;
    cost.waves = first.waves;
    cost.seeds_per_wave = first.seeds_per_wave;
    for (int stage = 0; stage < rsym::kNumStages; ++stage) {
      std::vector<double> values;
      for (const RunRecord* run : serial) values.push_back(run->shapes[s].stage_seconds[stage]);
      cost.seconds[stage] = median(values);
    }
    costs.push_back(cost);
  }
  return costs;
}

// The projected speedup at p cores of a batch made of `copies` copies of the measured subset.
//   work W = copies x T1 (the measured 1-thread time);
//   T(p) >= W / p                                    (all cores busy),
//   T(p) >= copies x sum_s shared_serial_s           (the serial read and write nodes),
//   T(p) >= max_s critical_path_s(p)                 (the longest shape),
//   T(p) >= copies x sum_s critical_path_s(p) / k    (k = shapes in flight: each of the k slots
//                                                     carries its shapes one after another);
//   S_model(p) = W / max(those bounds);
//   S_amdahl(p) = 1 / (e + (1 - e) / p), e = the Karp-Flatt serial fraction measured at P;
//   projection = min(S_model, S_amdahl).
struct Projection {
  double amdahl = 0, model = 0, speedup = 0;
  std::string limit;  // which bound of the model is binding
};

Projection project_speedup(const std::vector<ShapeCost>& costs, double t1, double serial_fraction, int p,
                           int shapes_in_flight, int copies) {
  double shared = 0, longest = 0, paths = 0;
  for (const ShapeCost& c : costs) {
    shared += c.shared_serial();
    longest = std::max(longest, c.critical_path(p));
    paths += c.critical_path(p);
  }
  const double work = copies * t1;
  const std::vector<std::pair<double, std::string>> bounds = {
      {work / p, "cores"},
      {copies * shared, "serial read/write nodes"},
      {longest, "longest shape"},
      {copies * paths / std::max(1, std::min(shapes_in_flight, copies * static_cast<int>(costs.size()))),
       "shapes in flight"},
  };
  const auto binding = *std::max_element(bounds.begin(), bounds.end());
  Projection result;
  result.model = work / binding.first;
  result.limit = binding.second;
  const double e = std::max(0.0, serial_fraction);
  result.amdahl = 1.0 / (e + (1.0 - e) / p);
  result.speedup = std::min(result.model, result.amdahl);
  if (result.amdahl < result.model) result.limit = "Amdahl (measured serial fraction)";
  return result;
}

double karp_flatt(double speedup, int p) {
  return p < 2 ? std::nan("") : (1.0 / speedup - 1.0 / p) / (1.0 - 1.0 / p);
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

struct Summary {
  int threads = 0;
  double seconds = 0, speedup = 0, efficiency = 0, shapes_per_hour = 0, serial_fraction = 0;
  double tail = 0;  // median RunRecord::tail_seconds()
};

}  // namespace

int main(int argc, char** argv) {
  BenchOptions bench;
  CLI::App app("Batch scalability benchmark (docs/SCALING.md)", "bench_batch_scaling");
  app.add_option("--manifest", bench.manifest, "dataset manifest")->capture_default_str();
  app.add_option("--data-root", bench.data_root, "directory the manifest's paths are relative to");
  app.add_option("--shapes", bench.shapes, "comma-separated set/shape keys (default: the built-in subset)")
      ->delimiter(',');
  app.add_option("--only", bench.only, "glob on set/shape instead of --shapes, e.g. 'scape/*'");
  app.add_option("--repeats", bench.repeats, "runs per thread count")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--max-threads", bench.max_threads, "largest thread count P (0: all cores)")
      ->check(CLI::Range(0, 4096))->capture_default_str();
  app.add_option("--shapes-in-flight", bench.shapes_in_flight, "shapes held at once at p >= 2 (p = 1 uses 1)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--output-dir", bench.output_dir, "where the CSV files, plot and report go")->capture_default_str();
  rsym::add_detect_parameter_options(app, bench.parameters);
  CLI11_PARSE(app, argc, argv);
  if (!bench.shapes.empty() && !bench.only.empty()) {
    std::fprintf(stderr, "bench_batch_scaling: error: give --shapes or --only, not both\n");
    return 2;
  }

  rsym::DatasetManifest manifest;
  try {
    manifest = rsym::read_dataset_manifest(bench.manifest);
  } catch (const rsym::ManifestException& e) {
    std::fprintf(stderr, "bench_batch_scaling: error: %s\n", e.what());
    return 3;
  }
  const std::string data_root = bench.data_root.empty() ? manifest.default_data_root : bench.data_root;
  std::vector<const rsym::ManifestEntry*> selected;
  if (!bench.only.empty()) {
    selected = rsym::select_manifest_entries(manifest, bench.only);
  } else {
    std::map<std::string, const rsym::ManifestEntry*> by_key;
    for (const rsym::ManifestEntry& entry : manifest.entries) by_key[entry.key()] = &entry;
    for (const std::string& key : bench.shapes.empty() ? kDefaultSubset : bench.shapes) {
      const auto it = by_key.find(key);
      if (it == by_key.end()) {
        std::fprintf(stderr, "bench_batch_scaling: error: %s: no shape '%s'\n", bench.manifest.c_str(), key.c_str());
        return 3;
      }
      selected.push_back(it->second);
    }
  }
  if (selected.empty()) {
    std::fprintf(stderr, "bench_batch_scaling: error: no shape selected\n");
    return 3;
  }
  std::vector<rsym::ShapeJob> jobs;
  for (const rsym::ManifestEntry* entry : selected)
    jobs.push_back(rsym::manifest_shape_job(*entry, data_root, bench.parameters, "", "bench_batch_scaling"));

  const int max_threads = bench.max_threads > 0 ? bench.max_threads : tbb::info::default_concurrency();
  const fs::path scratch = fs::temp_directory_path() / ("rsym-bench-scaling-" + std::to_string(getpid()));
  std::printf("bench_batch_scaling: %zu shapes, threads 1..%d, %d repeats, %d shapes in flight (1 at p = 1)\n",
              jobs.size(), max_threads, bench.repeats, bench.shapes_in_flight);
  std::fflush(stdout);

  // Rounds 1, 2, .., P, repeated.
  std::vector<RunRecord> runs;
  for (int repeat = 0; repeat < bench.repeats; ++repeat) {
    for (int p = 1; p <= max_threads; ++p) {
      RunRecord run = run_batch_once(jobs, p, p == 1 ? 1 : bench.shapes_in_flight, scratch);
      run.repeat = repeat;
      run.order = static_cast<int>(runs.size());
      int done = 0;
      for (const ShapeRecord& s : run.shapes) done += s.status == "done";
      std::printf("  run %d: %d threads, repeat %d: %.2f s, %d/%zu shapes done\n", run.order, p, repeat,
                  run.seconds, done, run.shapes.size());
      for (const ShapeRecord& s : run.shapes)
        if (s.status != "done") std::printf("    %s: %s\n", s.key.c_str(), s.status.c_str());
      std::fflush(stdout);
      runs.push_back(std::move(run));
    }
  }

  // Measured summary per thread count.
  std::vector<Summary> summary;
  for (int p = 1; p <= max_threads; ++p) {
    std::vector<double> times, tails;
    for (const RunRecord& run : runs) {
      if (run.threads != p) continue;
      times.push_back(run.seconds);
      tails.push_back(run.tail_seconds());
    }
    Summary s;
    s.threads = p;
    s.seconds = median(times);
    s.tail = median(tails);
    summary.push_back(s);
  }
  for (Summary& s : summary) {
    s.speedup = summary.front().seconds / s.seconds;
    s.efficiency = s.speedup / s.threads;
    s.shapes_per_hour = jobs.size() * 3600.0 / s.seconds;
    s.serial_fraction = karp_flatt(s.speedup, s.threads);
  }
  const double serial_fraction = max_threads >= 2 ? summary.back().serial_fraction : 0.0;

  // Identical results: every run's digest of a shape equals the first run's.
  std::vector<std::string> identical(jobs.size(), "yes");
  for (std::size_t s = 0; s < jobs.size(); ++s) {
    for (const RunRecord& run : runs) {
      const std::string& digest = run.shapes[s].digest;
      if (digest.empty()) identical[s] = "no (failed)";
      else if (digest != runs.front().shapes[s].digest && identical[s] == "yes") identical[s] = "no";
    }
  }
  const bool all_identical = std::all_of(identical.begin(), identical.end(), [](const std::string& v) { return v == "yes"; });

  const std::vector<ShapeCost> costs = shape_costs(runs);
  const double t1 = summary.front().seconds;
  const std::vector<int> projected_cores = {16, 32, 64};
  const int full_copies = std::max(1, static_cast<int>(std::lround(double(manifest.entries.size()) / jobs.size())));

  // ---- files ---------------------------------------------------------------------------------
  const fs::path out(bench.output_dir);
  fs::create_directories(out);
  {
    std::ofstream csv(out / "scaling_runs.csv");
    csv << "order,threads,repeat,shapes_in_flight,seconds,shapes,shapes_done,last_shape_alone_seconds\n";
    for (const RunRecord& run : runs) {
      int done = 0;
      for (const ShapeRecord& s : run.shapes) done += s.status == "done";
      csv << run.order << "," << run.threads << "," << run.repeat << "," << (run.threads == 1 ? 1 : bench.shapes_in_flight)
          << "," << fixed(run.seconds, 3) << "," << run.shapes.size() << "," << done << ","
          << fixed(run.tail_seconds(), 3) << "\n";
    }
  }
  {
    std::ofstream csv(out / "scaling_summary.csv");
    csv << "kind,threads,median_seconds,speedup,efficiency,shapes_per_hour,karp_flatt_serial_fraction,"
           "amdahl_speedup,model_speedup,limit\n";
    for (const Summary& s : summary)
      csv << "measured," << s.threads << "," << fixed(s.seconds, 3) << "," << fixed(s.speedup, 4) << ","
          << fixed(s.efficiency, 4) << "," << fixed(s.shapes_per_hour, 1) << "," << fixed(s.serial_fraction, 4)
          << ",,,\n";
    for (int copies : {1, full_copies}) {
      for (int p : projected_cores) {
        const Projection pr = project_speedup(costs, t1, serial_fraction, p, bench.shapes_in_flight, copies);
        csv << (copies == 1 ? "projected_subset," : "projected_full_benchmark,") << p << ","
            << fixed(copies * t1 / pr.speedup, 3) << "," << fixed(pr.speedup, 4) << "," << fixed(pr.speedup / p, 4)
            << "," << fixed(copies * jobs.size() * 3600.0 / (copies * t1 / pr.speedup), 1) << ","
            << fixed(serial_fraction, 4) << "," << fixed(pr.amdahl, 4) << "," << fixed(pr.model, 4) << ","
            << pr.limit << "\n";
      }
    }
  }
  {
    std::ofstream csv(out / "shape_costs.csv");
    csv << "shape";
    for (int stage = 0; stage < rsym::kNumStages; ++stage) csv << "," << rsym::stage_name(stage) << "_seconds";
    csv << ",total_seconds,geodesic_blocks,slippage_blocks,waves,identical\n";
    for (std::size_t s = 0; s < costs.size(); ++s) {
      csv << costs[s].key;
      for (double v : costs[s].seconds) csv << "," << fixed(v, 3);
      csv << "," << fixed(costs[s].total(), 3) << "," << costs[s].geodesic_blocks << "," << costs[s].slippage_blocks
          << "," << costs[s].waves << "," << identical[s] << "\n";
    }
  }

  // Plot: measured speedup, ideal, and the projections, on 1, 2, 4, .., 64 cores.
  std::vector<double> x;
  for (int p = 1; p <= 64; p *= 2) x.push_back(p);
  for (int p = 3; p <= max_threads; ++p)
    if (std::find(x.begin(), x.end(), double(p)) == x.end()) x.push_back(p);
  std::sort(x.begin(), x.end());
  rsym::ChartSeries ideal{"ideal", {}}, measured{"measured", {}}, subset{"projected (subset)", {}},
      full{"projected (" + std::to_string(full_copies * jobs.size()) + " shapes)", {}},
      amdahl{"Amdahl, e = " + fixed(serial_fraction, 3), {}},
      wide{"projected (" + std::to_string(full_copies * jobs.size()) + " shapes, p in flight)", {}};
  for (double p : x) {
    const int cores = static_cast<int>(p);
    ideal.values.push_back(p);
    measured.values.push_back(cores <= max_threads ? summary[cores - 1].speedup : std::nan(""));
    subset.values.push_back(project_speedup(costs, t1, serial_fraction, cores, bench.shapes_in_flight, 1).speedup);
    full.values.push_back(project_speedup(costs, t1, serial_fraction, cores, bench.shapes_in_flight, full_copies).speedup);
    amdahl.values.push_back(project_speedup(costs, t1, serial_fraction, cores, bench.shapes_in_flight, 1).amdahl);
    wide.values.push_back(project_speedup(costs, t1, serial_fraction, cores, cores, full_copies).speedup);
  }
  rsym::ChartOptions chart;
  chart.title = "rsym batch speedup (" + std::to_string(jobs.size()) + " shapes, " +
                std::to_string(bench.shapes_in_flight) + " in flight)";
  chart.x_label = "cores";
  chart.y_label = "speedup";
  chart.y_min = 0;
  chart.y_max = 64;
  chart.y_ticks = 8;
  chart.label_decimals = 0;
  const rsym::RasterImage projected = rsym::line_chart(x, {ideal, amdahl, wide, full, subset, measured}, chart);
  // Left panel: the measured thread counts alone, where the 1..64 axis leaves them unreadable.
  std::vector<double> measured_x;
  rsym::ChartSeries measured_ideal{"ideal", {}}, measured_only{"measured (median)", {}};
  for (const Summary& s : summary) {
    measured_x.push_back(s.threads);
    measured_ideal.values.push_back(s.threads);
    measured_only.values.push_back(s.speedup);
  }
  if (measured_x.size() == 1) {  // a line chart needs an x range
    measured_x.push_back(2);
    measured_ideal.values.push_back(2);
    measured_only.values.push_back(std::nan(""));
  }
  rsym::ChartOptions left = chart;
  left.width = 640;
  left.title = "measured, 1.." + std::to_string(max_threads) + " threads";
  left.y_max = std::max(2, max_threads);
  left.y_ticks = 4;
  left.x_tick_step = 1;
  left.label_decimals = 1;
  const rsym::RasterImage near = rsym::line_chart(measured_x, {measured_ideal, measured_only}, left);
  rsym::RasterImage figure(near.width() + projected.width(), std::max(near.height(), projected.height()));
  rsym::draw_image(figure, near, 0, 0);
  rsym::draw_image(figure, projected, near.width(), 0);
  rsym::write_png((out / "scaling_speedup.png").string(), figure);

  // Report.
  std::ostringstream md;
  md << "# Batch scaling: " << jobs.size() << " shapes, 1.." << max_threads << " threads, " << bench.repeats
     << " repeats\n\n";
  md << "Produced by `bench_batch_scaling` (bench/bench_batch_scaling.cpp; docs/SCALING.md explains the "
        "measurement and the model). Shapes in flight: "
     << bench.shapes_in_flight << " at p >= 2, 1 at p = 1. Machine: "
     << tbb::info::default_concurrency() << " hardware threads.\n\n";
  md << "## Measured (median of " << bench.repeats << " runs)\n\n";
  md << "| threads | seconds | speedup | efficiency | shapes/hour | serial fraction (Karp-Flatt) | last shape alone (s) |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const Summary& s : summary)
    md << "| " << s.threads << " | " << fixed(s.seconds, 1) << " | " << fixed(s.speedup, 3) << " | "
       << fixed(s.efficiency, 3) << " | " << fixed(s.shapes_per_hour, 0) << " | " << fixed(s.serial_fraction, 4) << " | " << fixed(s.tail, 1) << " |\n";
  md << "\nRuns in order:";
  for (const RunRecord& run : runs) md << " " << run.threads << "t " << fixed(run.seconds, 1) << " s;";
  md << "\n\nResults identical at every thread count: **" << (all_identical ? "yes" : "no") << "**\n\n";
  md << "## Per shape: stage seconds at 1 thread (median), parallel widths, identical results\n\n| shape |";
  for (int stage = 0; stage < rsym::kNumStages; ++stage) md << " " << rsym::stage_name(stage) << " |";
  md << " total | geodesic blocks | slippage blocks | waves | identical |\n|---|";
  for (int stage = 0; stage <= rsym::kNumStages + 4; ++stage) md << "---|";
  md << "\n";
  double stage_sum = 0;
  for (std::size_t s = 0; s < costs.size(); ++s) {
    md << "| " << costs[s].key << " |";
    for (double v : costs[s].seconds) md << " " << fixed(v, 2) << " |";
    md << " " << fixed(costs[s].total(), 1) << " | " << costs[s].geodesic_blocks << " | " << costs[s].slippage_blocks
       << " | " << costs[s].waves << " | " << identical[s] << " |\n";
    stage_sum += costs[s].total();
  }
  md << "\nSum of stage seconds " << fixed(stage_sum, 1) << " s against the measured 1-thread batch time "
     << fixed(t1, 1) << " s.\n\n";
  md << "## Projection (model: docs/SCALING.md)\n\n";
  md << "| cores | batch | Amdahl (e = " << fixed(serial_fraction, 4) << ") | model | projected speedup | efficiency | binding limit |\n"
        "|---|---|---|---|---|---|---|\n";
  for (int copies : {1, full_copies}) {
    for (int p : projected_cores) {
      const Projection pr = project_speedup(costs, t1, serial_fraction, p, bench.shapes_in_flight, copies);
      const Projection wide = project_speedup(costs, t1, serial_fraction, p, p, copies);
      md << "| " << p << " | " << (copies == 1 ? "subset" : std::to_string(copies * jobs.size()) + " shapes") << " | "
         << fixed(pr.amdahl, 1) << " | " << fixed(pr.model, 1) << " | " << fixed(pr.speedup, 1) << " | "
         << fixed(pr.speedup / p, 2) << " | " << pr.limit << " (with " << p << " shapes in flight: "
         << fixed(wide.speedup, 1) << ", " << wide.limit << ") |\n";
    }
  }
  md << "\n![speedup](scaling_speedup.png)\n";
  std::ofstream(out / "scaling_report.md") << md.str();
  std::printf("%s", md.str().c_str());
  std::printf("bench_batch_scaling: wrote %s/{scaling_runs.csv,scaling_summary.csv,shape_costs.csv,"
              "scaling_speedup.png,scaling_report.md}\n", out.c_str());
  return all_identical ? 0 : 1;
}

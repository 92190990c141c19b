#include "engine/batch_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <vector>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/batch_results.h"
#include "engine/batch_summary.h"
#include "engine/cli_help.h"
#include "engine/dataset_manifest.h"
#include "engine/detect_graph.h"
#include "engine/detect_options.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "io/output_file.h"
#include "io/result_reader.h"
#include "io/sha256.h"

namespace rsym {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// "K/N" with 0 <= K < N; false when malformed.
bool parse_shard(const std::string& text, int& shard, int& num_shards) {
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &shard, &num_shards, &rest) != 2) return false;
  return num_shards >= 1 && shard >= 0 && shard < num_shards;
}

// Why the results file at `output` cannot be reused for this input and these parameters;
// empty when it can (docs/BATCH.md, "Resume").
std::string stale_reason(const std::string& output, const std::string& input, const DetectParameters& parameters) {
  std::error_code error;
  if (!fs::exists(output, error)) return "no results file";
  try {
    const std::vector<double> scales = parameters.scales();
    const ResultFileReader root(output);
    if (root.scale_count() != static_cast<int>(scales.size()))
      return "has " + std::to_string(root.scale_count()) + " scale(s), the run " + std::to_string(scales.size());
    for (int scale = 0; scale < root.scale_count(); ++scale) {
      const ResultHeader header = ResultFileReader(output, scale).header();
      if (header.rsym_version != RSYM_VERSION) return "written by rsym " + header.rsym_version;
      DetectParameters at_scale = parameters;  // each scale stores its own radius fraction
      at_scale.radius_fraction = scales[static_cast<std::size_t>(scale)];
      if (!same_parameters(header.parameters_json, at_scale)) return "parameters changed";
    }
    if (root.header().input_sha256 != sha256_file_hex(input)) return "input changed";
  } catch (const InvalidInputException& e) {
    return e.what();
  }
  return "";
}

// One selected manifest entry and what this run does with it.
struct PlannedShape {
  const ManifestEntry* entry = nullptr;
  SummaryContext context;
  ShapeJob job;             // input resolved against the data root, output RESULTS/set/shape.h5
  bool up_to_date = false;  // --resume and the results file matches: skipped
};

// Shapes done / total, what each shape in flight is doing (engine/progress.h), and an ETA from
// the measured rate; refreshed by a thread while the graph runs.
class BatchProgress {
 public:
  BatchProgress(const std::vector<ShapePtr>& shapes, bool enabled)
      : shapes_(shapes), closed_(shapes.size()), started_(shapes.size()), start_(Clock::now()),
        ticker_(enabled, [this] { return text(); }) {}

  void start() { ticker_.start(); }
  void stop() { ticker_.stop(); }

  void closed(std::size_t index, bool failed) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // A shape closed before the progress thread saw it start counts from the batch's start.
      const Clock::time_point started = started_[index].value_or(start_);
      closed_seconds_ += std::chrono::duration<double>(Clock::now() - started).count();
    }
    closed_[index] = true;
    ++num_closed_;
    if (failed) ++num_failed_;
  }
  // Prints a message line without garbling the live line.
  void message(const std::string& text) { ticker_.line().message(text); }

 private:
  std::string text() {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    const std::size_t total = shapes_.size(), done = num_closed_;
    std::string text = "rsym batch: " + std::to_string(done) + "/" + std::to_string(total) + " shapes";
    if (num_failed_) text += " (" + std::to_string(num_failed_.load()) + " failed)";
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string in_flight;
    std::vector<double> ages;
    int shown = 0, more = 0;
    for (std::size_t i = 0; i < total; ++i) {
      const ShapeProgress progress = shape_progress(*shapes_[i]);
      if (progress.stage < 0 || closed_[i]) continue;
      if (!started_[i]) started_[i] = now;
      ages.push_back(std::chrono::duration<double>(now - *started_[i]).count());
      if (shown++ < 3)
        in_flight += (in_flight.empty() ? "" : "; ") + shapes_[i]->job.name + " " + stage_progress_text(progress);
      else ++more;
    }
    const double mean_shape_seconds = done ? closed_seconds_ / static_cast<double>(done) : 0.0;
    if (const auto eta = batch_eta_seconds(total, done, elapsed, mean_shape_seconds, ages))
      text += ", ETA " + format_duration(*eta);
    text += ", elapsed " + format_duration(elapsed);
    // Last, as a terminal line is cut at the terminal's width.
    if (!in_flight.empty()) text += "; in flight: " + in_flight;
    if (more) text += " +" + std::to_string(more);
    return text;
  }

  const std::vector<ShapePtr>& shapes_;
  std::vector<std::atomic<bool>> closed_;
  std::atomic<std::size_t> num_closed_{0}, num_failed_{0};
  std::mutex mutex_;                                     // started_ and closed_seconds_
  std::vector<std::optional<Clock::time_point>> started_;  // when the progress thread first saw each shape run
  double closed_seconds_ = 0;                            // the closed shapes' run times, summed
  Clock::time_point start_;
  ProgressTicker ticker_;  // last: its thread reads the members above
};

// The summary this run starts from: the latest record of every shape it does not run, a
// record (kept, or re-created from the file) for every shape it skips, none for the shapes it
// runs. May clear up_to_date of a shape whose file cannot be summarized.
std::vector<SummaryLine> starting_summary(const std::string& summary_path, std::vector<PlannedShape>& plan) {
  std::map<std::string, PlannedShape*> planned;
  for (PlannedShape& shape : plan) planned[shape.entry->key()] = &shape;
  std::vector<SummaryLine> records;
  std::set<std::string> recorded;
  for (const SummaryLine& record : latest_record_per_shape(read_summary_file(summary_path))) {
    const auto it = planned.find(record.key.key());
    const bool reusable = record.key.status == status_name(ShapeStatus::kDone) ||
                          record.key.status == kStatusSkippedResume;
    if (it != planned.end() && !(it->second->up_to_date && reusable)) continue;
    records.push_back(record);
    recorded.insert(record.key.key());
  }
  for (PlannedShape& shape : plan) {
    if (!shape.up_to_date || recorded.count(shape.entry->key())) continue;
    try {
      const std::string json = summary_record_from_file(shape.job.output_path, shape.context);
      records.push_back({*parse_summary_key(json), json});
    } catch (const InvalidInputException&) {
      shape.up_to_date = false;
    }
  }
  return records;
}

}  // namespace

ShapeJob manifest_shape_job(const ManifestEntry& entry, const std::string& data_root,
                            const DetectParameters& base, const std::string& output_path,
                            const std::string& command_line) {
  ShapeJob job;
  job.name = entry.key();
  job.input = resolve_data_path(data_root, entry.mesh_path);
  job.output_path = output_path;
  job.command_line = command_line;
  job.parameters = entry_parameters(entry, base);
  return job;
}

void add_batch_command(CLI::App& app, BatchCommand& batch) {
  CLI::App* command = app.add_subcommand(
      "batch", "Analyse every shape of a dataset manifest into RESULTS/ (docs/BATCH.md)");
  command->add_option("manifest", batch.manifest_path, "dataset manifest (datasets.txt)")->required();
  command->add_option("-o,--output", batch.results_dir, "results directory")->required();
  command->add_option("--data-root", batch.data_root,
                      "directory the manifest's paths are relative to "
                      "(default: ../shared/datasets next to the manifest if present, else its directory)");
  command->add_flag("--resume", batch.resume,
                    "skip shapes whose results file matches the input hash, parameters and version");
  command->add_option("--shard", batch.shard,
                      "run only shapes i with i % N == K (K/N, 0 <= K < N; e.g. SLURM_ARRAY_TASK_ID/N); "
                      "writes summary.shard-K-of-N.ndjson and no index (see rsym merge)")
      ->check([](const std::string& text) {
        int k = 0, n = 0;
        return parse_shard(text, k, n) ? std::string() : "expected K/N with 0 <= K < N, got '" + text + "'";
      });
  command->add_option("--only", batch.only, "only shapes whose set/shape matches this glob, e.g. 'scape/*'");
  command->add_flag("-q,--quiet", batch.quiet, "no header, progress or final line");
  // After the shape parameters, so that --help lists them in detect's order, the performance
  // section (which these join) last.
  add_detect_parameter_options(*command, batch.parameters);
  command->add_option("--threads", batch.threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 4096))->capture_default_str()->group(kPerformanceGroup);
  command->add_option("--shapes-in-flight", batch.shapes_in_flight,
                      "shapes held in memory at once (their per-sample jobs share the cores)")
      ->check(CLI::Range(1, 64))->capture_default_str()->group(kPerformanceGroup);
  set_help_examples(*command,
                    {{"rsym batch datasets.txt -o RES --data-root ../shared/datasets", "every shape, 2 at a time"},
                     {"rsym batch datasets.txt -o RES --resume", "go on after a stop"},
                     {"rsym batch datasets.txt -o RES --only 'scape/*'", "one set"},
                     {"rsym batch datasets.txt -o RES --shard 0/4", "one of 4 array jobs; then rsym merge RES"}},
                    "The detect options set every shape's parameters; a manifest line can override them.\n"
                    "Then: rsym eval RES datasets.txt (docs/BATCH.md).");
  batch.command = command;
}

int run_batch_command(BatchCommand& batch, const std::string& command_line) {
  int shard = 0, num_shards = 0;
  if (!batch.shard.empty() && !parse_shard(batch.shard, shard, num_shards)) return kExitUsage;

  DatasetManifest manifest;
  try {
    manifest = read_dataset_manifest(batch.manifest_path);
  } catch (const ManifestException& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitInvalidInput;
  }
  const std::string data_root = batch.data_root.empty() ? manifest.default_data_root : batch.data_root;

  // Selection: --only first, then every N-th of what is left, so shards split the filtered list.
  std::vector<const ManifestEntry*> selected = select_manifest_entries(manifest, batch.only);
  if (selected.empty() && !batch.only.empty()) {
    std::fprintf(stderr, "rsym: error: %s: --only '%s' selects none of its %zu shapes\n", batch.manifest_path.c_str(),
                 batch.only.c_str(), manifest.entries.size());
    return kExitUsage;
  }
  if (num_shards > 0) {
    std::vector<const ManifestEntry*> mine;
    for (std::size_t i = 0; i < selected.size(); ++i)
      if (static_cast<int>(i % num_shards) == shard) mine.push_back(selected[i]);
    selected.swap(mine);
  }

  const fs::path results(batch.results_dir);
  const std::string summary_path = (results / summary_file_name(shard, num_shards)).string();
  std::vector<PlannedShape> plan;
  std::vector<std::string> redo_reasons;
  try {
    fs::create_directories(results);
    for (const ManifestEntry* entry : selected) {
      PlannedShape shape;
      shape.entry = entry;
      shape.context = {entry->set, entry->shape, entry->mesh_path, shape_output_relative(entry->set, entry->shape)};
      shape.job = manifest_shape_job(*entry, data_root, batch.parameters,
                                     (results / shape.context.output).string(), command_line);
      fs::create_directories(results / entry->set);
      check_output_is_not_input(shape.job.output_path, {shape.job.input});
      remove_stale_temporaries(shape.job.output_path);  // left by a killed run
      if (batch.resume) {
        const std::string reason = stale_reason(shape.job.output_path, shape.job.input, shape.job.parameters);
        shape.up_to_date = reason.empty();
        if (!shape.up_to_date && reason != "no results file") redo_reasons.push_back(entry->key() + ": " + reason);
      }
      plan.push_back(std::move(shape));
    }
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "rsym: error: %s: %s\n", e.path1().c_str(), e.code().message().c_str());
    return kExitOutputFailed;
  } catch (const InvalidInputException& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitInvalidInput;
  }

  std::unique_ptr<SummaryAppender> appender;
  try {
    write_summary_file(summary_path, starting_summary(summary_path, plan));
    appender = std::make_unique<SummaryAppender>(summary_path);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitOutputFailed;
  }

  std::vector<ShapePtr> shapes;
  std::vector<const PlannedShape*> planned_of_shape;
  std::map<const ShapeState*, std::size_t> index_of;
  for (const PlannedShape& planned : plan) {
    if (planned.up_to_date) continue;
    index_of[shapes.emplace_back(std::make_shared<ShapeState>(planned.job)).get()] = planned_of_shape.size();
    planned_of_shape.push_back(&planned);
  }
  const std::size_t skipped = plan.size() - shapes.size();

  const int parallelism = batch.threads > 0 ? batch.threads : tbb::info::default_concurrency();
  if (!batch.quiet) {
    std::printf("rsym %s: batch %s -> %s: %zu shapes selected", RSYM_VERSION, batch.manifest_path.c_str(),
                batch.results_dir.c_str(), plan.size());
    if (num_shards) std::printf(" (shard %d/%d)", shard, num_shards);
    std::printf(", %zu up to date, %zu to run; data root %s, threads %d, %d shapes in flight\n", skipped,
                shapes.size(), data_root.c_str(), parallelism, batch.shapes_in_flight);
    for (const std::string& reason : redo_reasons) std::printf("  redo %s\n", reason.c_str());
    std::fflush(stdout);
  }

  const std::atomic<bool>& interrupted = install_interrupt_handlers();
  tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism, parallelism);
  BatchProgress progress(shapes, !batch.quiet);
  std::map<std::string, int> status_counts;
  std::string append_error;

  DetectGraphOptions options;
  options.max_shapes_in_flight = batch.shapes_in_flight;
  options.interrupted = &interrupted;
  options.print_warnings = false;  // printed below, between progress updates
  options.release_closed_shapes = true;
  std::map<const ShapeState*, std::vector<std::string>> scale_counts;  // of the scales written so far
  options.on_scale_written = [&](const ShapeState& shape) { scale_counts[&shape].push_back(scale_counts_json(shape)); };
  options.on_shape_closed = [&](const ShapeState& shape) {
    const std::size_t index = index_of.at(&shape);
    const PlannedShape& planned = *planned_of_shape[index];
    const ShapeStatus status = shape.status();
    const bool failed = status != ShapeStatus::kDone;
    // A failed shape leaves no results file, not even an older one, so files match done records.
    if (failed) {
      std::error_code error;
      fs::remove(planned.job.output_path, error);
    }
    std::vector<std::string> counts;
    if (const auto it = scale_counts.find(&shape); it != scale_counts.end()) counts = std::move(it->second);
    scale_counts.erase(&shape);
    try {
      appender->append(summary_record_json(shape, planned.context, counts));
    } catch (const OutputException& e) {
      if (append_error.empty()) append_error = e.what();
    }
    ++status_counts[status_name(status)];
    progress.closed(index, failed);
    for (const std::string& warning : shape.warnings) progress.message("rsym: warning: " + warning);
    if (failed && status != ShapeStatus::kCancelled)
      progress.message("rsym: error: " + shape.job.name + " (" + status_name(status) + "): " + shape.error());
  };

  if (!shapes.empty()) {
    progress.start();
    run_detect_graph(shapes, options);
  }
  progress.stop();
  appender.reset();

  int links = -1;
  std::string index_error;
  if (num_shards == 0) {
    try {
      links = write_results_index(results.string(), read_summary_file(summary_path));
    } catch (const std::runtime_error& e) {
      index_error = e.what();
    }
  }

  const int done = status_counts["done"];
  const int failed = static_cast<int>(shapes.size()) - done;  // includes cancelled and never started
  if (!batch.quiet) {
    std::printf("rsym batch: %zu run: %d done", shapes.size(), done);
    for (const auto& [status, count] : status_counts)
      if (status != "done") std::printf(", %d %s", count, status.c_str());
    const int not_started = static_cast<int>(shapes.size()) -
                            std::accumulate(status_counts.begin(), status_counts.end(), 0,
                                            [](int sum, const auto& kv) { return sum + kv.second; });
    if (not_started) std::printf(", %d not started", not_started);
    std::printf("; %zu up to date; summary %s", skipped, summary_path.c_str());
    if (links >= 0) std::printf(", index %s (%d shapes)", (results / kIndexFileName).c_str(), links);
    std::printf("\n");
    std::fflush(stdout);
  }
  if (!append_error.empty()) std::fprintf(stderr, "rsym: error: %s\n", append_error.c_str());
  if (!index_error.empty()) std::fprintf(stderr, "rsym: error: %s\n", index_error.c_str());
  if (interrupted) {
    std::fprintf(stderr, "rsym: interrupted: finished shapes kept, shapes in flight removed\n");
    return kExitInterrupted;
  }
  if (!append_error.empty() || !index_error.empty()) return kExitOutputFailed;
  return failed > 0 ? kExitSomeShapesFailed : kExitSuccess;
}

}  // namespace rsym

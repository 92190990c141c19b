// Progress on stderr while shapes run: what each stage of a shape has done in its own unit of
// work (geodesic rows, slippage disks, candidates, samples grown against the growth budget,
// the SFE), as a live line on a terminal, or as a plain line every interval off a terminal
// (logs under SLURM or nohup), and a batch ETA from the measured rate.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "kernels/discrete_candidates.h"

namespace rsym {

struct ShapeState;

// The seconds between plain progress lines when stderr is not a terminal (detect and batch).
constexpr double kPlainProgressSeconds = 10.0;

// The live work counters of one shape that no other field holds while a stage runs, written by
// the graph's nodes as work finishes and read by the progress thread (hence atomics).
struct ShapeProgressCounters {
  std::atomic<long long> samples{0};          // S, once sampled
  std::atomic<long long> disks_done{0};       // slippage disks analysed
  std::atomic<long long> non_slippable{0};    // 0-slippable samples, the candidates' pool
  DiscreteCandidatesProgress candidates;      // the candidate search's step and its work
  std::atomic<long long> seeds{0};            // seeds after pruning
  std::atomic<long long> seeds_grown{0};      // seeds whose growth has finished
  std::atomic<long long> seeds_explained{0};  // seeds skipped: a kept map explains them
  std::atomic<long long> samples_grown{0};    // the grown regions' sizes so far (the budget's unit)
  std::atomic<long long> maps_kept{0};        // maps kept so far
  std::atomic<long long> regrowth_limit{0};   // kept maps the symmetry maps may regrow
  std::atomic<long long> regrowths_done{0};   // ... regrown so far (some are skipped: explained)
  std::atomic<long long> regrown_samples{0};  // the regrown maps' sizes so far
  std::atomic<bool> assembling{false};        // regrowth over: merging, measuring distortion
  std::atomic<long long> pairs{0};            // the pairs the embedding factors

  // Every count back to 0 (the next scale of a several-scale run).
  void reset() {
    for (std::atomic<long long>* count : {&samples, &disks_done, &non_slippable, &seeds, &seeds_grown, &seeds_explained,
                                          &samples_grown, &maps_kept, &regrowth_limit, &regrowths_done,
                                          &regrown_samples, &pairs, &candidates.done, &candidates.total})
      *count = 0;
    candidates.step = 0;
    assembling = false;
  }
};

// A snapshot of one shape's progress: what the progress line shows.
struct ShapeProgress {
  int stage = -1;  // Stage (engine/shape_state.h) last entered; -1: not started
  long long samples = 0, rows_done = 0, disks_done = 0, non_slippable = 0, seeds = 0, seeds_grown = 0,
            seeds_explained = 0, samples_grown = 0, max_grown_samples = 0, maps_kept = 0, pairs = 0;
  int candidate_step = 0;  // DiscreteCandidatesProgress::step
  long long candidate_done = 0, candidate_total = 0;
  long long regrowth_limit = 0, regrowths_done = 0, regrown_samples = 0;
  bool assembling = false;
  int scale = 0, scale_count = 1;  // the scale in progress, of a several-scale run
  double radius_fraction = 0;      // its r / R
};

// The snapshot of `shape` (safe while the graph runs: reads only atomics and the job).
ShapeProgress shape_progress(const ShapeState& shape);

// What the current stage has done, in its own unit, e.g. "geodesics 1200/5048 rows",
// "candidates: aligning 900/2400 kept pairs",
// "region_growing 12000/250000 samples grown, 40/864 seeds (10 explained), 30 maps kept",
// "symmetry_maps: 5/16 maps regrown (20000 samples), from 30 partial maps".
std::string stage_progress_text(const ShapeProgress& progress);

// "45s", "3m05s", "2h07m".
std::string format_duration(double seconds);

// The seconds a batch still needs: the work left over the measured rate. Work is counted in
// shapes; the rate is closed / elapsed (shapes per second of wall time, shapes in flight sharing
// the cores). A shape in flight has done its age over the mean time of a closed shape, at most
// 0.9 of a shape (one older than the mean is not finished). nullopt before the first shape
// closes (no rate yet) and once every shape has.
std::optional<double> batch_eta_seconds(std::size_t total, std::size_t closed, double elapsed_seconds,
                                        double mean_shape_seconds, const std::vector<double>& in_flight_ages);

class ProgressLine {
 public:
  // enabled: false silences it entirely (--quiet). Off a terminal it is silent unless
  // plain_interval_seconds > 0: then it prints a plain line at most once per interval, the
  // first one interval after construction (a short run prints none).
  explicit ProgressLine(bool enabled, double plain_interval_seconds = 0);
  // Shows `text`, at most a few times per second (terminal) or once per interval (plain),
  // unless force is set.
  void show(const std::string& text, bool force = false);
  // Clears the line so the next normal output starts at column 0.
  void clear();
  // Prints `text` as a line of its own without garbling the live line.
  void message(const std::string& text);
  bool on_terminal() const { return active_; }
  bool enabled() const { return active_ || plain_; }

 private:
  bool active_;  // live line on a terminal
  bool plain_;   // plain lines off a terminal
  std::chrono::steady_clock::duration plain_interval_;
  bool shown_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
};

// A thread that shows text() on a ProgressLine while work runs: every 250 ms on a terminal,
// every kPlainProgressSeconds off one. text() runs on that thread only.
class ProgressTicker {
 public:
  ProgressTicker(bool enabled, std::function<std::string()> text);
  ~ProgressTicker();
  void start();
  void stop();  // joins the thread and clears the line; safe to call twice
  ProgressLine& line() { return line_; }

 private:
  ProgressLine line_;
  std::function<std::string()> text_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace rsym

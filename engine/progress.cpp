#include "engine/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <sys/ioctl.h>
#include <unistd.h>

#include "engine/shape_state.h"

namespace rsym {

ShapeProgress shape_progress(const ShapeState& shape) {
  const ShapeProgressCounters& c = shape.progress;
  ShapeProgress p;
  p.stage = shape.current_stage;
  p.samples = c.samples;
  p.rows_done = shape.rows_done;
  p.disks_done = c.disks_done;
  p.non_slippable = c.non_slippable;
  p.seeds = c.seeds;
  p.seeds_grown = c.seeds_grown;
  p.seeds_explained = c.seeds_explained;
  p.samples_grown = c.samples_grown;
  p.max_grown_samples = shape.job.parameters.max_grown_samples;
  p.maps_kept = c.maps_kept;
  p.pairs = c.pairs;
  p.candidate_step = c.candidates.step;
  p.candidate_done = c.candidates.done;
  p.candidate_total = c.candidates.total;
  p.regrowth_limit = c.regrowth_limit;
  p.regrowths_done = c.regrowths_done;
  p.regrown_samples = c.regrown_samples;
  p.assembling = c.assembling;
  p.scale = shape.scale;
  p.scale_count = static_cast<int>(shape.job.parameters.scales().size());
  p.radius_fraction = p.scale_count > 1 ? shape.job.parameters.scales()[static_cast<std::size_t>(p.scale)] : 0.0;
  return p;
}

namespace {

std::string stage_text(const ShapeProgress& p) {
  const auto n = [](long long value) { return std::to_string(value); };
  switch (p.stage) {
    case kStageRead: return "reading the mesh";
    case kStagePrepare: return "preparing the mesh";
    case kStageSample: return "sampling";
    case kStageGeodesics: return "geodesics " + n(p.rows_done) + "/" + n(p.samples) + " rows";
    case kStageSlippage: return "slippage " + n(p.disks_done) + "/" + n(p.samples) + " disks";
    case kStageCandidates: {
      const std::string work = n(p.candidate_done) + "/" + n(p.candidate_total);
      switch (p.candidate_step) {
        case 1: return "candidates: describing " + work + " disks";
        case 2: return "candidates: matching " + work + " sources";
        case 3: return "candidates: aligning " + work + " kept pairs";
        default: return "candidates: choosing among " + n(p.non_slippable) + " non-slippable samples";
      }
    }
    case kStageRegionGrowing: {
      std::string text = "region_growing " + n(p.samples_grown);
      if (p.max_grown_samples > 0) text += "/" + n(p.max_grown_samples);
      text += " samples grown, " + n(p.seeds_grown) + "/" + n(p.seeds) + " seeds";
      if (p.seeds_explained > 0) text += " (" + n(p.seeds_explained) + " explained)";
      return text + ", " + n(p.maps_kept) + " maps kept";
    }
    case kStageSymmetryMaps: {
      const std::string from = " from " + n(p.maps_kept) + " partial maps";
      if (p.assembling) return "symmetry_maps: merging and measuring" + from;
      if (p.regrowth_limit == 0) return "symmetry_maps: merging" + from;
      return "symmetry_maps: " + n(p.regrowths_done) + "/" + n(p.regrowth_limit) + " maps regrown (" +
             n(p.regrown_samples) + " samples)," + from;
    }
    case kStageEmbedding: return "embedding " + n(p.pairs) + " pairs over " + n(p.samples) + " samples";
    case kStageWrite: return "writing";
    default: return "waiting";
  }
}

}  // namespace

std::string stage_progress_text(const ShapeProgress& p) {
  if (p.scale_count <= 1) return stage_text(p);
  char scale[64];
  std::snprintf(scale, sizeof scale, "scale %d/%d (r = %g R): ", p.scale + 1, p.scale_count, p.radius_fraction);
  return scale + stage_text(p);
}

std::string format_duration(double seconds) {
  char text[32];
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

std::optional<double> batch_eta_seconds(std::size_t total, std::size_t closed, double elapsed_seconds,
                                        double mean_shape_seconds, const std::vector<double>& in_flight_ages) {
  if (closed == 0 || closed >= total || !(elapsed_seconds > 0)) return std::nullopt;
  constexpr double kMostOfAShape = 0.9;
  double remaining = static_cast<double>(total - closed);
  if (mean_shape_seconds > 0)
    for (double age : in_flight_ages) remaining -= std::clamp(age / mean_shape_seconds, 0.0, kMostOfAShape);
  const double rate = static_cast<double>(closed) / elapsed_seconds;
  return std::max(0.0, remaining) / rate;
}

ProgressLine::ProgressLine(bool enabled, double plain_interval_seconds)
    : active_(enabled && isatty(STDERR_FILENO)),
      plain_(enabled && !active_ && plain_interval_seconds > 0),
      plain_interval_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(plain_interval_seconds))),
      shown_(plain_),
      last_(std::chrono::steady_clock::now()) {}

void ProgressLine::show(const std::string& text, bool force) {
  if (!active_ && !plain_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const auto interval = active_ ? std::chrono::milliseconds(200) : plain_interval_;
  if (!force && shown_ && now - last_ < interval) return;
  last_ = now;
  shown_ = true;
  if (active_) {
    // A line wider than the terminal would wrap, and \r would no longer return to its start.
    winsize size{};
    const bool known = ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 1;
    const std::string shown = known && text.size() >= size.ws_col ? text.substr(0, size.ws_col - 1) : text;
    std::fprintf(stderr, "\r\033[K%s", shown.c_str());
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
}

void ProgressLine::clear() {
  if (!active_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
  std::fflush(stderr);
}

void ProgressLine::message(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (active_ && shown_) {
    std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }
  std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

ProgressTicker::ProgressTicker(bool enabled, std::function<std::string()> text)
    : line_(enabled, kPlainProgressSeconds), text_(std::move(text)) {}

ProgressTicker::~ProgressTicker() { stop(); }

void ProgressTicker::start() {
  if (!line_.enabled()) return;
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      line_.show(text_());
      wake_.wait_for(lock, line_.on_terminal() ? std::chrono::milliseconds(250) : std::chrono::seconds(1));
    }
  });
}

void ProgressTicker::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  line_.clear();
}

}  // namespace rsym

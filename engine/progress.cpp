#include "engine/progress.h"

#include <cstdio>

#include <unistd.h>

namespace rsym {

ProgressLine::ProgressLine(bool enabled, double plain_interval_seconds)
    : active_(enabled && isatty(STDERR_FILENO)),
      plain_(enabled && !active_ && plain_interval_seconds > 0),
      plain_interval_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(plain_interval_seconds))) {}

void ProgressLine::show(const std::string& text, bool force) {
  if (!active_ && !plain_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const auto interval = active_ ? std::chrono::milliseconds(200) : plain_interval_;
  if (!force && shown_ && now - last_ < interval) return;
  last_ = now;
  shown_ = true;
  if (active_) std::fprintf(stderr, "\r\033[K%s", text.c_str());
  else std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::clear() {
  if (!active_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
  std::fflush(stderr);
}

}  // namespace rsym

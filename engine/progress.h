// A one-line progress display on a terminal (stderr). Off a terminal it is silent by default,
// so logs and CI output stay clean; a positive plain_interval_seconds makes it print plain
// lines instead, at most one per interval (batch runs under SLURM or nohup).
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace rsym {

class ProgressLine {
 public:
  // enabled: false silences it entirely (--quiet).
  explicit ProgressLine(bool enabled, double plain_interval_seconds = 0);
  // Shows `text`, at most a few times per second (terminal) or once per interval (plain),
  // unless force is set.
  void show(const std::string& text, bool force = false);
  // Clears the line so the next normal output starts at column 0.
  void clear();
  bool on_terminal() const { return active_; }

 private:
  bool active_;  // live line on a terminal
  bool plain_;   // plain lines off a terminal
  std::chrono::steady_clock::duration plain_interval_;
  bool shown_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace rsym

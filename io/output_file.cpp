#include "io/output_file.h"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "kernels/errors.h"

namespace rsym {
namespace {

// The registry of pending temporaries: fixed slots of plain character arrays, so that a signal
// handler can walk it without allocating or locking. A slot is free (0), being filled or
// emptied (1) or pending (2); only pending slots are read by the handler.
constexpr int kSlots = 32;
constexpr std::size_t kPathBytes = 4096;
struct Slot {
  std::atomic<int> state{0};
  std::atomic<long> order{0};
  char temporary[kPathBytes];
  char final_path[kPathBytes];
};
Slot g_slots[kSlots];
std::atomic<long> g_order{0};

bool fits(const std::string& s) { return s.size() < kPathBytes; }

void add_to_registry(const std::string& temporary, const std::string& final_path) {
  if (!fits(temporary) || !fits(final_path)) return;  // still written safely; only not signal-cleaned
  for (Slot& slot : g_slots) {
    int expected = 0;
    if (!slot.state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(slot.temporary, temporary.c_str(), temporary.size() + 1);
    std::memcpy(slot.final_path, final_path.c_str(), final_path.size() + 1);
    slot.order = ++g_order;
    slot.state = 2;
    return;
  }
}

void remove_from_registry(const std::string& temporary) {
  for (Slot& slot : g_slots) {
    int expected = 2;
    if (slot.state.load() != 2 || std::strcmp(slot.temporary, temporary.c_str()) != 0) continue;
    if (slot.state.compare_exchange_strong(expected, 1)) slot.state = 0;
    return;
  }
}

}  // namespace

std::string unique_temporary_path(const std::string& final_path) {
  static thread_local std::mt19937_64 generator{std::random_device{}() ^
                                                (static_cast<std::uint64_t>(::getpid()) << 32)};
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, ".tmp.%ld.%016llx", static_cast<long>(::getpid()),
                static_cast<unsigned long long>(generator()));
  return final_path + suffix;
}

std::string register_temporary(const std::string& final_path) {
  const std::string temporary = unique_temporary_path(final_path);
  add_to_registry(temporary, final_path);
  return temporary;
}

void commit_temporary(const std::string& temporary, const std::string& final_path) {
  if (std::rename(temporary.c_str(), final_path.c_str()) != 0) {
    const int e = errno;
    discard_temporary(temporary);
    throw OutputException(final_path + ": cannot rename " + temporary + " to it (" + std::strerror(e) + ")");
  }
  remove_from_registry(temporary);
}

void discard_temporary(const std::string& temporary) noexcept {
  ::unlink(temporary.c_str());
  remove_from_registry(temporary);
}

TemporaryOutput::TemporaryOutput(std::string final_path)
    : final_path_(std::move(final_path)), temporary_(register_temporary(final_path_)) {}

TemporaryOutput::~TemporaryOutput() {
  if (!done_) discard_temporary(temporary_);
}

void TemporaryOutput::commit() {
  done_ = true;
  commit_temporary(temporary_, final_path_);
}

void TemporaryOutput::discard() {
  done_ = true;
  discard_temporary(temporary_);
}

void remove_stale_temporaries(const std::string& final_path) {
  namespace fs = std::filesystem;
  const fs::path final_file(final_path);
  const std::string prefix = final_file.filename().string() + ".tmp.";
  const fs::path directory = final_file.has_parent_path() ? final_file.parent_path() : fs::path(".");
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name == prefix.substr(0, prefix.size() - 1)) {  // FINAL.tmp, the name older versions used
      fs::remove(entry.path(), error);
      continue;
    }
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) fs::remove(entry.path(), error);
  }
}

void remove_pending_temporaries() noexcept {
  for (Slot& slot : g_slots)
    if (slot.state.load() == 2) ::unlink(slot.temporary);
}

const char* pending_output_name() noexcept {
  const char* name = nullptr;
  long newest = 0;
  for (Slot& slot : g_slots)
    if (slot.state.load() == 2 && slot.order.load() > newest) {
      newest = slot.order.load();
      name = slot.final_path;
    }
  return name;
}

void check_output_is_not_input(const std::string& output, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  struct stat out_stat {};
  const bool output_exists = ::stat(output.c_str(), &out_stat) == 0;
  std::error_code error;
  const fs::path out_resolved = fs::weakly_canonical(output, error);
  for (const std::string& input : inputs) {
    struct stat in_stat {};
    if (::stat(input.c_str(), &in_stat) != 0) continue;
    bool same = output_exists && in_stat.st_dev == out_stat.st_dev && in_stat.st_ino == out_stat.st_ino;
    std::error_code in_error;
    const fs::path in_resolved = fs::weakly_canonical(input, in_error);
    if (!error && !in_error && in_resolved == out_resolved) same = true;
    if (same) throw InvalidInputException(output + ": the output is the same file as the input " + input);
  }
}

}  // namespace rsym

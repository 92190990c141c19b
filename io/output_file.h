// Every final file rsym writes (results files, index.h5, summaries, reports, PNG, PLY) goes
// through this helper: it is written under a temporary name unique to the process and the
// file, FINAL.tmp.<pid>.<random hex>, in FINAL's directory (so the rename is atomic on the
// same file system), and renamed to FINAL only when complete. Two runs writing the same FINAL
// therefore never share a temporary; the later rename wins and each FINAL is whole.
//
// Temporaries not yet committed are kept in a process-wide registry that a signal handler can
// empty (remove_pending_temporaries, async-signal-safe), so a command killed by SIGINT,
// SIGTERM or SIGHUP leaves no temporary behind (engine/interrupt.h).
#pragma once

#include <string>
#include <vector>

namespace rsym {

// A fresh temporary name for final_path (not created): final_path + ".tmp.<pid>.<16 hex>".
std::string unique_temporary_path(const std::string& final_path);

// Low-level steps, for writers that manage their own file handle (io/hdf5_writer.cpp):
// register_temporary picks the name and registers it; commit_temporary renames it to
// final_path (throws OutputException naming final_path, removing the temporary);
// discard_temporary removes it. Both unregister it.
std::string register_temporary(const std::string& final_path);
void commit_temporary(const std::string& temporary, const std::string& final_path);
void discard_temporary(const std::string& temporary) noexcept;

// RAII form: picks and registers the temporary; the destructor removes it unless commit()ed.
class TemporaryOutput {
 public:
  explicit TemporaryOutput(std::string final_path);
  ~TemporaryOutput();
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;

  const std::string& path() const { return temporary_; }  // the file to write
  const std::string& final_path() const { return final_path_; }
  void commit();   // renames path() to final_path(); throws OutputException
  void discard();  // removes path()

 private:
  std::string final_path_;
  std::string temporary_;
  bool done_ = false;
};

// Removes the temporaries of final_path left by runs that were killed (SIGKILL, power loss):
// FINAL.tmp.<pid>.* whose process no longer exists, and a plain FINAL.tmp. Temporaries of live runs are kept.
void remove_stale_temporaries(const std::string& final_path);

// Async-signal-safe: removes every registered temporary not yet committed or discarded.
void remove_pending_temporaries() noexcept;
// Async-signal-safe: the final path of the most recently registered pending temporary, or
// nullptr if none (for the "interrupted" message).
const char* pending_output_name() noexcept;

// Throws InvalidInputException "OUTPUT: is the same file as the input INPUT" when `output`
// names the same file as one of `inputs` (same device and inode, or the same resolved path).
// Inputs that do not exist as files (builtin:NAME) are ignored.
void check_output_is_not_input(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace rsym

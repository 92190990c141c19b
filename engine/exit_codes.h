// Exit codes of the rsym command line (documented in the README; batch and merge in docs/BATCH.md).
#pragma once

namespace rsym {

enum ExitCode : int {
  kExitSuccess = 0,
  kExitUsage = 2,         // bad command line (CLI11 parse errors, out-of-range options)
  kExitInvalidInput = 3,  // an input mesh or results file cannot be used; nothing written
  kExitOutputFailed = 4,  // results could not be written (permissions, disk full)
  kExitSolverFailed = 5,  // a numerical stage failed on valid input
  kExitSomeShapesFailed = 6,  // rsym batch / merge: finished, but not every shape is done
  kExitInterrupted = 130  // SIGINT/SIGTERM: partial output removed
};

}  // namespace rsym

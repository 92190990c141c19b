// How the results-file sub-commands (reclassify, export, render) turn typed exceptions into
// the documented exit codes (engine/exit_codes.h): one line "rsym: error: MESSAGE" on stderr.
#pragma once

#include <cstdio>
#include <exception>

#include "engine/exit_codes.h"
#include "kernels/errors.h"

namespace rsym {

// Runs body() (which returns an exit code) and maps InvalidInputException to 3,
// OutputException to 4 and any other exception to 5, printing the message.
template <class Body>
int run_reporting_errors(Body&& body) {
  try {
    return body();
  } catch (const InvalidInputException& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitInvalidInput;
  } catch (const OutputException& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitOutputFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rsym: error: %s\n", e.what());
    return kExitSolverFailed;
  }
}

}  // namespace rsym

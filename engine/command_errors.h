// How the sub-commands turn rsym's typed exceptions into one stderr line and an exit code.
#pragma once

#include <cstdio>
#include <exception>

#include "engine/exit_codes.h"
#include "kernels/errors.h"

namespace rsym {

// Runs body() (returning an exit code); an exception is printed as "rsym: error: MESSAGE" and
// mapped: InvalidInputException -> 3, OutputException -> 4, anything else -> 5.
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

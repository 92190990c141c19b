// The message a typed exception carries, for tests that compare it with the expected text.
#pragma once

#include <string>

#include "kernels/errors.h"

namespace rsym::testing {

// The message of the InvalidInputException `body()` throws ("" if it does not throw).
template <class Body>
std::string invalid_input_message(Body&& body) {
  try {
    body();
  } catch (const InvalidInputException& e) {
    return e.what();
  }
  return "";
}

}  // namespace rsym::testing

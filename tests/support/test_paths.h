// Where the tests find the repository and the rsym binary of this build.
#pragma once

namespace rsym_test {

// Absolute path of the repository root (the CMake source directory).
const char* source_dir();
// Absolute path of the rsym executable built beside the tests.
const char* rsym_binary_path();

}  // namespace rsym_test

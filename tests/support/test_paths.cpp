// The two paths are compiled into this file alone (tests/CMakeLists.txt defines them for it),
// so that no other test source depends on where the checkout lies: their compiler-cache
// entries stay valid for another checkout and for the Dockerfile's build stage.
#include "tests/support/test_paths.h"

namespace rsym_test {

const char* source_dir() { return RSYM_SOURCE_DIR; }
const char* rsym_binary_path() { return RSYM_BINARY; }

}  // namespace rsym_test

// libFuzzer entry point of fuzz_result_reader (what it reads: tests/fuzz/fuzz_inputs.h).
#include <hdf5.h>

#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rsym::fuzz::run_target("fuzz_result_reader", {reinterpret_cast<const char*>(data), size});
  // libhdf5 keeps freed blocks on its own free lists, so every input would end with more
  // mallocs than frees and libFuzzer would run a whole leak scan after it. Emptying the lists
  // leaves in memory only what is really still allocated.
  H5garbage_collect();
  return 0;
}

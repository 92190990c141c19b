// libFuzzer entry point of fuzz_stl_binary (what it reads: tests/fuzz/fuzz_inputs.h).
#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rsym::fuzz::run_target("fuzz_stl_binary", {reinterpret_cast<const char*>(data), size});
  return 0;
}

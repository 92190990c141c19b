// Replays the inputs the fuzz targets found problems with (tests/fuzz/regressions/<target>/,
// one file per finding; docs/FUZZING.md) through the same function the target runs
// (tests/fuzz/fuzz_inputs.h). Each must now be read or rejected with InvalidInputException;
// under tools/run-sanitizers.sh any memory error or undefined behaviour also fails here.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/fuzz/fuzz_inputs.h"
#include "tests/support/test_paths.h"

namespace fs = std::filesystem;

TEST_CASE("inputs found by the fuzz targets are read or rejected cleanly", "[io][fuzz]") {
  const fs::path root = fs::path(rsym_test::source_dir()) / "tests" / "fuzz" / "regressions";
  std::vector<fs::path> inputs;
  for (const auto& target : fs::directory_iterator(root)) {
    if (!target.is_directory()) continue;
    for (const auto& input : fs::directory_iterator(target.path())) inputs.push_back(input.path());
  }
  std::sort(inputs.begin(), inputs.end());
  REQUIRE(!inputs.empty());
  for (const fs::path& input : inputs) {
    const std::string target = input.parent_path().filename().string();
    std::ifstream in(input, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(target << "/" << input.filename().string());
    bool known = false;
    REQUIRE_NOTHROW(known = rsym::fuzz::run_target(target, data));
    CHECK(known);
  }
}

TEST_CASE("a results file whose dataspace claims more values than its storage can hold is rejected",
          "[io][fuzz]") {
  // /samples/boundary_distance of a 13.7 kB file claims 42,949,672,964 floats (160 GiB) over
  // the 16 bytes it stores.
  const std::string path = std::string(rsym_test::source_dir()) + "/tests/fuzz/regressions/fuzz_result_reader/huge-dataspace.hdf5";
  const rsym::ResultFileReader reader(path);
  CHECK_THROWS_WITH(reader.samples(), Catch::Contains("/samples/boundary_distance declares 42949672964 values") &&
                                          Catch::Contains("more than its 16 stored bytes can hold"));
}

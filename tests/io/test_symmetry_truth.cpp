// Ground-truth symmetry files of the benchmark sets (io/symmetry_truth.h), written here in the
// layouts of the data root's sets: pairs, orbits, fixed points, and one-line errors naming
// the file and line.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "io/symmetry_truth.h"
#include "kernels/errors.h"
#include "tests/support/error_messages.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

std::string write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

bool contains(const std::vector<std::array<int, 2>>& pairs, int a, int b) {
  return std::find(pairs.begin(), pairs.end(), std::array<int, 2>{a, b}) != pairs.end();
}

}  // namespace

TEST_CASE("tosca-sym: 1-based id lists paired line by line", "[symmetry_truth]") {
  const fs::path dir = fresh_directory("truth-tosca");
  const std::string vts = write_file(dir, "cat.vts", "1\n2\n5\n3\n");
  const std::string sym = write_file(dir, "cat.sym.vts", "2\n1\n5\n4\n\n");
  const SymmetryTruth truth = read_symmetry_truth("tosca-sym", {vts, sym}, 5);
  CHECK(truth.pairs == std::vector<std::array<int, 2>>{{0, 1}, {1, 0}, {2, 3}});
  CHECK(truth.fixed_points == 1);  // 5 -> 5

  const std::string message = invalid_input_message([&] { read_symmetry_truth("tosca-sym", {vts, sym}, 4); });
  CHECK(message == vts + ":3: 1-based vertex id 5 out of range [1, 4]");
  const std::string shorter = write_file(dir, "short.sym.vts", "2\n1\n");
  CHECK(invalid_input_message([&] { read_symmetry_truth("tosca-sym", {vts, shorter}, 5); })
            .find("2 vertex ids, but") != std::string::npos);
  const std::string words = write_file(dir, "words.vts", "1\nfour\n");
  CHECK(invalid_input_message([&] { read_symmetry_truth("tosca-sym", {words, sym}, 5); }) ==
        words + ":2: 'four' is not a 1-based vertex id");
  CHECK(invalid_input_message([&] { read_symmetry_truth("tosca-sym", {(dir / "none.vts").string(), sym}, 5); })
            .find("none.vts: cannot open") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("landmark-orbits: ordered pairs within each orbit, axis landmarks ignored", "[symmetry_truth]") {
  const fs::path dir = fresh_directory("truth-orbits");
  // 18 landmarks like the octopus: two 8-orbits, then the axis (0 and 17). Landmark k sits
  // at vertex 100 + k; coordinates follow the id as in Corrs/<id>.vts.
  std::string landmarks;
  for (int k = 0; k < 18; ++k) landmarks += "  " + std::to_string(100 + k) + "   0.1 -0.2 0.3\n";
  const std::string vts = write_file(dir, "121.vts", landmarks);
  const std::string info = write_file(dir, "7.sym.info",
                                      "1 3 5 7 9 11 13 15 \n2 4 6 8 10 12 14 16\n\n0\n17 \n\n");
  const SymmetryTruth truth = read_symmetry_truth("landmark-orbits", {vts, info}, 200);
  CHECK(truth.pairs.size() == 2 * 56);
  CHECK(truth.fixed_points == 0);
  CHECK(contains(truth.pairs, 101, 115));
  CHECK(contains(truth.pairs, 115, 101));
  CHECK(contains(truth.pairs, 102, 116));
  CHECK_FALSE(contains(truth.pairs, 101, 102));  // different orbits
  CHECK_FALSE(contains(truth.pairs, 100, 117));  // axis landmarks

  // A bilateral file with a leading blank line and text after the axis block (as the spring's).
  const std::string pairs = write_file(dir, "1.sym.info", "\n0 1\n2 3 \n\n4\n0: one end\n");
  const SymmetryTruth bilateral = read_symmetry_truth("landmark-orbits", {vts, pairs}, 200);
  CHECK(bilateral.pairs == std::vector<std::array<int, 2>>{{100, 101}, {101, 100}, {102, 103}, {103, 102}});

  const std::string bad_index = write_file(dir, "bad.sym.info", "0 1\n2 18\n");
  CHECK(invalid_input_message([&] { read_symmetry_truth("landmark-orbits", {vts, bad_index}, 200); }) ==
        bad_index + ":2: landmark index 18 out of range [0, 17]");
  CHECK(invalid_input_message([&] { read_symmetry_truth("landmark-orbits", {vts, info}, 110); }) ==
        vts + ":11: 0-based vertex id 110 out of range [0, 109]");
  const std::string empty = write_file(dir, "empty.sym.info", "\n\n");
  CHECK(invalid_input_message([&] { read_symmetry_truth("landmark-orbits", {vts, empty}, 200); }) ==
        empty + ": no orbit lines");
  fs::remove_all(dir);
}

TEST_CASE("involution: one entry per vertex in %e format, fixed points counted", "[symmetry_truth]") {
  const fs::path dir = fresh_directory("truth-involution");
  const std::string sym = write_file(dir, "sym.txt", "   2.0000000e+00   1.0000000e+00   3.0000000e+00   5.0000000e+00   4.0000000e+00\n");
  const SymmetryTruth truth = read_symmetry_truth("involution", {sym}, 5);
  CHECK(truth.pairs == std::vector<std::array<int, 2>>{{0, 1}, {1, 0}, {3, 4}, {4, 3}});
  CHECK(truth.fixed_points == 1);
  CHECK(invalid_input_message([&] { read_symmetry_truth("involution", {sym}, 6); }) ==
        sym + ": 5 entries, but the mesh has 6 vertices");
  CHECK(invalid_input_message([&] { read_symmetry_truth("involution", {sym}, 4); }) ==
        sym + ":1: 1-based vertex id 5.0000000e+00 out of range [1, 4]");
  const std::string fractional = write_file(dir, "frac.txt", "2\n1.5\n");
  CHECK(invalid_input_message([&] { read_symmetry_truth("involution", {fractional}, 2); }) ==
        fractional + ":2: '1.5' is not a 1-based vertex id");
  CHECK(invalid_input_message([&] { read_symmetry_truth("involution", {sym, sym}, 5); }) ==
        "truth format involution takes 1 file(s), got 2");
  CHECK(invalid_input_message([&] { read_symmetry_truth("mirror", {sym}, 5); })
            .find("unknown truth format 'mirror'") == 0);
  CHECK(symmetry_truth_file_count("tosca-sym") == 2);
  CHECK(symmetry_truth_file_count("x") == 0);
  fs::remove_all(dir);
}

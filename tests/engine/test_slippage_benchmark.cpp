// The paper's slippage outcomes on the benchmark meshes at the defaults (Section 3.3, Figs. 2
// and 3), through `rsym detect --max-candidates 0` and the one result reader. Skipped without
// ../shared/datasets. Hidden from the default run ([.benchmark]): CI runs them as their own step
// (.ci/run), since the 16 octopus meshes take minutes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/dataset_manifest.h"
#include "io/result_reader.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/local_geodesics.h"
#include "kernels/slippage_analysis.h"
#include "tests/support/run_command.h"
#include "tests/support/test_paths.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

std::string data_root() { return default_data_root(std::string(rsym_test::source_dir()) + "/datasets.txt"); }

bool have(const std::string& relative) { return fs::exists(resolve_data_path(data_root(), relative)); }

// Runs the slippage stages of `rsym detect` on a benchmark mesh and returns the results path.
fs::path detect_slippage(const std::string& relative, const fs::path& dir, const std::string& name,
                         const std::string& options = "") {
  const fs::path out = dir / (name + ".h5");
  const CommandResult run = run_command(rsym_binary() + " detect " + resolve_data_path(data_root(), relative) +
                                            " -o " + out.string() + " --max-candidates 0 -q " + options,
                                        dir / name);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  return out;
}

double fraction_of_class(const std::vector<std::uint8_t>& classes, int t) {
  return static_cast<double>(std::count(classes.begin(), classes.end(), t)) / classes.size();
}

// The Kim et al. landmarks 2, 4, ..., 16 (0-based lines of Corrs/<id>.vts) are the octopus's
// eight tentacle tips; each line is "input_vertex x y z".
std::vector<int> tentacle_tips(const std::string& vts) {
  std::ifstream in(vts);
  std::vector<int> landmarks;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    int vertex;
    if (fields >> vertex) landmarks.push_back(vertex);
  }
  REQUIRE(landmarks.size() >= 17);
  std::vector<int> tips;
  for (int k = 2; k <= 16; k += 2) tips.push_back(landmarks[k]);
  return tips;
}

struct OctopusOutcome {
  double zero_fraction = 0;      // 0-slippable samples / samples
  double near_tip_fraction = 0;  // of the 0-slippable samples, those within 3 r of a tip
  int tips_found = 0;            // tips with a 0-slippable sample within r
  bool meets() const { return tips_found == 8 && near_tip_fraction >= 0.5 && zero_fraction <= 0.25; }
};

OctopusOutcome octopus_outcome(const fs::path& results, const std::vector<int>& tip_input_vertices) {
  const ResultFileReader file(results.string());
  const ResultMesh& mesh = file.mesh();
  const std::vector<int>& sample_vertex = file.samples().vertex;
  const std::vector<std::uint8_t>& classes = file.slippage().slippability;
  const double r = file.slippage().radius;
  const HalfedgeMesh halfedge(mesh.mesh);
  LocalGeodesicSolver solver(halfedge);
  std::vector<double> tip_distance(sample_vertex.size(), 1e300);
  OctopusOutcome outcome;
  for (int input_vertex : tip_input_vertices) {
    solver.solve(mesh.nearest_processed_vertex.at(input_vertex), 3 * r);
    bool found = false;
    for (std::size_t s = 0; s < sample_vertex.size(); ++s) {
      const double d = solver.distance(sample_vertex[s]);
      tip_distance[s] = std::min(tip_distance[s], d);
      if (classes[s] == 0 && d <= r) found = true;
    }
    outcome.tips_found += found;
  }
  long zero = 0, near = 0;
  for (std::size_t s = 0; s < classes.size(); ++s) {
    if (classes[s] != 0) continue;
    ++zero;
    near += tip_distance[s] <= 3 * r;
  }
  outcome.zero_fraction = static_cast<double>(zero) / classes.size();
  outcome.near_tip_fraction = zero ? static_cast<double>(near) / zero : 0;
  return outcome;
}

}  // namespace

// Fig. 3: on the octopus only the points near the tentacle tips are non-slippable. The measured
// count of meshes that meet all three criteria is in docs/SLIPPAGE.md; the bar here is that count.
TEST_CASE("octopus class at the defaults: 0-slippable samples at the tentacle tips", "[.benchmark][slippage]") {
  if (!have("watertight/Meshes/121.off")) {
    WARN("no benchmark data under " << data_root() << ": skipped");
    return;
  }
  const fs::path dir = fresh_directory("octopus-slippage");
  int meeting = 0;
  for (int id = 121; id <= 136; ++id) {
    const std::string name = std::to_string(id);
    const fs::path results = detect_slippage("watertight/Meshes/" + name + ".off", dir, name);
    const OctopusOutcome o =
        octopus_outcome(results, tentacle_tips(resolve_data_path(data_root(), "watertight/Corrs/" + name + ".vts")));
    std::printf("octopus %d: %.1f %% 0-slippable, %.0f %% of them within 3 r of a tip, %d/8 tips%s\n", id,
                100 * o.zero_fraction, 100 * o.near_tip_fraction, o.tips_found, o.meets() ? "" : " (not met)");
    meeting += o.meets();
    fs::remove(results);
  }
  std::printf("octopus class: %d of 16 meshes meet all three criteria\n", meeting);
  CHECK(meeting >= 10);
}

// Fig. 3 (three tolerances) and Fig. 2 (three scales) on octopus 121 and TOSCA cat0.
TEST_CASE("smaller tolerances and larger r make fewer samples slippable", "[.benchmark][slippage]") {
  if (!have("watertight/Meshes/121.off") || !have("tosca_isometric/vtx_5k/cat0.off")) {
    WARN("no benchmark data under " << data_root() << ": skipped");
    return;
  }
  const fs::path dir = fresh_directory("slippage-scales");
  for (const std::string mesh : {"watertight/Meshes/121.off", "tosca_isometric/vtx_5k/cat0.off"}) {
    INFO(mesh);
    std::array<double, 3> zero_at_scale{};
    const std::array<const char*, 3> scales = {"0.1", "0.2", "0.3"};
    // One run of the three scales (each is the run at that r alone).
    const fs::path results = detect_slippage(mesh, dir, "scales", "--radius-fraction 0.1,0.2,0.3");
    for (int k = 0; k < 3; ++k) {
      const ResultFileReader file(results.string(), k);
      const ResultSlippage& slippage = file.slippage();
      zero_at_scale[k] = fraction_of_class(slippage.slippability, 0);
      if (k == 0) {
        // Fig. 3: 10x and 100x smaller tolerances only add 0-slippable samples, and add some.
        REQUIRE(slippage.threshold.has_value());
        double previous = zero_at_scale[0];
        std::vector<std::uint8_t> before = slippage.slippability;
        for (double divisor : {10.0, 100.0}) {
          const std::vector<std::uint8_t> now = classify_slippability(slippage.eigenvalues, *slippage.threshold / divisor);
          for (std::size_t s = 0; s < now.size(); ++s) CHECK(now[s] <= before[s]);
          const double zero = fraction_of_class(now, 0);
          std::printf("%s: T / %.0f: %.1f %% 0-slippable\n", mesh.c_str(), divisor, 100 * zero);
          CHECK(zero > previous);
          previous = zero;
          before = now;
        }
      }
      std::printf("%s at %s R: %.1f %% 0-slippable (threshold %.3g)\n", mesh.c_str(), scales[k],
                  100 * zero_at_scale[k], slippage.threshold.value_or(-1));
    }
    // Fig. 2: points become less slippable as r grows.
    CHECK(zero_at_scale[1] >= zero_at_scale[0]);
    CHECK(zero_at_scale[2] >= zero_at_scale[0]);
  }
}

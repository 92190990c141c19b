// The dataset manifest parser (engine/dataset_manifest.h) and the per-shape parameter
// overrides (engine/detect_options.h): columns, truth files, overrides by the to_json() names,
// line numbers, the data-root default, and the repository's own datasets.txt.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/dataset_manifest.h"
#include "engine/detect_options.h"
#include "tests/support/run_command.h"
#include "tests/support/test_paths.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

TEST_CASE("manifest entries keep every column, overrides apply by their to_json() names", "[engine][manifest]") {
  const fs::path dir = fresh_directory("manifest-parse");
  const fs::path path = dir / "datasets.txt";
  std::ofstream(path) << "# comment line\n"
                         "\n"
                         "tosca cat0 tosca/cat0.off tosca-sym tosca/cat0.vts,tosca/cat0.sym.vts  # trailing\n"
                         "   scape mesh000\t/abs/mesh000.off - - radius_fraction=0.08 seed=3 max_faces=5000\n";
  const DatasetManifest manifest = read_dataset_manifest(path.string());
  REQUIRE(manifest.entries.size() == 2);
  const ManifestEntry& cat = manifest.entries[0];
  CHECK(cat.key() == "tosca/cat0");
  CHECK(cat.mesh_path == "tosca/cat0.off");
  CHECK(cat.truth_format == "tosca-sym");
  CHECK(cat.truth_files == std::vector<std::string>{"tosca/cat0.vts", "tosca/cat0.sym.vts"});
  CHECK(cat.overrides.empty());
  CHECK(cat.line == 3);
  const ManifestEntry& scape = manifest.entries[1];
  CHECK(scape.line == 4);
  CHECK(scape.truth_format.empty());
  CHECK(scape.truth_files.empty());
  REQUIRE(scape.overrides.size() == 3);

  DetectParameters base;
  base.spacing_fraction = 0.2;  // a command-line default the overrides leave alone
  const DetectParameters p = entry_parameters(scape, base);
  CHECK(p.radius_fraction == 0.08);
  CHECK(p.seed == 3);
  CHECK(p.max_faces == 5000);
  CHECK(p.spacing_fraction == 0.2);

  // The data root: the manifest's directory without ../shared/datasets, absolute paths kept.
  CHECK(manifest.default_data_root == dir.string());
  CHECK(resolve_data_path("/root", "a/b.off") == "/root/a/b.off");
  CHECK(resolve_data_path("/root", "/abs/mesh000.off") == "/abs/mesh000.off");
  fs::create_directories(dir / "inner");
  fs::create_directories(dir / "shared" / "datasets");
  CHECK(default_data_root((dir / "inner" / "datasets.txt").string()) == (dir / "shared" / "datasets").string());
}

TEST_CASE("select_manifest_entries keeps file order and matches the glob on set/shape", "[engine][manifest]") {
  const fs::path dir = fresh_directory("manifest-select");
  const fs::path path = dir / "datasets.txt";
  std::ofstream(path) << "scape mesh001 a.off - -\n"
                         "tosca cat0 b.off - -\n"
                         "scape mesh000 c.off - -\n";
  const DatasetManifest manifest = read_dataset_manifest(path.string());
  const auto keys = [](const std::vector<const ManifestEntry*>& entries) {
    std::vector<std::string> out;
    for (const ManifestEntry* e : entries) out.push_back(e->key());
    return out;
  };
  CHECK(keys(select_manifest_entries(manifest, "")) ==
        std::vector<std::string>{"scape/mesh001", "tosca/cat0", "scape/mesh000"});
  CHECK(keys(select_manifest_entries(manifest, "scape/*")) ==
        std::vector<std::string>{"scape/mesh001", "scape/mesh000"});
  CHECK(keys(select_manifest_entries(manifest, "*/cat?")) == std::vector<std::string>{"tosca/cat0"});
  CHECK(select_manifest_entries(manifest, "kids/*").empty());
}

TEST_CASE("every overridable parameter is named as in to_json() and changes its value", "[engine][manifest]") {
  const std::string defaults = DetectParameters().to_json();
  for (const std::string& name : overridable_parameter_names()) {
    INFO(name);
    CHECK(defaults.find("\"" + name + "\": ") != std::string::npos);
    DetectParameters p;
    try {
      // Real parameters: 0.5, or 0.25 where 0.5 is the default.
      apply_parameter_override(p, name, "0.5");
      if (p.to_json() == defaults) apply_parameter_override(p, name, "0.25");
    } catch (const std::invalid_argument&) {
      apply_parameter_override(p, name, "500");  // integer parameters
    }
    CHECK(p.to_json() != defaults);
  }
  DetectParameters p;
  CHECK_THROWS_WITH(apply_parameter_override(p, "R", "1"), Catch::Contains("unknown parameter 'R'"));
  CHECK_THROWS_WITH(apply_parameter_override(p, "seed", "-1"), Catch::Contains("seed=-1: not a non-negative integer"));
  // strtoull skips spaces and wraps " -1" and "+1" silently: only digits are a seed.
  for (const char* bad : {" -1", "+1", " 7"}) CHECK_THROWS_AS(apply_parameter_override(p, "seed", bad), std::invalid_argument);
  CHECK(p.seed == DetectParameters().seed);
  // NaN and infinities are refused for every real parameter.
  for (const DetectParameterField& field : detect_parameter_table())
    if (field.settable() && field.real)
      for (const char* bad : {"nan", "NaN", "inf", "-inf"})
        CHECK_THROWS_AS(apply_parameter_override(p, field.key, bad), std::invalid_argument);
  CHECK_THROWS_WITH(apply_parameter_override(p, "max_faces", "1e5"), Catch::Contains("max_faces=1e5: not an integer"));
  CHECK_THROWS_WITH(apply_parameter_override(p, "radius_fraction", "0.1x"),
                    Catch::Contains("radius_fraction=0.1x: not a number"));
  CHECK_THROWS_AS(apply_parameter_override(p, "spacing_fraction", "0"), std::invalid_argument);
}

TEST_CASE("the repository's datasets.txt parses: 202 shapes with ground truth", "[engine][manifest]") {
  const DatasetManifest manifest = read_dataset_manifest(std::string(rsym_test::source_dir()) + "/datasets.txt");
  CHECK(manifest.entries.size() == 202);
  for (const ManifestEntry& entry : manifest.entries) {
    INFO(entry.key());
    CHECK_FALSE(entry.truth_format.empty());
    CHECK_FALSE(entry.truth_files.empty());
  }
}

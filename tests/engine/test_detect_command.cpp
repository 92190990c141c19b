// `rsym detect` end to end: the built-in example, the HDF5 file it writes (read back by rsym's
// reader and by the independent h5py), determinism across thread counts, and the contract for
// bad input: a one-line error naming the file, a documented exit code, and no output file.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <thread>

#include <Eigen/Geometry>

#include "engine/exit_codes.h"
#include "io/result_reader.h"
#include "kernels/shape_generators.h"
#include "tests/support/mesh_files.h"
#include "tests/support/ply_file.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

bool has_python_h5py() { return std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0; }

std::string single_line(const std::string& text) {
  std::string trimmed = text;
  while (!trimmed.empty() && trimmed.back() == '\n') trimmed.pop_back();
  return trimmed;
}

// Runs detect on `input` and expects failure with `code`, a one-line message naming the
// input and containing `words`, and no output file (finished or temporary).
void require_detect_fails(const fs::path& dir, const std::string& input, int code, const std::string& words) {
  const fs::path out = dir / "out.h5";
  const CommandResult r = run_command(rsym_binary() + " detect -q '" + input + "' -o " + out.string(), dir / "run");
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == code);
  const std::string message = single_line(r.err);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(message.find(fs::path(input).filename().string()) != std::string::npos);
  CHECK(message.find(words) != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(out.string() + ".tmp"));
}

// Two results files (or scales) hold the same samples, geodesic table and slippage spectra,
// bitwise (NaN for small disks compares equal to itself here).
void check_same_samples_and_slippage(const ResultFileReader& one, const ResultFileReader& two) {
  CHECK(one.samples().vertex == two.samples().vertex);
  CHECK(one.geodesics().offsets == two.geodesics().offsets);
  CHECK(one.geodesics().neighbor == two.geodesics().neighbor);
  CHECK(one.geodesics().distance == two.geodesics().distance);
  CHECK(one.geodesics().direction == two.geodesics().direction);
  const Eigen::MatrixXd &a = one.slippage().eigenvalues, &b = two.slippage().eigenvalues;
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
  CHECK(one.slippage().slippability == two.slippage().slippability);
}

}  // namespace

TEST_CASE("detect on the built-in example writes a complete, consistent file", "[engine][hdf5]") {
  const fs::path dir = fresh_directory("example");
  const fs::path out = dir / "torus.h5";
  const CommandResult r = run_command(rsym_binary() + " detect builtin:torus -o " + out.string(), dir / "run");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(r.out.find("geodesics") != std::string::npos);
  REQUIRE(fs::exists(out));
  CHECK_FALSE(fs::exists(out.string() + ".tmp"));

  const ResultFileReader file(out.string());
  CHECK(file.format_version() == kResultFormatVersion);
  const ResultHeader& header = file.header();
  CHECK(header.input_path == "builtin:torus");
  CHECK(header.input_sha256.size() == 64);
  CHECK(header.parameters_json.find("\"radius_fraction\"") != std::string::npos);
  const double R = header.intrinsic_radius, r_attr = header.radius;
  CHECK(R == Approx(std::sqrt(100 / M_PI)));
  CHECK(r_attr == Approx(0.1 * R));
  CHECK(header.sample_spacing == Approx(0.01 * R));

  const TriangleMesh& mesh = file.mesh().mesh;
  const std::vector<int>& samples = file.samples().vertex;
  const ResultGeodesics& geodesics = file.geodesics();
  const auto& offsets = geodesics.offsets;
  const auto& neighbor = geodesics.neighbor;
  const auto& distance = geodesics.distance;
  const auto& direction = geodesics.direction;
  const double max_distance = geodesics.max_distance;
  CHECK(max_distance == Approx(0.2 * R));
  // Total area 100 after scaling.
  double area = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3d p[3];
    for (int c = 0; c < 3; ++c) p[c] = mesh.vertices.row(mesh.faces(f, c)).transpose();
    area += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  }
  CHECK(area == Approx(100).epsilon(1e-9));
  REQUIRE(offsets.size() == samples.size() + 1);
  CHECK(offsets.front() == 0);
  CHECK(static_cast<std::size_t>(offsets.back()) == neighbor.size());
  CHECK(distance.size() == neighbor.size());
  CHECK(direction.size() == 2 * neighbor.size());
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
    for (auto j = offsets[i]; j < offsets[i + 1]; ++j) {
      REQUIRE(neighbor[j] != static_cast<int>(i));
      REQUIRE(distance[j] <= max_distance * (1 + 1e-6));
      REQUIRE(std::hypot(direction[2 * j], direction[2 * j + 1]) == Approx(1).epsilon(1e-5));
      if (j > offsets[i]) REQUIRE(neighbor[j] > neighbor[j - 1]);
    }
  }

  if (!has_python_h5py()) {
    WARN("/usr/bin/python3 cannot import h5py: the independent-reader check is skipped");
    return;
  }
  // The independent reader: h5py checks names, shapes, dtypes, filters and rebuilds a row.
  const fs::path script = dir / "check.py";
  std::ofstream(script) << R"PY(
import sys, h5py, numpy as np, json
f = h5py.File(sys.argv[1], "r")
for a in ["format_version", "rsym_version", "command_line", "created_utc", "input_path",
          "input_sha256", "parameters", "area_scale", "R", "r", "sample_spacing"]:
    assert a in f.attrs, a
json.loads(f.attrs["parameters"].decode())
V = f["mesh/vertices"]; F = f["mesh/faces"]; S = f["samples/vertex"]
assert V.dtype == np.float64 and V.shape[1] == 3
assert F.dtype == np.int32 and F.shape[1] == 3
assert f["mesh/input_vertex"].shape == (V.shape[0],)
off = f["geodesics/offsets"][:]; nb = f["geodesics/neighbor"]; d = f["geodesics/distance"]
assert off.dtype == np.int64 and off.shape == (S.shape[0] + 1,)
assert nb.dtype == np.int32 and d.dtype == np.float32
assert f["geodesics/direction"].shape == (nb.shape[0], 2)
for name in ["mesh/vertices", "geodesics/neighbor"]:
    assert f[name].compression == "gzip" and f[name].shuffle, name
for name in ["geodesics/distance", "geodesics/direction"]:  # unfiltered (docs/FORMAT.md)
    assert f[name].compression is None, name
i = 17
row = nb[off[i]:off[i + 1]]
dist = d[off[i]:off[i + 1]]
verts = V[:][S[:][row]]
# a geodesic is never shorter than the straight chord
chord = np.linalg.norm(verts - V[S[i]], axis=1)
assert np.all(dist >= chord * (1 - 1e-5)), "geodesic shorter than chord"
print("h5py-ok", len(row))
)PY";
  const CommandResult py = run_command("/usr/bin/python3 " + script.string() + " " + out.string(), dir / "py");
  INFO(py.out << py.err);
  CHECK(py.exit_code == 0);
  CHECK(py.out.find("h5py-ok") != std::string::npos);
}

TEST_CASE("detect gives identical datasets for 1 and 2 threads", "[engine][determinism]") {
  const fs::path dir = fresh_directory("threads");
  for (int threads : {1, 2}) {
    const CommandResult r = run_command(rsym_binary() + " detect -q builtin:bumpy-sphere --max-candidates 0 --threads " +
                                            std::to_string(threads) + " -o " +
                                            (dir / ("t" + std::to_string(threads) + ".h5")).string(),
                                        dir / "run");
    REQUIRE(r.exit_code == 0);
  }
  check_same_samples_and_slippage(ResultFileReader((dir / "t1.h5").string()), ResultFileReader((dir / "t2.h5").string()));
}

TEST_CASE("bad input: one-line error naming the file, exit code, no output", "[engine][errors]") {
  const fs::path dir = fresh_directory("errors");
  SECTION("missing file") { require_detect_fails(dir, (dir / "missing.off").string(), kExitInvalidInput, "no such file"); }
  SECTION("empty file") {
    std::ofstream(dir / "empty.off");
    require_detect_fails(dir, (dir / "empty.off").string(), kExitInvalidInput, "empty");
  }
  SECTION("garbage bytes") {
    std::ofstream out(dir / "garbage.ply", std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>((i * 7919) % 251));
    out.close();
    require_detect_fails(dir, (dir / "garbage.ply").string(), kExitInvalidInput, "");
  }
  SECTION("NaN coordinate") {
    std::ofstream(dir / "nan.off") << "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
    require_detect_fails(dir, (dir / "nan.off").string(), kExitInvalidInput, "NaN");
  }
  SECTION("face index out of range") {
    std::ofstream(dir / "range.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n";
    require_detect_fails(dir, (dir / "range.off").string(), kExitInvalidInput, "vertex 5");
  }
  SECTION("zero-area face") {
    std::ofstream(dir / "flat.off") << "OFF\n5 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 0.5 0\n"
                                       "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 1 2 4\n";
    require_detect_fails(dir, (dir / "flat.off").string(), kExitInvalidInput, "zero area");
  }
  SECTION("non-manifold edge") {
    std::ofstream(dir / "fin.off") << "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
    require_detect_fails(dir, (dir / "fin.off").string(), kExitInvalidInput, "non-manifold");
  }
  SECTION("unknown built-in shape") {
    require_detect_fails(dir, "builtin:teapot", kExitInvalidInput, "teapot");
  }
  SECTION("unwritable output directory") {
    const fs::path out = dir / "no" / "such" / "dir" / "out.h5";
    const CommandResult r = run_command(rsym_binary() + " detect -q builtin:sphere -o " + out.string(), dir / "run");
    CHECK(r.exit_code == kExitOutputFailed);
    CHECK(single_line(r.err).find(out.string()) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("bad option") {
    const CommandResult r = run_command(rsym_binary() + " detect builtin:sphere -o x.h5 --radius-fraction 7", dir / "run");
    CHECK(r.exit_code == kExitUsage);
    CHECK(single_line(r.err).rfind("rsym: error: ", 0) == 0);
  }
  SECTION("a mistyped option or command gets one line with the nearest name") {
    const CommandResult option = run_command(rsym_binary() + " detect builtin:sphere -o x.h5 --radius-fractio 0.1", dir / "run");
    CHECK(option.exit_code == kExitUsage);
    const std::string line = single_line(option.err);
    CHECK(line.find('\n') == std::string::npos);
    CHECK(line.rfind("rsym: error: unknown option --radius-fractio", 0) == 0);
    CHECK(line.find("did you mean --radius-fraction?") != std::string::npos);
    CHECK(line.find("rsym detect --help") != std::string::npos);
    const CommandResult command = run_command(rsym_binary() + " detct builtin:sphere -o x.h5", dir / "run");
    CHECK(command.exit_code == kExitUsage);
    CHECK(single_line(command.err).find("unknown command 'detct' (did you mean detect?)") != std::string::npos);
    const CommandResult far = run_command(rsym_binary() + " detect builtin:sphere -o x.h5 --zzzzzz 1", dir / "run");
    CHECK(far.exit_code == kExitUsage);
    CHECK(single_line(far.err).find("did you mean") == std::string::npos);
    CHECK_FALSE(fs::exists(dir / "run" / "x.h5"));
  }
}

TEST_CASE("an interrupted run leaves nothing that looks finished", "[engine][errors]") {
  const fs::path dir = fresh_directory("interrupt");
  write_off(dir / "big.off", icosphere(1.0, 160000));
  const fs::path out = dir / "big.h5";
  const std::string command = rsym_binary() + " detect -q " + (dir / "big.off").string() + " -o " +
                              out.string() + " --radius-fraction 0.3 & pid=$!; sleep 1.5; kill -INT $pid; wait $pid";
  const CommandResult r = run_command(command, dir / "run");
  INFO(r.err);
  CHECK(r.exit_code == kExitInterrupted);
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(out.string() + ".tmp"));
}

TEST_CASE("several scales in one run: each scale is the run at that r alone, in its own group", "[engine][scales]") {
  const fs::path dir = fresh_directory("scales");
  // Few candidates and seeds keep it short; every stage still runs at both scales.
  const std::string options = " --max-candidates 60 --max-seeds-grown 6 --symmetry-map-extensions 1";
  const auto detect = [&](const std::string& name, const std::string& fractions) {
    const fs::path out = dir / (name + ".h5");
    const CommandResult r = run_command(
        rsym_binary() + " detect builtin:arms --radius-fraction " + fractions + options + " -o " + out.string(), dir / name);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    return std::make_pair(out.string(), r.out);
  };
  // The scales in the order given (not sorted): 0.4 at the root, 0.3 in /scales/1.
  const auto [multi_path, multi_out] = detect("multi", "0.4,0.3");
  CHECK(multi_out.find("scale 2 of 2 (radius fraction 0.3) in the group /scales/1") != std::string::npos);
  const std::string singles[] = {detect("r4", "0.4").first, detect("r3", "0.3").first};
  for (int scale = 0; scale < 2; ++scale) {
    INFO("scale " << scale);
    const ResultFileReader multi(multi_path, scale), single(singles[scale]);
    CHECK(multi.scale_count() == 2);
    CHECK(single.scale_count() == 1);
    CHECK(multi.scale() == scale);
    CHECK(multi.header().parameters_json == single.header().parameters_json);
    CHECK(multi.header().radius == single.header().radius);
    CHECK(multi.mesh().mesh.vertices == single.mesh().mesh.vertices);  // scale 1's /mesh is a link to the root's
    check_same_samples_and_slippage(multi, single);
    CHECK(multi.slippage().threshold == single.slippage().threshold);
    REQUIRE(multi.has_discrete());
    const ResultDiscrete &m = multi.discrete(), &d = single.discrete();
    CHECK(m.candidates == d.candidates);
    CHECK(m.maps == d.maps);
    CHECK(m.pairs == d.pairs);
    CHECK(m.pairs.size() > 0);
    REQUIRE(m.symmetry_maps.size() == d.symmetry_maps.size());
    for (std::size_t g = 0; g < m.symmetry_maps.size(); ++g) CHECK(m.symmetry_maps[g].image == d.symmetry_maps[g].image);
    REQUIRE(multi.has_embedding() == single.has_embedding());
    if (multi.has_embedding()) CHECK(multi.embedding().coordinates == single.embedding().coordinates);
  }
  // The two scales differ (r sets the spacing, so the samples).
  CHECK(ResultFileReader(multi_path, 0).samples().vertex != ResultFileReader(multi_path, 1).samples().vertex);
  CHECK_THROWS_WITH(ResultFileReader(multi_path, 2), Catch::Contains("has 2 scales (0 to 1), not scale 2"));
  // The commands read a scale with --scale: the pairs of scale 1 are those of the 0.3 run.
  const auto pairs_csv = [&](const std::string& file, const std::string& scale, const std::string& name) {
    const fs::path out = dir / (name + ".csv");
    const CommandResult r = run_command(rsym_binary() + " export " + file + scale + " --format csv -o " + out.string(),
                                        dir / ("export-" + name));
    INFO(r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    std::ifstream in(out);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  CHECK(pairs_csv(multi_path, " --scale 1", "multi-1") == pairs_csv(singles[1], "", "single-3"));
  CHECK(pairs_csv(multi_path, " --scale 1", "multi-1") != pairs_csv(multi_path, "", "multi-0"));
  const CommandResult missing =
      run_command(rsym_binary() + " export " + multi_path + " --scale 5 -o " + (dir / "x.ply").string(), dir / "missing");
  CHECK(missing.exit_code == kExitInvalidInput);
  CHECK(missing.err.find("not scale 5") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x.ply"));
}

TEST_CASE("--max-samples keeps a subset of the samples, with the slippage of the full density", "[engine][sampling]") {
  const fs::path dir = fresh_directory("max-samples");
  // The torus's 5,900 vertices are every one a sample at s = 0.01 R.
  const auto detect = [&](const std::string& name, const std::string& options) {
    const fs::path out = dir / (name + ".h5");
    const CommandResult r = run_command(
        rsym_binary() + " detect builtin:torus --max-candidates 0 " + options + " -o " + out.string(), dir / name);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    return std::make_pair(out, r.out);
  };
  const auto [capped_path, capped_out] = detect("capped", "--max-samples 3000");
  const auto uncapped_path = detect("uncapped", "").first;
  const ResultFileReader capped(capped_path.string()), uncapped(uncapped_path.string());
  const std::vector<int>& kept = capped.samples().vertex;
  const std::vector<int>& all = uncapped.samples().vertex;
  CHECK(kept.size() <= 3000);
  CHECK(kept.size() > 2000);
  // The stored spacing is the one in force, and the console says why it is not s.
  CHECK(capped.header().sample_spacing > uncapped.header().sample_spacing);
  CHECK(capped_out.find("kept of " + std::to_string(all.size())) != std::string::npos);
  CHECK(capped.header().parameters_json.find("\"max_samples\": 3000") != std::string::npos);
  // Each kept sample is one of the samples at s, and its disk's spectrum, threshold and class
  // are the ones it has there: the disks are measured at the full density.
  std::map<int, std::size_t> index_of;
  for (std::size_t k = 0; k < all.size(); ++k) index_of[all[k]] = k;
  const ResultSlippage &a = capped.slippage(), &b = uncapped.slippage();
  CHECK(a.threshold == b.threshold);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const auto it = index_of.find(kept[k]);
    REQUIRE(it != index_of.end());
    CHECK(a.slippability[k] == b.slippability[it->second]);
    for (Eigen::Index e = 0; e < a.eigenvalues.cols(); ++e) {
      const double x = a.eigenvalues(static_cast<Eigen::Index>(k), e);
      const double y = b.eigenvalues(static_cast<Eigen::Index>(it->second), e);
      CHECK((x == y || (std::isnan(x) && std::isnan(y))));
    }
  }
  // The table is the kept samples' own: rows and entries for them only.
  CHECK(capped.geodesics().offsets.size() == kept.size() + 1);
}

TEST_CASE("isolated vertices are dropped with a warning, input ids are kept", "[engine]") {
  const fs::path dir = fresh_directory("isolated");
  TriangleMesh mesh = icosphere(1.0, 600);
  const int isolated = mesh.num_vertices();
  mesh.vertices.conservativeResize(isolated + 1, 3);
  mesh.vertices.row(isolated) << 5, 5, 5;
  write_off(dir / "with_isolated.off", mesh);
  const fs::path out = dir / "out.h5";
  const CommandResult r = run_command(rsym_binary() + " detect " + (dir / "with_isolated.off").string() +
                                          " -o " + out.string(), dir / "run");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("dropped 1 isolated vertices") != std::string::npos);
  const ResultFileReader file(out.string());
  CHECK(file.mesh().input_vertex.size() == static_cast<std::size_t>(isolated));
  CHECK(file.mesh().nearest_processed_vertex.size() == static_cast<std::size_t>(isolated + 1));
}

TEST_CASE("detect remeshes on request and records the vertex maps", "[engine][remesh]") {
  const fs::path dir = fresh_directory("remesh");
  const fs::path out = dir / "out.h5";
  const CommandResult r = run_command(rsym_binary() + " detect -q builtin:ellipsoid-triaxial --remesh-edge-length 0.3 -o " +
                                          out.string(), dir / "run");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const ResultFileReader file(out.string());
  CHECK(file.mesh().input_vertex.size() == static_cast<std::size_t>(file.mesh().mesh.num_vertices()));
  CHECK(file.header().parameters_json.find("\"remesh_edge_length\": 0.3, ") != std::string::npos);
}

TEST_CASE("detect stores the slippage spectrum; reclassify relabels it without recomputing", "[engine][slippage]") {
  const fs::path dir = fresh_directory("reclassify");
  const fs::path out = dir / "cube.h5";
  REQUIRE(run_command(rsym_binary() + " detect -q builtin:cube -o " + out.string(), dir / "run").exit_code == 0);
  Eigen::MatrixXd eigenvalues;
  std::vector<std::uint8_t> before;
  {
    const ResultFileReader file(out.string());
    const ResultSlippage& slippage = file.slippage();
    eigenvalues = slippage.eigenvalues;
    before = slippage.slippability;
    CHECK(eigenvalues.cols() >= 4);
    CHECK(before.size() == file.samples().vertex.size());
    REQUIRE(slippage.threshold);
    CHECK(*slippage.threshold > 0);
    CHECK(slippage.normalization.find("trace") != std::string::npos);
    CHECK(slippage.disk_size_min > 0);
  }
  // The cube's flat faces dominate: mostly 3-slippable at the default threshold.
  CHECK(std::count(before.begin(), before.end(), 3) > static_cast<long>(before.size() / 2));
  const double threshold = 1e-3;
  const fs::path copy = dir / "cube-1e-3.h5";
  // Neither -o nor --in-place, or -o naming the input: refused, the input untouched.
  CHECK(run_command(rsym_binary() + " reclassify " + out.string() + " --threshold 1e-3", dir / "run").exit_code ==
        kExitUsage);
  const CommandResult same = run_command(
      rsym_binary() + " reclassify " + out.string() + " --threshold 1e-3 -o " + (dir / "." / "cube.h5").string(), dir / "run");
  CHECK(same.exit_code == kExitInvalidInput);
  CHECK(same.err.find("same file as the input") != std::string::npos);
  const CommandResult r =
      run_command(rsym_binary() + " reclassify " + out.string() + " --threshold 1e-3 -o " + copy.string(), dir / "run");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("3-slippable") != std::string::npos);
  // /discrete was made at the detect run's threshold: noted and recorded.
  CHECK(r.out.find("/discrete was made at slippage threshold") != std::string::npos);
  {
    const ResultFileReader original(out.string());
    CHECK(original.slippage().slippability == before);
  }
  const ResultFileReader file(copy.string());
  const auto& after = file.slippage().slippability;
  CHECK(file.slippage().threshold == threshold);
  CHECK(file.slippage().threshold_rule == "rsym reclassify --threshold");
  REQUIRE(file.discrete_threshold());
  // The seeds' tolerance the detect run recorded in /discrete is kept.
  CHECK(*file.discrete_threshold() == *ResultFileReader(out.string()).discrete_threshold());
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    CHECK(entry.path().filename().string().find(".tmp") == std::string::npos);
  REQUIRE(after.size() == before.size());
  std::size_t changed = 0;
  for (std::size_t s = 0; s < after.size(); ++s) {
    int expected = 0;
    for (int j = 0; j < 3; ++j) expected += eigenvalues(s, j) <= threshold;
    REQUIRE(after[s] == expected);
    changed += after[s] != before[s];
  }
  CHECK(changed > 0);  // a threshold 450x larger relabels the near-corner samples
  const Eigen::MatrixXd& eigenvalues_after = file.slippage().eigenvalues;  // nothing recomputed
  REQUIRE(eigenvalues_after.size() == eigenvalues.size());
  CHECK(std::memcmp(eigenvalues_after.data(), eigenvalues.data(), sizeof(double) * eigenvalues.size()) == 0);

  // --in-place: the same relabelling, replacing the original by a complete copy.
  REQUIRE(run_command(rsym_binary() + " reclassify " + out.string() + " --threshold 1e-3 --in-place", dir / "run")
              .exit_code == 0);
  CHECK(ResultFileReader(out.string()).slippage().slippability == after);

  const CommandResult bad =
      run_command(rsym_binary() + " reclassify " + (dir / "nope.h5").string() + " --threshold 1 --in-place", dir / "run");
  CHECK(bad.exit_code == kExitInvalidInput);
}

TEST_CASE("export writes a PLY with the paper's slippability colours", "[engine][slippage]") {
  const fs::path dir = fresh_directory("export");
  const fs::path out = dir / "cube.h5", ply = dir / "cube.ply";
  REQUIRE(run_command(rsym_binary() + " detect -q builtin:cube -o " + out.string(), dir / "run").exit_code == 0);
  const CommandResult r = run_command(rsym_binary() + " export " + out.string() + " --field slippability -o " + ply.string(), dir / "run");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(ply));
  const PlyData data = read_ply(ply);
  const ResultFileReader file(out.string());
  const long vertices = file.mesh().mesh.num_vertices();
  REQUIRE(data.vertex.at("red").size() == static_cast<std::size_t>(vertices));
  REQUIRE(data.faces.size() == static_cast<std::size_t>(file.mesh().mesh.num_faces()));
  std::map<std::array<int, 3>, long> colours;
  for (long v = 0; v < vertices; ++v)
    colours[{int(data.vertex.at("red")[v]), int(data.vertex.at("green")[v]), int(data.vertex.at("blue")[v])}]++;
  // Per-sample classes spread to vertices: every colour is one of the four of the paper.
  const std::set<std::array<int, 3>> paper = {{255, 255, 255}, {220, 30, 30}, {30, 170, 40}, {30, 70, 220}};
  for (const auto& [colour, count] : colours) CHECK(paper.count(colour) == 1);
  CHECK(colours[{30, 70, 220}] > vertices / 2);  // blue (3-slippable) faces dominate
  CHECK(colours[{220, 30, 30}] > 0);             // red corners (1-slippable: the rotation about a cone point)

  const CommandResult bad = run_command(rsym_binary() + " export " + out.string() + " --field nope -o " + (dir / "x.ply").string(), dir / "run");
  CHECK(bad.exit_code == kExitUsage);
  CHECK_FALSE(fs::exists(dir / "x.ply"));
}

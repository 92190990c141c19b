// `rsym export` on hand-made results files whose answers are known: the PLY is in the input's
// units and on the input's vertex ids when the processed mesh is the input's vertices (a
// permutation here), and the processed mesh with an input_vertex property otherwise; its scalar
// properties (slippability, mu1..mu3, sfe_distance, image_count) are the nearest sample's; the
// csv and json pair lists are the distinct pairs on input ids, sorted; --from-input names the
// same point as --from; --field map writes a symmetry map on input ids, one line per vertex;
// --field images (on a detect result of the cube) lists every vertex's disk images, the pairs among them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "engine/exit_codes.h"
#include "engine/export_command.h"
#include "io/result_file.h"
#include "tests/support/ply_file.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

// A tetrahedron whose processed vertex v is input vertex input_vertex[v], scaled by 2; every
// vertex is a sample, in the order of sample_vertex.
struct Synthetic {
  TriangleMesh mesh;
  std::vector<int> input_vertex = {2, 0, 3, 1};
  std::vector<int> nearest_processed_vertex = {1, 3, 0, 2};
  std::vector<int> sample_vertex = {3, 0, 1, 2};
  Eigen::MatrixXd eigenvalues = Eigen::MatrixXd(4, 6);
  std::vector<std::uint8_t> slippability = {0, 1, 2, 3};
  Eigen::MatrixXd embedding = Eigen::MatrixXd(4, 2);
  double area_scale = 2;

  Synthetic() {
    mesh.vertices.resize(4, 3);
    mesh.vertices << 0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 2;
    mesh.faces.resize(4, 3);
    mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
    for (int s = 0; s < 4; ++s)
      for (int j = 0; j < 6; ++j) eigenvalues(s, j) = 0.125 * (s + 1) + 0.5 * j;
    embedding << 0, 0, 3, 4, 6, 8, 0, 1;
  }
};

// Two symmetry maps on the 4 input vertices: map 0 swaps 0 and 1 and leaves 3 undefined.
const std::vector<SymmetryMapRecord> kSyntheticMaps = {
    {-1, 3, 3, {1, 0, 2, -1}, {{0, 1}}},
    {1, 2, 2, {-1, -1, 3, 2}, {{1, -1}}},
};

void write_synthetic(const std::string& path, const Synthetic& d, bool with_maps = true) {
  ResultHeader header;
  header.rsym_version = "9.9.9";
  header.created_utc = "2026-12-13T10:00:00Z";
  header.input_sha256 = std::string(64, 'a');
  header.parameters_json = "{}";
  header.area_scale = d.area_scale;
  ResultFileWriter writer(path);
  writer.write_header(header);
  writer.write_mesh(d.mesh, d.input_vertex, d.nearest_processed_vertex);
  writer.write_samples(d.sample_vertex, std::vector<double>(6 * d.sample_vertex.size(), 0.0));
  const std::vector<int> disk_size(d.sample_vertex.size(), 10);
  const std::vector<double> mean_eigenvalue(d.sample_vertex.size(), 1.0);
  SlippageRecord slippage;
  slippage.eigenvalues = &d.eigenvalues;
  slippage.slippability = &d.slippability;
  slippage.disk_size = &disk_size;
  slippage.mean_eigenvalue = &mean_eigenvalue;
  writer.write_slippage(slippage);
  DiscreteCandidates candidates;
  DiscreteRecord discrete;
  discrete.candidates = &candidates;
  writer.begin_discrete(discrete);
  // Map 0 lists (0, 1) twice; map 1 repeats (0, 1) and maps 2 to 3 and 1.
  writer.append_grown_map({0, 1, 0.5, 1, 0.1}, 3, 0.01, {{0, 1, 0.01f}, {1, 0, 0.01f}, {0, 1, 0.02f}});
  writer.append_grown_map({2, 3, 0.5, 1, 0.1}, 3, 0.01, {{2, 3, 0.0f}, {0, 1, 0.0f}, {2, 1, 0.0f}});
  writer.end_discrete();
  if (with_maps) writer.write_symmetry_maps(kSyntheticMaps, d.nearest_processed_vertex.size());
  writer.write_embedding(d.embedding, Eigen::VectorXd::Ones(2), 0.03);
  writer.commit();
}

CommandResult run_export(const fs::path& results, const std::string& arguments, const fs::path& out) {
  return run_command(rsym_binary() + " export " + results.string() + " " + arguments + " -o " + out.string(),
                     out.parent_path() / "run");
}

}  // namespace

TEST_CASE("export ply: input ids and units, the nearest sample's fields", "[export]") {
  const fs::path dir = fresh_directory("export-ply");
  const Synthetic d;
  const fs::path results = dir / "tetra.h5";
  write_synthetic(results.string(), d);
  const fs::path ply_path = dir / "tetra.ply";
  const CommandResult r = run_export(results, "--from-input 0", ply_path);
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(r.out.find("input vertex ids") != std::string::npos);
  CHECK_FALSE(fs::exists(ply_path.string() + ".tmp"));
  const PlyData ply = read_ply(ply_path);
  CHECK(ply.vertex_properties == std::vector<std::string>{"x", "y", "z", "red", "green", "blue", "slippability",
                                                          "mu1", "mu2", "mu3", "sfe_distance", "image_count"});
  // Distinct images per sample: 0 -> {1}, 1 -> {0}, 2 -> {1, 3}, 3 -> {}.
  const int images[] = {1, 1, 2, 0};
  // Input vertex 0 is processed vertex 1, sample 2: the SFE distances are from embedding row 2.
  const Eigen::RowVector2d from = d.embedding.row(2);
  for (int u = 0; u < 4; ++u) {
    INFO("input vertex " << u);
    const int p = d.nearest_processed_vertex[u];
    const int s = static_cast<int>(std::find(d.sample_vertex.begin(), d.sample_vertex.end(), p) - d.sample_vertex.begin());
    for (int c = 0; c < 3; ++c) CHECK(ply.vertex.at(std::string(1, "xyz"[c]))[u] == d.mesh.vertices(p, c) / d.area_scale);
    CHECK(ply.vertex.at("slippability")[u] == d.slippability[s]);
    for (int k = 0; k < 3; ++k) CHECK(ply.vertex.at("mu" + std::to_string(k + 1))[u] == float(d.eigenvalues(s, k)));
    CHECK(ply.vertex.at("sfe_distance")[u] == Approx((d.embedding.row(s) - from).norm()));
    CHECK(ply.vertex.at("image_count")[u] == images[s]);
    const Rgb colour = kSlippabilityColours[d.slippability[s]];
    CHECK(ply.vertex.at("red")[u] == colour.r);
    CHECK(ply.vertex.at("blue")[u] == colour.b);
  }
  // The faces are the processed ones renumbered to input ids.
  REQUIRE(ply.faces.size() == 4);
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) CHECK(ply.faces[f][c] == d.input_vertex[d.mesh.faces(f, c)]);

  // --from names the same point as --from-input 0: processed vertex 1.
  const fs::path by_processed = dir / "by-processed.ply";
  REQUIRE(run_export(results, "--from 1 --field sfe", by_processed).exit_code == kExitSuccess);
  CHECK(read_ply(by_processed).vertex.at("sfe_distance") == ply.vertex.at("sfe_distance"));
  // Out of range, and both at once.
  const CommandResult far = run_export(results, "--from-input 4", dir / "far.ply");
  CHECK(far.exit_code == kExitInvalidInput);
  CHECK(far.err.find("--from-input vertex 4") != std::string::npos);
  CHECK(run_export(results, "--from 0 --from-input 0", dir / "both.ply").exit_code == kExitUsage);
  CHECK(run_export(results, "--field sfe", dir / "none.ply").exit_code == kExitUsage);
  CHECK_FALSE(fs::exists(dir / "far.ply"));
}

TEST_CASE("export ply: a processed mesh that is not the input's vertices keeps its ids", "[export]") {
  const fs::path dir = fresh_directory("export-processed");
  Synthetic d;
  d.input_vertex = {4, 0, 3, 1};  // input vertex 2 was dropped (isolated)
  d.nearest_processed_vertex = {1, 3, 2, 2, 0};
  const fs::path results = dir / "dropped.h5";
  write_synthetic(results.string(), d, false);  // the maps are for 4 input vertices
  const fs::path ply_path = dir / "dropped.ply";
  const CommandResult r = run_export(results, "", ply_path);
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(r.out.find("processed mesh") != std::string::npos);
  const PlyData ply = read_ply(ply_path);
  CHECK(ply.vertex_properties.back() == "input_vertex");
  CHECK(ply.vertex.count("sfe_distance") == 0);
  CHECK(ply.comments.back().find("not the input's vertices") != std::string::npos);
  for (int v = 0; v < 4; ++v) {
    CHECK(ply.vertex.at("input_vertex")[v] == d.input_vertex[v]);
    CHECK(ply.vertex.at("y")[v] == d.mesh.vertices(v, 1) / d.area_scale);
  }
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) CHECK(ply.faces[f][c] == d.mesh.faces(f, c));
}

TEST_CASE("export csv and json: distinct pairs on input ids, sorted", "[export]") {
  const fs::path dir = fresh_directory("export-pairs");
  const Synthetic d;
  const fs::path results = dir / "tetra.h5";
  write_synthetic(results.string(), d);
  // Sample s is processed vertex sample_vertex[s], input vertex input_vertex of that:
  // samples 0..3 are input vertices 1, 2, 0, 3.
  const std::string expected_csv =
      "input_vertex,image_input_vertex,map\n"
      "0,2,1\n"   // (2, 1) of map 1
      "0,3,1\n"   // (2, 3)
      "1,2,0\n"   // (0, 1) of map 0, listed twice
      "1,2,1\n"   // (0, 1) of map 1
      "2,1,0\n";  // (1, 0)
  const CommandResult csv = run_export(results, "--format csv", dir / "pairs.csv");
  INFO(csv.err);
  REQUIRE(csv.exit_code == kExitSuccess);
  CHECK(read_text(dir / "pairs.csv") == expected_csv);
  CHECK(csv.out.find("5 distinct pairs") != std::string::npos);
  REQUIRE(run_export(results, "--format json", dir / "pairs.json").exit_code == kExitSuccess);
  CHECK(read_text(dir / "pairs.json") ==
        "{\"columns\": [\"input_vertex\", \"image_input_vertex\", \"map\"],\n \"rows\": [\n  [0, 2, 1],\n  [0, 3, 1],\n"
        "  [1, 2, 0],\n  [1, 2, 1],\n  [2, 1, 0]\n ]}\n");
  CHECK(pairs_json({}) == "{\"columns\": [\"input_vertex\", \"image_input_vertex\", \"map\"],\n \"rows\": []}\n");
  CHECK(run_export(results, "--format xml", dir / "pairs.xml").exit_code == kExitUsage);
}

TEST_CASE("export map: one line per input vertex, the image under symmetry map K, -1 outside", "[export]") {
  const fs::path dir = fresh_directory("export-map");
  const Synthetic d;
  const fs::path results = dir / "tetra.h5";
  write_synthetic(results.string(), d);
  const CommandResult r = run_export(results, "--field map", dir / "tetra.map");
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(read_text(dir / "tetra.map") == "1\n0\n2\n-1\n");
  CHECK(r.out.find("symmetry map 0 of 2") != std::string::npos);
  REQUIRE(run_export(results, "--field map --map 1", dir / "second.map").exit_code == kExitSuccess);
  CHECK(read_text(dir / "second.map") == "-1\n-1\n3\n2\n");
  CHECK(map_text({}) == "");

  // K out of range: exit 3, one line naming the file, nothing written.
  const CommandResult far = run_export(results, "--field map --map 2", dir / "far.map");
  CHECK(far.exit_code == kExitInvalidInput);
  CHECK(far.err.find("tetra.h5: no symmetry map 2") != std::string::npos);
  CHECK(std::count(far.err.begin(), far.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(dir / "far.map"));
  // --format does not apply to the map; --map needs --field map.
  CHECK(run_export(results, "--field map --format csv", dir / "csv.map").exit_code == kExitUsage);
  CHECK(run_export(results, "--map 1", dir / "map.ply").exit_code == kExitUsage);

  // A file without symmetry maps (an older writer).
  const fs::path old = dir / "old.h5";
  write_synthetic(old.string(), d, false);
  const CommandResult none = run_export(old, "--field map", dir / "old.map");
  CHECK(none.exit_code == kExitInvalidInput);
  CHECK(none.err.find("old.h5: no symmetry maps") != std::string::npos);
  CHECK(std::count(none.err.begin(), none.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(dir / "old.map"));
}

TEST_CASE("export images: every vertex's images under the mapped disks containing it, a superset of the pairs",
          "[export]") {
  const fs::path dir = fresh_directory("export-images");
  const fs::path results = dir / "cube.h5";
  REQUIRE(run_command(rsym_binary() + " detect -q builtin:cube -o " + results.string(), dir / "run").exit_code ==
          kExitSuccess);
  REQUIRE(run_export(results, "--format csv", dir / "pairs.csv").exit_code == kExitSuccess);
  const CommandResult r = run_export(results, "--format csv --field images", dir / "images.csv");
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK(r.out.find("(vertex, image) rows on input vertex ids") != std::string::npos);
  // Rows of "a,b[,c]" lines after the header.
  const auto rows_of = [](const std::string& text, std::string& header) {
    std::vector<std::array<int, 2>> rows;
    std::istringstream in(text);
    std::getline(in, header);
    for (std::string line; std::getline(in, line);) {
      std::istringstream fields(line);
      std::string a, b;
      std::getline(fields, a, ',');
      std::getline(fields, b, ',');
      rows.push_back({std::stoi(a), std::stoi(b)});
    }
    return rows;
  };
  std::string pairs_header, images_header;
  std::vector<std::array<int, 2>> pairs = rows_of(read_text(dir / "pairs.csv"), pairs_header);
  const std::vector<std::array<int, 2>> images = rows_of(read_text(dir / "images.csv"), images_header);
  CHECK(images_header == "input_vertex,image_input_vertex");
  REQUIRE(!pairs.empty());
  CHECK(std::is_sorted(images.begin(), images.end()));
  CHECK(std::adjacent_find(images.begin(), images.end()) == images.end());
  // A pair's sample sits at its input vertex, whose nearest sample is itself: its images keep
  // every pair image. A vertex also lies in disks of other maps than its own pairs', and in
  // disks whose centre has no other pair: more rows, more vertices with an image.
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& pair : pairs) CHECK(std::binary_search(images.begin(), images.end(), pair));
  const auto distinct_sources = [](const std::vector<std::array<int, 2>>& rows) {
    std::vector<int> sources;
    for (const auto& row : rows) sources.push_back(row[0]);
    return std::set<int>(sources.begin(), sources.end()).size();
  };
  CHECK(distinct_sources(images) > distinct_sources(pairs));
  CHECK(images.size() > pairs.size() + pairs.size() / 4);
  REQUIRE(run_export(results, "--format json --field images", dir / "images.json").exit_code == kExitSuccess);
  CHECK(read_text(dir / "images.json").rfind("{\"columns\": [\"input_vertex\", \"image_input_vertex\"],", 0) == 0);
  CHECK(images_json({}) == "{\"columns\": [\"input_vertex\", \"image_input_vertex\"],\n \"rows\": []}\n");
  // Rows need --format csv or json.
  CHECK(run_export(results, "--field images", dir / "images.ply").exit_code == kExitUsage);
  CHECK_FALSE(fs::exists(dir / "images.ply"));
}

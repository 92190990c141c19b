// Tests of io/result_reader.h against io/result_file.h: a small synthetic file written by
// ResultFileWriter is read back group by group with every value checked; groups are read on
// demand (a file without geodesics still gives its slippage); missing groups, corrupt files
// and bad indices give one-line InvalidInputException messages naming the file; the in-place
// ResultFileUpdater changes only what it names.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/hdf5_file.h"
#include "io/result_file.h"
#include "io/result_reader.h"
#include "kernels/geodesic_table.h"
#include "kernels/errors.h"
#include "tests/support/error_messages.h"
#include "tests/support/run_command.h"

namespace fs = std::filesystem;
using namespace rsym;
using rsym::testing::invalid_input_message;

namespace {

// A fresh directory per test case (tests/support/run_command.h).
struct TempDir {
  fs::path dir;
  TempDir() {
    static int counter = 0;
    dir = rsym::testing::fresh_directory("result-reader-" + std::to_string(counter++));
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

// What the synthetic file holds: a tetrahedron, 3 samples at vertices 0..2.
struct Synthetic {
  ResultHeader header;
  TriangleMesh mesh;
  std::vector<int> input_vertex = {0, 1, 2, 3};
  std::vector<int> nearest_processed_vertex = {0, 1, 2, 3, 3};
  std::vector<int> sample_vertex = {0, 1, 2};
  std::vector<double> tangent_frames;  // 3 x 6
  GeodesicTable table = GeodesicTable(3, 2, 1.25);  // blocks of rows {0, 1} and {2}
  Eigen::MatrixXd eigenvalues = Eigen::MatrixXd(3, 6);
  std::vector<std::uint8_t> slippability = {0, 2, 3};
  std::vector<int> disk_size = {3, 4, 5};
  std::vector<double> mean_eigenvalue = {0.5, 1.5, 2.5};
  DiscreteCandidates candidates;
  Eigen::MatrixXd embedding = Eigen::MatrixXd(3, 2);
  Eigen::VectorXd embedding_eigenvalues = Eigen::VectorXd(2);

  Synthetic() {
    header.rsym_version = "9.9.9";
    header.command_line = "rsym detect tetra.off";
    header.created_utc = "2026-12-13T10:00:00Z";
    header.input_path = "meshes/tetra.off";
    header.input_sha256 = std::string(64, 'a');
    header.parameters_json = "{\"radius_fraction\": 0.1}";
    header.area_scale = 2.5;
    header.intrinsic_radius = 5.6;
    header.radius = 0.56;
    header.sample_spacing = 0.056;
    mesh.vertices.resize(4, 3);
    mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    mesh.faces.resize(4, 3);
    mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
    for (int i = 0; i < 18; ++i) tangent_frames.push_back(0.25 * i);
    std::vector<GeodesicRow> block0(2), block1(1);
    block0[0] = {{1, 2}, {1.0f, 1.5f}, {0.0f, 1.0f}, 0.75f, {}};
    block0[1] = {{0}, {1.0f}, {2.0f}, std::numeric_limits<float>::infinity(), {}};
    block1[0] = {{}, {}, {}, 2.0f, {}};
    table.set_block(0, block0);
    table.set_block(1, block1);
    for (int s = 0; s < 3; ++s)
      for (int j = 0; j < 6; ++j) eigenvalues(s, j) = 0.01 * (s + 1) * (j + 1);
    candidates.candidate_samples = {0, 1};
    candidates.pairs_after_descriptor = {{0, 1, 0.125, 0.5}, {1, 0, 0.125, 0.25}};
    embedding << 1, 2, 3, 4, 5, 6;
    embedding_eigenvalues << 1, 0.5;
  }
};

// Writes the synthetic file: header, mesh, samples and slippage, then (Everything) the rest.
enum class Upto { Slippage, Everything };
void write_synthetic(const std::string& path, const Synthetic& d, Upto upto = Upto::Everything) {
  ResultFileWriter writer(path);
  writer.write_header(d.header);
  writer.write_mesh(d.mesh, d.input_vertex, d.nearest_processed_vertex);
  writer.write_samples(d.sample_vertex, d.tangent_frames);
  SlippageRecord slippage;
  slippage.eigenvalues = &d.eigenvalues;
  slippage.slippability = &d.slippability;
  slippage.disk_size = &d.disk_size;
  slippage.mean_eigenvalue = &d.mean_eigenvalue;
  slippage.threshold = 0.02;
  slippage.threshold_rule = "default rule";
  slippage.radius = 0.56;
  if (upto == Upto::Slippage) {
    writer.write_slippage(slippage);
    writer.commit();
    return;
  }
  writer.begin_geodesics(d.table.max_distance());
  for (int block = 0; block < d.table.num_blocks(); ++block) writer.append_geodesic_block(d.table, block);
  writer.end_geodesics();
  writer.write_slippage(slippage);
  DiscreteRecord discrete;
  discrete.candidates = &d.candidates;
  discrete.epsilon = 0.03;
  writer.begin_discrete(discrete);
  writer.append_grown_map({0, 1, 0.5, -1, 0.125}, 3, 0.01, {{0, 1, 0.01f}, {1, 0, 0.02f}});
  writer.append_grown_map({1, 2, 1.5, 1, 0.25}, 2, 0.02, {{2, 2, 0.0f}});
  writer.end_discrete();
  writer.write_discrete_counts({{"maps", 2}, {"pairs", 3}});
  writer.write_embedding(d.embedding, d.embedding_eigenvalues, 0.75);
  writer.write_timing({{"read", 0.5}, {"geodesics", 1.25}});
  writer.commit();
}

}  // namespace

TEST_CASE("result reader reads back every group the writer writes", "[io][result_reader]") {
  TempDir tmp;
  const std::string path = tmp.file("out.h5");
  const Synthetic d;
  write_synthetic(path, d);
  const ResultFileReader file(path);
  CHECK(file.path() == path);

  CHECK(file.format_version() == kResultFormatVersion);
  const ResultHeader& h = file.header();
  CHECK(h.rsym_version == "9.9.9");
  CHECK(h.command_line == "rsym detect tetra.off");
  CHECK(h.created_utc == "2026-12-13T10:00:00Z");
  CHECK(h.input_path == "meshes/tetra.off");
  CHECK(h.input_sha256 == std::string(64, 'a'));
  CHECK(h.parameters_json == "{\"radius_fraction\": 0.1}");
  CHECK(h.area_scale == 2.5);
  CHECK(h.intrinsic_radius == 5.6);
  CHECK(h.radius == 0.56);
  CHECK(h.sample_spacing == 0.056);

  const ResultMesh& mesh = file.mesh();
  CHECK(mesh.mesh.vertices == d.mesh.vertices);
  CHECK(mesh.mesh.faces == d.mesh.faces);
  CHECK(mesh.input_vertex == d.input_vertex);
  CHECK(mesh.nearest_processed_vertex == d.nearest_processed_vertex);

  const ResultSamples& samples = file.samples();
  CHECK(samples.vertex == d.sample_vertex);
  CHECK(samples.tangent_frame == d.tangent_frames);
  REQUIRE(samples.boundary_distance.size() == 3);
  CHECK(samples.boundary_distance[0] == 0.75f);
  CHECK(std::isinf(samples.boundary_distance[1]));
  CHECK(samples.boundary_distance[2] == 2.0f);

  const ResultGeodesics& g = file.geodesics();
  CHECK(g.max_distance == 1.25);
  CHECK(g.offsets == std::vector<std::int64_t>{0, 2, 3, 3});
  CHECK(g.neighbor == std::vector<std::int32_t>{1, 2, 0});
  CHECK(g.distance == std::vector<float>{1.0f, 1.5f, 1.0f});
  REQUIRE(g.direction.size() == 6);
  const float* direction = d.table.row(0).direction;  // rows 0 and 1 are back to back in block 0
  CHECK(std::vector<float>(direction, direction + 6) == g.direction);
  CHECK(g.direction[0] == Approx(1));
  CHECK(g.direction[3] == Approx(std::sin(1.0)));
  CHECK(g.direction[4] == Approx(std::cos(2.0)));

  const ResultSlippage& s = file.slippage();
  CHECK(s.eigenvalues == d.eigenvalues);
  CHECK(s.slippability == d.slippability);
  CHECK(s.disk_size == d.disk_size);
  CHECK(s.mean_eigenvalue == d.mean_eigenvalue);
  CHECK(s.threshold == 0.02);
  CHECK(s.threshold_rule == "default rule");
  CHECK(s.normalization == kSlippageNormalization);
  CHECK(s.radius == 0.56);
  CHECK(s.disk_size_min == 3);
  CHECK(s.disk_size_max == 5);
  CHECK(s.disk_size_mean == 4.0);

  REQUIRE(file.has_discrete());
  const ResultDiscrete& discrete = file.discrete();
  CHECK(discrete.candidate_samples == std::vector<int>{0, 1});
  const CandidatePairTable& candidates = discrete.candidates;
  CHECK(candidates.source_sample == std::vector<std::int32_t>{0, 1});
  CHECK(candidates.target_sample == std::vector<std::int32_t>{1, 0});
  CHECK(candidates.wks_distance == std::vector<double>{0.125, 0.125});
  CHECK(candidates.context_distance == std::vector<double>{0.5, 0.25});
  const GrownMapTable& maps = discrete.maps;
  CHECK(maps.source_sample == std::vector<std::int32_t>{0, 1});
  CHECK(maps.target_sample == std::vector<std::int32_t>{1, 2});
  CHECK(maps.angle == std::vector<double>{0.5, 1.5});
  CHECK(maps.orientation == std::vector<std::int32_t>{-1, 1});
  CHECK(maps.region_size == std::vector<std::int32_t>{3, 2});
  CHECK(maps.max_stretch == std::vector<double>{0.01, 0.02});
  const SymmetricPairTable& pairs = discrete.pairs;
  CHECK(pairs.sample == std::vector<std::int32_t>{0, 1, 2});
  CHECK(pairs.image == std::vector<std::int32_t>{1, 0, 2});
  CHECK(pairs.map == std::vector<std::int32_t>{0, 0, 1});
  CHECK(pairs.stretch == std::vector<double>{double(0.01f), double(0.02f), 0});
  CHECK(discrete.epsilon == 0.03);
  CHECK(file.discrete_count("maps") == 2);
  CHECK(file.discrete_count("pairs") == 3);
  CHECK_FALSE(file.discrete_count("seeds"));

  REQUIRE(file.has_embedding());
  const ResultEmbedding& embedding = file.embedding();
  CHECK(embedding.coordinates == d.embedding);
  CHECK(embedding.eigenvalues == d.embedding_eigenvalues);
  CHECK(embedding.sigma == 0.75);

  const std::vector<std::optional<double>> seconds = file.stage_seconds({"read", "geodesics", "write"});
  REQUIRE(seconds.size() == 3);
  CHECK(seconds[0] == 0.5);
  CHECK(seconds[1] == 1.25);
  CHECK_FALSE(seconds[2]);

  const ResultSizes sizes = file.sizes();
  CHECK(sizes.input_vertices == 5);
  CHECK(sizes.vertices == 4);
  CHECK(sizes.faces == 4);
  CHECK(sizes.samples == 3);
  CHECK(sizes.table_entries == 3);
}

TEST_CASE("result reader reads a group without touching the others", "[io][result_reader]") {
  TempDir tmp;
  const std::string path = tmp.file("slippage_only.h5");
  const Synthetic d;
  write_synthetic(path, d, Upto::Slippage);
  const ResultFileReader file(path);
  CHECK(file.slippage().slippability == d.slippability);
  CHECK(file.mesh().mesh.faces == d.mesh.faces);
  CHECK_FALSE(file.has_discrete());
  CHECK_FALSE(file.has_embedding());
  CHECK(file.stage_seconds({"read"}) == std::vector<std::optional<double>>{std::nullopt});
  // The absent groups fail only when asked for, with one line naming the file.
  CHECK(invalid_input_message([&] { file.geodesics(); }) ==
        path + ": object /geodesics not found");
  CHECK(invalid_input_message([&] { file.discrete(); }) == path + ": dataset /discrete/pairs/sample not found");
  CHECK(invalid_input_message([&] { file.embedding(); }) ==
        path + ": no /sfe/embedding (the shape has no symmetric pairs, or the file predates the discrete stages)");
}

TEST_CASE("result reader errors: one line naming the file", "[io][result_reader][errors]") {
  TempDir tmp;
  const Synthetic d;

  const std::string missing = tmp.file("missing.h5");
  CHECK(invalid_input_message([&] { ResultFileReader{missing}; }) == missing + ": file not found");

  const std::string text = tmp.file("text.h5");
  std::ofstream(text) << "not HDF5\n";
  CHECK(invalid_input_message([&] { ResultFileReader{text}; }) == text + ": not an HDF5 file");

  SECTION("a file without /slippage") {
    const std::string path = tmp.file("no_slippage.h5");
    {
      ResultFileWriter writer(path);
      writer.write_header(d.header);
      writer.write_mesh(d.mesh, d.input_vertex, d.nearest_processed_vertex);
      writer.write_samples(d.sample_vertex, d.tangent_frames);
      writer.commit();
    }
    const ResultFileReader file(path);
    const std::string m = invalid_input_message([&] { file.slippage(); });
    CHECK(m == path + ": no /slippage/eigenvalues (not an rsym detect result?)");
    CHECK(m.find('\n') == std::string::npos);
  }
  // Writes `bad` and checks the one-line message `read` gives on it.
  const auto check_bad_file = [&](const Synthetic& bad, const std::string& name, auto read, const std::string& problem) {
    const std::string path = tmp.file(name);
    write_synthetic(path, bad);
    const ResultFileReader file(path);
    CHECK(invalid_input_message([&] { read(file); }) == path + ": " + problem);
  };
  const auto mesh = [](const ResultFileReader& file) { file.mesh(); };
  Synthetic bad;
  SECTION("a face index out of range") {
    bad.mesh.faces(2, 1) = 9;
    check_bad_file(bad, "bad_face.h5", mesh, "/mesh/faces has vertex index 9 out of range [0, 4)");
  }
  SECTION("a sample at a vertex that does not exist") {
    bad.sample_vertex[1] = 4;
    check_bad_file(bad, "bad_sample.h5", [](const ResultFileReader& file) { file.samples(); },
                   "/samples/vertex has vertex index 4 out of range");
  }
  SECTION("an input vertex mapped outside the mesh") {
    bad.nearest_processed_vertex[4] = -1;
    check_bad_file(bad, "bad_map.h5", mesh, "/mesh/nearest_processed_vertex entry 4 is -1, outside [0, 4)");
  }
  SECTION("a slippability class above 3") {
    bad.slippability[2] = 4;
    check_bad_file(bad, "bad_class.h5", [](const ResultFileReader& file) { file.slippage(); },
                   "/slippage/slippability has class 4");
  }
}

TEST_CASE("result updater rewrites what it names, in place", "[io][result_reader][updater]") {
  TempDir tmp;
  const std::string path = tmp.file("out.h5");
  const Synthetic d;
  write_synthetic(path, d);
  {
    ResultFileUpdater edit(path);
    edit.write_slippability({3, 3, 1}, 0.5, "rsym reclassify --threshold");
    edit.close();
  }
  {
    const ResultFileReader file(path);
    const ResultSlippage& s = file.slippage();
    CHECK(s.slippability == std::vector<std::uint8_t>{3, 3, 1});
    CHECK(s.threshold == 0.5);
    CHECK(s.threshold_rule == "rsym reclassify --threshold");
    CHECK(s.eigenvalues == d.eigenvalues);
    CHECK(s.disk_size == d.disk_size);
    CHECK(file.discrete().pairs.size() == 3);
  }
  {
    ResultFileUpdater edit(path);
    SymmetricPairTable outside;
    outside.push_back(0, 3, 0, 0);  // image 3: there are only 3 samples
    edit.write_discrete_pairs(outside);
    edit.remove_embedding();
    edit.close();
  }
  {
    const ResultFileReader file(path);  // closed before the next edit: HDF5 opens a file once
    CHECK_FALSE(file.has_embedding());
    CHECK(invalid_input_message([&] { file.discrete(); }) ==
          path + ": /discrete/pairs/image entry 0 is 3, outside [0, 3)");
  }
  {
    ResultFileUpdater edit(path);
    SymmetricPairTable unknown_map;
    unknown_map.push_back(0, 1, 2, 0);  // the file has maps 0 and 1
    edit.write_discrete_pairs(unknown_map);
    edit.close();
  }
  CHECK(invalid_input_message([&] { ResultFileReader(path).discrete(); }) ==
        path + ": /discrete/pairs/map entry 0 is 2, outside [0, 2)");
  {
    Hdf5Writer edit(path, Hdf5Writer::Mode::Edit);
    const std::vector<std::int32_t> two = {1, 1};  // the other pair columns have one entry
    edit.write_dataset("/discrete/pairs/map", two);
    edit.close();
  }
  CHECK(invalid_input_message([&] { ResultFileReader(path).discrete(); }) ==
        path + ": /discrete/pairs/map has 2 entries where the other columns of its table have 1");
  {
    ResultFileUpdater edit(path);
    edit.remove_discrete();
    edit.close();
  }
  CHECK_FALSE(ResultFileReader(path).has_discrete());
  const std::string missing = tmp.file("missing.h5");
  CHECK(invalid_input_message([&] { ResultFileUpdater{missing}; }) == missing + ": file not found");
}

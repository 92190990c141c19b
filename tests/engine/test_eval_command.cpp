// `rsym eval` end to end: a mirror-symmetric ellipsoid run through `rsym detect`, its ground
// truth written in two formats (involution, tosca-sym), a manifest, then the report. Checks
// that report.csv agrees with the kernel run on the same file (best of K, and the dense map's
// single image), that pairs within 2 r are left out and counted, that a missing shape and a
// file without /discrete are reported (not fatal), and that a bad truth file stops with a
// one-line error naming the file and line, exit code 3 and no report.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <sstream>

#include "engine/dataset_manifest.h"
#include "engine/exit_codes.h"
#include "io/hdf5_file.h"
#include "io/raster_image.h"
#include "io/result_schema.h"
#include "io/result_file.h"
#include "io/result_reader.h"
#include "io/symmetry_truth.h"
#include "kernels/disk_images.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/nearest_sample.h"
#include "kernels/shape_generators.h"
#include "kernels/symmetry_evaluation.h"
#include "tests/support/run_command.h"
#include "tests/support/mesh_files.h"
#include "tests/support/test_paths.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

// Index of the vertex nearest `point` (brute force; the meshes are small).
int nearest_vertex(const VertexMatrix& vertices, const Eigen::RowVector3d& point) {
  Eigen::Index best = 0;
  (vertices.rowwise() - point).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

// report.csv as maps from column name to value, one per row.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    if (header.empty()) {
      header = fields;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < fields.size(); ++k) row[header[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

const std::map<std::string, std::string>& row_of(const std::vector<std::map<std::string, std::string>>& rows,
                                                 const std::string& shape) {
  for (const auto& row : rows)
    if (row.at("shape") == shape) return row;
  FAIL("no report.csv row for " << shape);
  return rows.front();
}

// The shape's evaluation recomputed from its results file with the kernels, as rsym eval
// should do it: truth (input vertices) -> processed vertices; each sample's images those of the
// mapped disks containing it (mapped_disk_images on the file's table) -> evaluate_symmetry.
SymmetryEvaluationResult kernel_result(const fs::path& results, const std::vector<std::array<int, 2>>& input_pairs) {
  const ResultFileReader file(results.string());
  const TriangleMesh& mesh = file.mesh().mesh;
  const std::vector<int>& to_processed = file.mesh().nearest_processed_vertex;
  const std::vector<int>& samples = file.samples().vertex;
  const std::vector<std::uint8_t>& slippability = file.slippage().slippability;
  std::vector<std::vector<int>> images(samples.size());
  if (file.has_discrete()) {
    const SymmetricPairTable& rows = file.discrete().pairs;
    std::vector<int> every_sample(samples.size());
    std::iota(every_sample.begin(), every_sample.end(), 0);
    DiskImageOptions options;
    options.radius = file.header().radius;
    images = mapped_disk_images(read_geodesic_table(file), rows.sample, rows.image, rows.map,
                                file.discrete().maps.orientation, every_sample, options);
  }
  std::vector<std::array<int, 2>> pairs;
  for (const auto& [x, tx] : input_pairs) pairs.push_back({to_processed[x], to_processed[tx]});
  return evaluate_symmetry(HalfedgeMesh(mesh), pairs, samples, slippability, images);
}

// The input pairs rsym eval keeps at --min-pair-distance-factor `factor`: those farther apart
// than factor * r on the processed mesh.
std::vector<std::array<int, 2>> far_pairs(const fs::path& results, const std::vector<std::array<int, 2>>& input_pairs,
                                          double factor) {
  const ResultFileReader file(results.string());
  const std::vector<int>& to_processed = file.mesh().nearest_processed_vertex;
  std::vector<std::array<int, 2>> pairs;
  for (const auto& [x, tx] : input_pairs) pairs.push_back({to_processed[x], to_processed[tx]});
  const double near = factor * file.header().radius;
  const std::vector<double> distance = capped_pair_distances(HalfedgeMesh(file.mesh().mesh), pairs, near);
  std::vector<std::array<int, 2>> kept;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (!(distance[i] <= near)) kept.push_back(input_pairs[i]);
  return kept;
}

// The dense map's evaluation of input pairs, recomputed with the kernel: the prediction for x
// is its image under symmetry map 0, taken to the processed mesh.
PredictionEvaluationResult dense_result(const fs::path& results, const std::vector<std::array<int, 2>>& input_pairs) {
  const ResultFileReader file(results.string());
  const std::vector<int>& to_processed = file.mesh().nearest_processed_vertex;
  const std::vector<int>& image = file.discrete().symmetry_maps.at(0).image;
  std::vector<std::array<int, 2>> pairs;
  std::vector<int> prediction;
  for (const auto& [x, tx] : input_pairs) {
    pairs.push_back({to_processed[x], to_processed[tx]});
    prediction.push_back(image[x] < 0 ? -1 : to_processed[image[x]]);
  }
  return evaluate_predictions(HalfedgeMesh(file.mesh().mesh), pairs, prediction);
}

// Writes /discrete/symmetry_maps into a results file whose input mesh is `input`: map 0 the
// mirror x -> -x on the input vertices with y > 0 (-1 elsewhere: a partial domain), map 1 the
// same on y <= 0, or with second_mirrors_y the mirror y -> -y on every vertex.
void add_mirror_maps(const fs::path& results, const TriangleMesh& input, bool second_mirrors_y = false) {
  const int n = input.num_vertices();
  std::vector<std::int32_t> images(2 * static_cast<std::size_t>(n), -1);
  std::vector<std::int32_t> info = {-1, 0, 0, 0, -1, 0, 0, 0};
  for (int u = 0; u < n; ++u) {
    Eigen::RowVector3d mirror = input.vertices.row(u);
    mirror.x() = -mirror.x();
    const int image = nearest_vertex(input.vertices, mirror);
    // Map 0 on the half y > 0, map 1 on the other half: only together do they cover the mesh.
    // With second_mirrors_y, map 1 is instead the mirror y -> -y on the whole mesh.
    for (int g = 0; g < 2; ++g)
      if ((input.vertices(u, 1) > 0) == (g == 0) && !(g == 1 && second_mirrors_y))
        images[static_cast<std::size_t>(g) * n + u] = image, ++info[4 * g + 3];
    if (second_mirrors_y) {
      Eigen::RowVector3d other = input.vertices.row(u);
      other.y() = -other.y();
      images[static_cast<std::size_t>(n) + u] = nearest_vertex(input.vertices, other);
      ++info[7];
    }
  }
  Hdf5Writer edit(results.string(), Hdf5Writer::Mode::Edit);
  edit.write_dataset(result_schema::discrete::kSymmetryMaps, images, static_cast<std::size_t>(n));
  edit.write_dataset(result_schema::discrete::kSymmetryMapInfo, info, 4);
  edit.write_dataset(result_schema::discrete::kSymmetryMapMembers, std::vector<std::int32_t>{}, 3);
  edit.write_dataset(result_schema::discrete::kSymmetryMapDistortion, std::vector<double>{0.0, 0.0}, 1);
  edit.close();
}

// Adds /discrete/pairs to a results file: each sample paired with the sample nearest its
// mirror image (x -> -x), both directions, as rsym detect's discrete stage would.
void add_mirror_pairs(const fs::path& results) {
  SymmetricPairTable rows;
  bool has_map = false;  // the pairs name map 0: the file's own, or one added
  {
    const ResultFileReader file(results.string());
    has_map = file.has_discrete() && file.discrete().maps.size() > 0;
    const TriangleMesh& mesh = file.mesh().mesh;
    const std::vector<int>& samples = file.samples().vertex;
    const std::vector<int> nearest = nearest_sample_of_vertex(HalfedgeMesh(mesh), samples);
    for (std::size_t s = 0; s < samples.size(); ++s) {
      Eigen::RowVector3d mirror = mesh.vertices.row(samples[s]);
      mirror.x() = -mirror.x();
      const int image = nearest[nearest_vertex(mesh.vertices, mirror)];
      if (image == static_cast<int>(s)) continue;
      rows.push_back(static_cast<std::int32_t>(s), image, 0, 0.0);
    }
  }
  ResultFileUpdater edit(results.string());
  if (!has_map) {
    GrownMapTable one_map;
    one_map.push_back(rows.sample.at(0), rows.image.at(0), 0.0, -1, static_cast<std::int32_t>(rows.size()), 0.0);
    edit.write_discrete_maps(one_map);
  }
  edit.write_discrete_pairs(rows);
  edit.close();
}

// The data, manifest and pristine results shared by the sections (detect runs once per
// process): a triaxial ellipsoid, mirror symmetric about x = 0 (also y and z; the truth uses x),
// its truth as an involution and as tosca-sym lists, and its results under two sets.
struct EvalFixture {
  fs::path dir = fresh_directory("eval");
  fs::path data = dir / "data", pristine = dir / "pristine";
  TriangleMesh mesh = ellipsoid(1.2, 0.9, 0.6, 2000);
  std::vector<std::array<int, 2>> involution_pairs, tosca_pairs;
  long orbit_pairs = 0;  // ordered pairs of the 4-element orbits under the x and y mirrors

  EvalFixture() {
    fs::create_directories(data);
    write_off(data / "egg.off", mesh);
    // Truth: T(v) = vertex nearest the mirror image of v.
    std::vector<int> mirror(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      Eigen::RowVector3d p = mesh.vertices.row(v);
      p.x() = -p.x();
      mirror[v] = nearest_vertex(mesh.vertices, p);
    }
    std::ofstream sym_txt(data / "sym.txt");
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      char text[32];
      std::snprintf(text, sizeof text, "   %.7e", double(mirror[v] + 1));
      sym_txt << text;
      if (mirror[v] != v) involution_pairs.push_back({v, mirror[v]});
    }
    sym_txt << '\n';
    // tosca-sym: every 7th vertex with x > 0.1.
    std::ofstream vts(data / "egg.vts"), sym(data / "egg.sym.vts");
    for (int v = 0; v < mesh.num_vertices(); v += 7)
      if (mesh.vertices(v, 0) > 0.1) {
        vts << v + 1 << '\n';
        sym << mirror[v] + 1 << '\n';
        tosca_pairs.push_back({v, mirror[v]});
      }
    // The same pairs with every line listed twice, the second time with the vertex nearest the
    // true image (as TOSCA's lists map several lines to one vertex of the remeshed shape): one
    // image per point, listed twice.
    std::ofstream dup_vts(data / "egg.dup.vts"), dup_sym(data / "egg.dup.sym.vts");
    for (const std::array<int, 2>& pair : tosca_pairs) {
      int next = -1;
      for (int u = 0; u < mesh.num_vertices(); ++u)
        if (u != pair[1] && (next < 0 || (mesh.vertices.row(u) - mesh.vertices.row(pair[1])).norm() <
                                             (mesh.vertices.row(next) - mesh.vertices.row(pair[1])).norm()))
          next = u;
      dup_vts << pair[0] + 1 << '\n' << pair[0] + 1 << '\n';
      dup_sym << pair[1] + 1 << '\n' << next + 1 << '\n';
    }
    // landmark-orbits: 5 orbits {v, mirror_x(v), mirror_y(v), mirror_xy(v)}, so every landmark
    // has three true images (as the octopus' tentacle tips have seven).
    const auto image_under = [&](int v, bool flip_x, bool flip_y) {
      Eigen::RowVector3d p = mesh.vertices.row(v);
      if (flip_x) p.x() = -p.x();
      if (flip_y) p.y() = -p.y();
      return nearest_vertex(mesh.vertices, p);
    };
    std::ofstream landmarks(data / "egg.lmk"), orbits(data / "egg.sym.info");
    int landmark = 0;
    for (int v = 0, orbit = 0; v < mesh.num_vertices() && orbit < 5; ++v) {
      if (!(mesh.vertices(v, 0) > 0.3 && mesh.vertices(v, 1) > 0.3)) continue;
      for (int g = 0; g < 4; ++g) {
        landmarks << image_under(v, g & 1, g & 2) << '\n';
        orbits << landmark++ << (g < 3 ? ' ' : '\n');
      }
      orbit_pairs += 12;
      ++orbit;
    }
    orbits << '\n';
    std::ofstream manifest(dir / "datasets.txt");
    manifest << "# test manifest\n"
             << "mirror egg egg.off involution sym.txt\n"
             << "lists egg egg.off tosca-sym egg.vts,egg.sym.vts\n"
             << "lists absent egg.off tosca-sym egg.vts,egg.sym.vts\n"
             << "lists untruthed egg.off - -\n"
             << "orbits egg egg.off landmark-orbits egg.lmk,egg.sym.info\n"
             << "dups egg egg.off tosca-sym egg.dup.vts,egg.dup.sym.vts\n";
    for (const char* set : {"mirror", "lists"}) {
      fs::create_directories(pristine / set);
      const CommandResult detect = run_command(rsym_binary() + " detect -q " + (data / "egg.off").string() + " -o " +
                                                   (pristine / set / "egg.h5").string(),
                                               dir / "run");
      if (detect.exit_code != 0) throw std::runtime_error("rsym detect failed: " + detect.err);
    }
    for (const char* set : {"orbits", "dups"}) {
      fs::create_directories(pristine / set);
      fs::copy(pristine / "mirror" / "egg.h5", pristine / set / "egg.h5");
    }
  }
  ~EvalFixture() { fs::remove_all(dir); }
};

const EvalFixture& eval_fixture() {
  static const EvalFixture fixture;
  return fixture;
}

}  // namespace

TEST_CASE("eval reports recall consistent with the kernel, missing shapes and bad truth", "[engine][eval]") {
  const EvalFixture& f = eval_fixture();
  const fs::path& dir = f.dir;
  const fs::path& data = f.data;
  const auto& involution_pairs = f.involution_pairs;
  const auto& tosca_pairs = f.tosca_pairs;
  // Each section works on its own copy of the results.
  const fs::path results = dir / "RESULTS";
  fs::remove_all(results);
  fs::remove_all(dir / "report");
  fs::copy(f.pristine, results, fs::copy_options::recursive);
  // Every pair, as the kernel comparisons take them; the near-pair section sets the factor.
  const std::string eval_defaults = rsym_binary() + " eval " + results.string() + " " +
                                    (dir / "datasets.txt").string() + " --data-root " + data.string();
  const std::string eval = eval_defaults + " --min-pair-distance-factor 0";
  // Mirror pairs and maps written into SET's results, then `command` on that set alone.
  const auto eval_mirror_output = [&](const std::string& set, const std::string& command) {
    add_mirror_pairs(results / set / "egg.h5");
    add_mirror_maps(results / set / "egg.h5", f.mesh);
    const CommandResult r = run_command(command + " --only '" + set + "/*'", dir / "run");
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    return std::make_pair(r, read_csv(results / "eval" / "report.csv").at(0));
  };

  SECTION("a selection of no shape is a usage error") {
    const CommandResult r = run_command(eval + " --only 'nomatch/*'", dir / "run");
    CHECK(r.exit_code == kExitUsage);
    CHECK(r.err.rfind("rsym: error: ", 0) == 0);
    CHECK(r.err.find("selects none") != std::string::npos);
  }
  SECTION("without /discrete every pair counts as not recovered") {
    ResultFileUpdater edit((results / "mirror" / "egg.h5").string());
    edit.remove_discrete();
    edit.close();
    const CommandResult r = run_command(eval + " --only 'mirror/*'", dir / "run");
    INFO("stderr: " << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    const auto rows = read_csv(results / "eval" / "report.csv");
    REQUIRE(rows.size() == 1);
    const auto& row = row_of(rows, "egg");
    CHECK(row.at("status") == "no discrete output");
    CHECK(std::stol(row.at("truth_pairs")) == static_cast<long>(involution_pairs.size()));
    CHECK(std::stod(row.at("recall_0.2")) == 0.0);
    // No maps: nothing is covered, the dense recall is 0 and its precision undefined.
    CHECK(std::stol(row.at("symmetry_maps")) == 0);
    CHECK(std::stod(row.at("dense_recall_0.2")) == 0.0);
    CHECK(std::stod(row.at("dense_coverage")) == 0.0);
    CHECK(row.at("dense_precision_0.2").empty());
    CHECK(std::stod(row.at("pair_coverage")) == 0.0);
    CHECK(row.at("median_k").empty());
    CHECK(std::stol(row.at("near_pairs")) == 0);
  }

  SECTION("dense map, best of K and coverage; pairs within 2 r are left out and counted") {
    const fs::path file = results / "mirror" / "egg.h5";
    const auto [r, row] = eval_mirror_output("mirror", eval_defaults);
    const std::vector<std::array<int, 2>> kept = far_pairs(file, involution_pairs, 2.0);
    const long near = static_cast<long>(involution_pairs.size() - kept.size());
    // The pairs next to the mirror plane x = 0 are within 2 r; most are not.
    CHECK(near > 0);
    CHECK(near < static_cast<long>(involution_pairs.size()) / 2);
    CHECK(std::stol(row.at("near_pairs")) == near);
    CHECK(std::stol(row.at("truth_pairs")) == static_cast<long>(kept.size()));
    CHECK(std::stol(row.at("symmetry_maps")) == 2);

    const PredictionEvaluationResult dense = dense_result(file, kept);
    const SymmetryEvaluationResult best = kernel_result(file, kept);
    const double coverage = std::stod(row.at("dense_coverage"));
    const char* thresholds[] = {"0.05", "0.1", "0.2"};
    for (int k = 0; k < 3; ++k) {
      INFO("threshold " << thresholds[k]);
      const double dense_recall = std::stod(row.at(std::string("dense_recall_") + thresholds[k]));
      CHECK(dense_recall == Approx(dense.recall.overall.fraction[k]).margin(1e-6));
      CHECK(std::stod(row.at(std::string("recall_") + thresholds[k])) ==
            Approx(best.recall.overall.fraction[k]).margin(1e-6));
      // Recall = coverage x precision; neither exceeds the coverage.
      CHECK(dense_recall <= coverage + 1e-9);
      CHECK(dense_recall == Approx(coverage * std::stod(row.at(std::string("dense_precision_") + thresholds[k])))
                                .margin(1e-5));
      CHECK(std::stod(row.at(std::string("recall_") + thresholds[k])) >= 0.0);
    }
    // Map 0 covers the sources with y > 0; its mirror images are exact up to the vertex snap.
    long covered = 0;
    for (const auto& pair : kept) covered += f.mesh.vertices(pair[0], 1) > 0;
    CHECK(coverage == Approx(double(covered) / kept.size()).margin(1e-6));
    CHECK(coverage > 0.3);
    CHECK(coverage < 0.7);
    CHECK(std::stod(row.at("dense_precision_0.05")) > 0.95);
    // Best of maps: map 1 holds the other half, so the two together recover almost every pair.
    for (int k = 0; k < 3; ++k) {
      const double maps_recall = std::stod(row.at(std::string("maps_recall_") + thresholds[k]));
      CHECK(maps_recall >= std::stod(row.at(std::string("dense_recall_") + thresholds[k])));
      CHECK(maps_recall > 0.9);
    }
    // Best of K is at least the single nearest mirror sample: every sample has its pair.
    CHECK(std::stod(row.at("pair_coverage")) > 0.9);
    CHECK(std::stod(row.at("median_k")) >= 1.0);
    CHECK(r.out.find("near left out") != std::string::npos);
    CHECK(r.out.find("dense recall@0.2") != std::string::npos);
    CHECK(r.out.find("best-of-K recall@0.2") != std::string::npos);
    // One true image per point: the headline figure is the dense map's.
    CHECK(std::stol(row.at("several_image_pairs")) == 0);
    for (int k = 0; k < 3; ++k)
      CHECK(row.at(std::string("headline_recall_") + thresholds[k]) == row.at(std::string("dense_recall_") + thresholds[k]));
    const std::string md = read_text(results / "eval" / "report.md");
    CHECK(md.find("| near pairs left out | dense recall 0.05 / 0.1 / 0.2 | dense coverage | dense precision@0.2 | "
                  "best-of-K recall 0.05 / 0.1 / 0.2 | median K | pair coverage | symmetry maps |") != std::string::npos);

    // A larger factor leaves out more pairs; 0 keeps them all.
    const CommandResult wide = run_command(eval_defaults + " --only 'mirror/*' --min-pair-distance-factor 4", dir / "run");
    REQUIRE(wide.exit_code == kExitSuccess);
    const auto wide_row = read_csv(results / "eval" / "report.csv").at(0);
    const long wide_near = static_cast<long>(involution_pairs.size() - far_pairs(file, involution_pairs, 4.0).size());
    CHECK(wide_near > near);
    CHECK(std::stol(wide_row.at("near_pairs")) == wide_near);
    const CommandResult all = run_command(eval + " --only 'mirror/*'", dir / "run");
    REQUIRE(all.exit_code == kExitSuccess);
    CHECK(std::stol(read_csv(results / "eval" / "report.csv").at(0).at("near_pairs")) == 0);
  }

  SECTION("where the truth gives a point several images and the maps hold the same one, the headline figure is the best of K") {
    const auto row = eval_mirror_output("orbits", eval).second;
    REQUIRE(std::stol(row.at("truth_pairs")) == f.orbit_pairs);
    CHECK(std::stol(row.at("several_image_pairs")) == f.orbit_pairs);
    for (const char* t : {"0.05", "0.1", "0.2"}) {
      INFO("threshold " << t);
      // The pairs and both maps hold the same image, the x mirror: one of each landmark's three
      // images, so the headline is the pairs' best of K up to the maps' vertex snap.
      const double headline = std::stod(row.at(std::string("headline_recall_") + t));
      CHECK(headline >= std::stod(row.at(std::string("recall_") + t)) - 1e-9);
      CHECK(headline <= 1.0 / 3.0 + 1e-5);
      CHECK(std::stod(row.at(std::string("recall_") + t)) <= 1.0 / 3.0 + 1e-9);
    }
    CHECK(std::stod(row.at("recall_0.05")) > 0.25);
    // Every image chosen from is the x mirror of x, one of its true images: one place, right.
    CHECK(std::stod(row.at("several_image_places")) == 1.0);
    CHECK(std::stod(row.at("several_image_precision")) == 1.0);
    const std::string md = read_text(results / "eval" / "report.md");
    CHECK(md.find("## Headline recall per set") != std::string::npos);
    CHECK(md.find("| orbits | " + std::to_string(f.orbit_pairs) + " | " + std::to_string(f.orbit_pairs) + " (") !=
          std::string::npos);
  }

  SECTION("where the truth gives a point several images, the headline figure counts the symmetry maps' images too") {
    // The pairs and map 0 hold the x mirror, map 1 the y mirror: two of each landmark's three images.
    add_mirror_pairs(results / "orbits" / "egg.h5");
    add_mirror_maps(results / "orbits" / "egg.h5", f.mesh, true);
    const CommandResult r = run_command(eval + " --only 'orbits/*'", dir / "run");
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    const auto row = read_csv(results / "eval" / "report.csv").at(0);
    REQUIRE(std::stol(row.at("several_image_pairs")) == f.orbit_pairs);
    for (const char* t : {"0.05", "0.1", "0.2"}) {
      INFO("threshold " << t);
      const double headline = std::stod(row.at(std::string("headline_recall_") + t));
      const double pairs = std::stod(row.at(std::string("recall_") + t));
      const double maps = std::stod(row.at(std::string("maps_recall_") + t));
      CHECK(headline >= pairs - 1e-9);
      CHECK(headline >= maps - 1e-9);
      CHECK(headline <= 2.0 / 3.0 + 1e-5);  // the CSV has 6 digits
      CHECK(pairs <= 1.0 / 3.0 + 1e-9);
    }
    CHECK(std::stod(row.at("headline_recall_0.05")) > 0.55);
    // Two places, the two mirrors, both true images.
    CHECK(std::stod(row.at("several_image_places")) == 2.0);
    CHECK(std::stod(row.at("several_image_precision")) == 1.0);
    // K counts the pair images and the two maps' images: the median is at least 2.
    const std::string md = read_text(results / "eval" / "report.md");
    const std::size_t at = md.find("| orbits | " + std::to_string(f.orbit_pairs) + " | " + std::to_string(f.orbit_pairs) + " (");
    REQUIRE(at != std::string::npos);
    const std::size_t open = md.find('(', at);
    CHECK(std::stod(md.substr(open + 1)) >= 2.0);
  }

  SECTION("images within 2 r of each other are one image: the headline figure stays the dense map's") {
    const auto row = eval_mirror_output("dups", eval).second;
    REQUIRE(std::stol(row.at("truth_pairs")) > 0);
    CHECK(std::stol(row.at("several_image_pairs")) == 0);
    for (const char* t : {"0.05", "0.1", "0.2"})
      CHECK(row.at(std::string("headline_recall_") + t) == row.at(std::string("dense_recall_") + t));
    CHECK(std::stod(row.at("dense_recall_0.2")) > 0.3);
  }

  SECTION("with mirror pairs the report matches the kernel") {
    add_mirror_pairs(results / "mirror" / "egg.h5");
    add_mirror_pairs(results / "lists" / "egg.h5");
    const CommandResult r = run_command(eval + " -o " + (dir / "report").string(), dir / "run");
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    for (const char* name : {"report.md", "report.csv", "curves.png", "curves_nonslippable.png", "slippability.png"})
      CHECK(fs::exists(dir / "report" / name));
    const RasterImage curves = read_png((dir / "report" / "curves.png").string());
    CHECK(curves.width() > 100);

    const auto rows = read_csv(dir / "report" / "report.csv");
    REQUIRE(rows.size() == 6);
    const struct {
      const char* set;
      const std::vector<std::array<int, 2>>* pairs;
    } cases[] = {{"mirror", &involution_pairs}, {"lists", &tosca_pairs}};
    for (const auto& c : cases) {
      INFO("set " << c.set);
      const auto& row = *std::find_if(rows.begin(), rows.end(), [&](const auto& row) {
        return row.at("set") == c.set && row.at("shape") == "egg";
      });
      CHECK(row.at("status") == "ok");
      const SymmetryEvaluationResult expected = kernel_result(results / c.set / "egg.h5", *c.pairs);
      CHECK(std::stol(row.at("truth_pairs")) == static_cast<long>(c.pairs->size()));
      const char* thresholds[] = {"0.05", "0.1", "0.2"};
      for (int k = 0; k < 3; ++k) {
        CHECK(std::stod(row.at(std::string("recall_") + thresholds[k])) ==
              Approx(expected.recall.overall.fraction[k]).margin(1e-6));
        for (int t = 0; t < 4; ++t) {
          const std::string column = "recall_slip" + std::to_string(t) + "_" + thresholds[k];
          if (expected.recall.by_slippability[t].pairs == 0) CHECK(row.at(column).empty());
          else CHECK(std::stod(row.at(column)) == Approx(expected.recall.by_slippability[t].fraction[k]).margin(1e-6));
        }
      }
      // Mirror images of samples are within a sample spacing of the true image.
      CHECK(expected.recall.overall.fraction[0] > 0.95);
      long class_pairs = 0;
      for (int t = 0; t < 4; ++t) class_pairs += std::stol(row.at("pairs_slip" + std::to_string(t)));
      CHECK(class_pairs == static_cast<long>(c.pairs->size()));
    }
    CHECK(row_of(rows, "absent").at("status") == "missing");
    CHECK(row_of(rows, "untruthed").at("status") == "no ground truth");
    const std::string md = read_text(dir / "report" / "report.md");
    CHECK(md.find("lists/absent: missing") != std::string::npos);
    CHECK(md.find("## Shapes of mirror") != std::string::npos);
  }

  SECTION("--max-pairs evaluates an evenly spread subset") {
    add_mirror_pairs(results / "mirror" / "egg.h5");
    const CommandResult r = run_command(eval + " --only 'mirror/*' --max-pairs 50", dir / "run");
    INFO("stderr: " << r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    const auto row = read_csv(results / "eval" / "report.csv").at(0);
    CHECK(std::stol(row.at("truth_pairs")) == 50);
    CHECK(std::stol(row.at("truth_pairs_total")) == static_cast<long>(involution_pairs.size()));
    std::vector<std::array<int, 2>> subset;
    for (std::size_t k = 0; k < 50; ++k) subset.push_back(involution_pairs[k * involution_pairs.size() / 50]);
    const SymmetryEvaluationResult expected = kernel_result(results / "mirror" / "egg.h5", subset);
    CHECK(std::stod(row.at("recall_0.05")) == Approx(expected.recall.overall.fraction[0]).margin(1e-6));
    CHECK(std::stol(row.at("pairs_slip0")) == expected.recall.by_slippability[0].pairs);
  }

  SECTION("a bad truth file: one-line error naming file and line, exit 3, no report") {
    // A copy of the tosca lists with one more line whose image id is out of range.
    fs::copy_file(data / "egg.vts", data / "bad.vts", fs::copy_options::overwrite_existing);
    fs::copy_file(data / "egg.sym.vts", data / "bad.sym.vts", fs::copy_options::overwrite_existing);
    std::ofstream(data / "bad.sym.vts", std::ios::app) << "99999999\n";
    std::ofstream(data / "bad.vts", std::ios::app) << "1\n";
    std::ofstream(dir / "bad-truth.txt") << "mirror egg egg.off involution sym.txt\n"
                                         << "lists egg egg.off tosca-sym bad.vts,bad.sym.vts\n";
    const CommandResult r = run_command(rsym_binary() + " eval " + results.string() + " " +
                                            (dir / "bad-truth.txt").string() + " --data-root " + data.string() +
                                            " -o " + (dir / "bad").string(),
                                        dir / "run");
    CHECK(r.exit_code == kExitInvalidInput);
    std::string message = r.err;
    while (!message.empty() && message.back() == '\n') message.pop_back();
    CHECK(message.find('\n') == std::string::npos);
    CHECK(message.find("bad.sym.vts:" + std::to_string(tosca_pairs.size() + 1) + ":") != std::string::npos);
    CHECK(message.find("out of range") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "bad" / "report.md"));
  }

  SECTION("an unknown truth format names the manifest line") {
    std::ofstream(dir / "bad.txt") << "mirror egg egg.off mirror-sym sym.txt\n";
    const CommandResult r = run_command(rsym_binary() + " eval " + results.string() + " " +
                                            (dir / "bad.txt").string() + " --data-root " + data.string(),
                                        dir / "run");
    CHECK(r.exit_code == kExitInvalidInput);
    CHECK(r.err.find("bad.txt:1: unknown truth format 'mirror-sym'") != std::string::npos);
  }
}

// The real benchmark truth (when the data is on this machine; skipped otherwise): every shape
// of datasets.txt has truth files that parse against its mesh and give pairs.
TEST_CASE("a batch of several scales: one file per shape, its summary and eval by scale, resume by scales",
          "[engine][eval][scales]") {
  const EvalFixture& f = eval_fixture();
  const fs::path results = f.dir / "SCALES";
  fs::remove_all(results);
  const std::string common = " " + (f.dir / "datasets.txt").string() + " --data-root " + f.data.string() +
                             " --only 'mirror/*'";
  const std::string batch = rsym_binary() + " batch" + common + " -o " + results.string() + " --max-seeds-grown 4";
  const CommandResult first = run_command(batch + " --radius-fraction 0.3,0.2", f.dir / "batch");
  INFO(first.out << first.err);
  REQUIRE(first.exit_code == kExitSuccess);
  const fs::path file = results / "mirror" / "egg.h5";
  REQUIRE(ResultFileReader(file.string()).scale_count() == 2);
  CHECK(ResultFileReader(file.string(), 1).header().radius < ResultFileReader(file.string(), 0).header().radius);
  std::ifstream summary_in(results / "summary.ndjson");
  const std::string record((std::istreambuf_iterator<char>(summary_in)), std::istreambuf_iterator<char>());
  CHECK(record.find("\"scales\": [{\"radius_fraction\": 0.3, \"counts\": {") != std::string::npos);
  CHECK(record.find("{\"radius_fraction\": 0.2, \"counts\": {") != std::string::npos);
  CHECK(record.find("\"parameters\": {\"target_area\": 100, \"radius_fraction\": 0.3,") != std::string::npos);

  // --resume keeps a file of the same scales and redoes one whose scales changed.
  const CommandResult same = run_command(batch + " --radius-fraction 0.3,0.2 --resume", f.dir / "batch");
  CHECK(same.exit_code == kExitSuccess);
  CHECK(same.out.find("1 up to date, 0 to run") != std::string::npos);
  const CommandResult other = run_command(batch + " --radius-fraction 0.3 --resume --max-candidates 0", f.dir / "batch");
  CHECK(other.exit_code == kExitSuccess);
  CHECK(other.out.find("has 2 scale(s), the run 1") != std::string::npos);
  CHECK(ResultFileReader(file.string()).scale_count() == 1);
  const CommandResult again = run_command(batch + " --radius-fraction 0.3,0.2", f.dir / "batch");
  REQUIRE(again.exit_code == kExitSuccess);

  // eval: one report per scale, named by its radius fraction; --scale K one of them.
  const std::string eval = rsym_binary() + " eval " + results.string() + common;
  const CommandResult both = run_command(eval, f.dir / "eval");
  INFO(both.out << both.err);
  REQUIRE(both.exit_code == kExitSuccess);
  CHECK(both.out.find("r0.3 mirror/egg: ") != std::string::npos);
  CHECK(both.out.find("r0.2 mirror/egg: ") != std::string::npos);
  const auto row = [](const fs::path& csv) { return read_csv(csv).at(0); };
  const auto coarse = row(results / "eval" / "r0.3" / "report.csv"), fine = row(results / "eval" / "r0.2" / "report.csv");
  CHECK(coarse.at("status") == "ok");
  CHECK(fine.at("status") == "ok");
  CHECK(std::stol(fine.at("samples")) > std::stol(coarse.at("samples")));
  const CommandResult one = run_command(eval + " --scale 1 -o " + (f.dir / "scale1").string(), f.dir / "eval");
  REQUIRE(one.exit_code == kExitSuccess);
  auto alone = row(f.dir / "scale1" / "report.csv");
  for (const auto& [column, value] : fine) {
    INFO(column);
    if (column.find("seconds") == std::string::npos) CHECK(alone.at(column) == value);  // times differ
  }
  const CommandResult missing = run_command(eval + " --scale 2", f.dir / "eval");
  CHECK(missing.exit_code == kExitInvalidInput);
  CHECK(missing.err.find("not scale 2") != std::string::npos);
}

TEST_CASE("every ground truth of datasets.txt parses against its mesh", "[engine][eval][datasets]") {
  const std::string manifest_path = std::string(rsym_test::source_dir()) + "/datasets.txt";
  const DatasetManifest manifest = read_dataset_manifest(manifest_path);
  // Without ../shared/datasets the default root falls back to the manifest's own directory,
  // which exists but holds no meshes: test for the data itself.
  REQUIRE_FALSE(manifest.entries.empty());
  if (!fs::exists(resolve_data_path(manifest.default_data_root, manifest.entries.front().mesh_path))) {
    WARN("no benchmark data under " << manifest.default_data_root << ": skipped");
    return;
  }
  std::map<std::string, long> pairs_per_set;
  for (const ManifestEntry& entry : manifest.entries) {
    INFO(entry.key());
    // Vertex count from the OFF header ("OFF" then V F E).
    std::ifstream off(resolve_data_path(manifest.default_data_root, entry.mesh_path));
    std::string magic;
    long vertices = 0;
    off >> magic >> vertices;
    REQUIRE(magic == "OFF");
    std::vector<std::string> files;
    for (const std::string& file : entry.truth_files) files.push_back(resolve_data_path(manifest.default_data_root, file));
    const SymmetryTruth truth = read_symmetry_truth(entry.truth_format, files, vertices);
    CHECK(!truth.pairs.empty());
    pairs_per_set[entry.set] += static_cast<long>(truth.pairs.size());
  }
  // Known totals: KIDS' involution has 465 fixed points (two meshes), SCAPE's 14 bilateral
  // landmark pairs give 28 ordered pairs (12 poses).
  CHECK(pairs_per_set["kids"] == 2 * (59727 - 465));
  CHECK(pairs_per_set["scape"] == 12 * 28);
}

// The discrete stage on real data, at the defaults (skipped without the benchmark data): three
// TOSCA shapes through `rsym batch` and `rsym eval`, pairs within 2 r left out. Both reference
// poses have an exact mirror, so the dense map is right almost everywhere; the floors of 0.8
// (dense) and 0.4 (best of K) per shape leave room for small changes and fail on a large loss
// of recall (docs/RESULTS.md has the measured figures). Their assembled maps are near an
// isometry (distortion <= spectral_map_above r) and stay first; victoria12 is posed so that its
// least distorted assembled map is above that bound and far from the mirror on much of the
// surface: the spectral involution (no members) is tried, kept, and goes first, the assembled
// map after it.
TEST_CASE("TOSCA david0, michael0 and victoria12 at the defaults: at least 80 % dense recall",
          "[engine][eval][datasets]") {
  const DatasetManifest manifest = read_dataset_manifest(std::string(rsym_test::source_dir()) + "/datasets.txt");
  if (!fs::exists(resolve_data_path(manifest.default_data_root, "tosca_isometric/vtx_5k/david0.off"))) {
    WARN("no benchmark data under " << manifest.default_data_root << ": skipped");
    return;
  }
  const fs::path dir = fresh_directory("eval-tosca");
  const fs::path results = dir / "RESULTS";
  {  // the two shapes' lines of datasets.txt
    std::ifstream in(std::string(rsym_test::source_dir()) + "/datasets.txt");
    std::ofstream out(dir / "datasets.txt");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("tosca_isometric david0 ", 0) == 0 || line.rfind("tosca_isometric michael0 ", 0) == 0 ||
          line.rfind("tosca_isometric victoria12 ", 0) == 0)
        out << line << "\n";
  }
  const std::string common = " " + (dir / "datasets.txt").string() + " --data-root " + manifest.default_data_root;
  const CommandResult batch = run_command(rsym_binary() + " batch" + common + " -o " + results.string(), dir / "batch");
  INFO("batch stderr: " << batch.err);
  REQUIRE(batch.exit_code == kExitSuccess);
  const CommandResult eval = run_command(rsym_binary() + " eval " + results.string() + common, dir / "eval");
  INFO("eval stderr: " << eval.err);
  REQUIRE(eval.exit_code == kExitSuccess);
  const auto rows = read_csv(results / "eval" / "report.csv");
  REQUIRE(rows.size() == 3);
  for (const char* shape : {"david0", "michael0"}) {
    INFO(shape);
    CHECK(std::stod(row_of(rows, shape).at("recall_0.2")) >= 0.4);
    CHECK(std::stod(row_of(rows, shape).at("dense_recall_0.2")) >= 0.8);
  }
  for (const char* shape : {"david0", "michael0"}) {
    const ResultFileReader reader((results / "tosca_isometric" / (std::string(shape) + ".h5")).string());
    REQUIRE_FALSE(reader.discrete().symmetry_maps.empty());
    CHECK_FALSE(reader.discrete().symmetry_maps[0].members.empty());
  }
  CHECK(std::stod(row_of(rows, "victoria12").at("dense_recall_0.2")) >= 0.8);
  const ResultFileReader victoria12((results / "tosca_isometric" / "victoria12.h5").string());
  REQUIRE(victoria12.discrete().symmetry_maps.size() >= 2);
  CHECK(victoria12.discrete().symmetry_maps[0].members.empty());
  CHECK_FALSE(victoria12.discrete().symmetry_maps[1].members.empty());
}

// The discrete-symmetry stages of `rsym detect` end to end (paper Section 4): on the generated
// body with 5 identical arms, every ordered pair of arm tips is reported (epsilon, r)-symmetric
// with the image within 2 sample spacings of the true tip, straight and bent (the analysis is
// intrinsic); the tips form one class of the symmetry-factored embedding; at r = 0.4 R a tripod
// of identical arms pairs its tips, and the same tripod with distinct arms (no repeated parts)
// reports no pair farther apart than 2r; on a polyhedron whose isometry group is D5, 95 % of
// the pairs are images under D5 and the symmetry maps reproduce its 9 elements; results do not
// depend on threads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <fstream>
#include <cmath>
#include <filesystem>
#include <map>

#include <Eigen/Core>

#include "engine/exit_codes.h"
#include "io/result_reader.h"
#include "kernels/shape_generators.h"
#include "tests/support/ply_file.h"
#include "tests/support/shape_checks.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

// What the tests read back from a results file.
struct DiscreteOutput {
  std::vector<double> vertices;          // V x 3
  std::vector<std::int32_t> sample_vertex;
  std::vector<std::int32_t> nearest_processed_vertex;
  std::vector<std::int64_t> offsets;     // the geodesic table (CSR, within 2 r)
  std::vector<std::int32_t> neighbor;
  std::vector<float> distance;
  SymmetricPairTable pairs;              // /discrete/pairs
  Eigen::MatrixXd embedding;             // S x k (0 x 0 without pairs)
  double r = 0;

  int sample_of_vertex(int v) const {
    const auto it = std::find(sample_vertex.begin(), sample_vertex.end(), v);
    return it == sample_vertex.end() ? -1 : static_cast<int>(it - sample_vertex.begin());
  }
  // d(a, b) from row a of the table; +inf beyond 2 r.
  double table_distance(int a, int b) const {
    if (a == b) return 0;
    for (auto j = offsets[a]; j < offsets[a + 1]; ++j)
      if (neighbor[j] == b) return distance[j];
    return INFINITY;
  }
  // The actual spacing: the median over samples of the nearest neighbour's distance.
  double spacing() const {
    std::vector<double> nearest;
    for (std::size_t s = 0; s + 1 < offsets.size(); ++s) {
      double d = INFINITY;
      for (auto j = offsets[s]; j < offsets[s + 1]; ++j) d = std::min<double>(d, distance[j]);
      if (std::isfinite(d)) nearest.push_back(d);
    }
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    return nearest[nearest.size() / 2];
  }
  std::vector<int> images_of(int sample) const {
    std::vector<int> images;
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (pairs.sample[p] == sample) images.push_back(pairs.image[p]);
    return images;
  }
  double sfe_distance(int a, int b) const { return (embedding.row(a) - embedding.row(b)).norm(); }
};

DiscreteOutput read_output(const fs::path& path) {
  const ResultFileReader file(path.string());
  DiscreteOutput out;
  const VertexMatrix& vertices = file.mesh().mesh.vertices;  // row-major
  out.vertices.assign(vertices.data(), vertices.data() + vertices.size());
  out.sample_vertex = file.samples().vertex;
  out.nearest_processed_vertex = file.mesh().nearest_processed_vertex;
  const ResultGeodesics& geodesics = file.geodesics();
  out.offsets = geodesics.offsets;
  out.neighbor = geodesics.neighbor;
  out.distance = geodesics.distance;
  out.pairs = file.discrete().pairs;
  if (file.has_embedding()) out.embedding = file.embedding().coordinates;  // absent when no pair was found
  out.r = file.header().radius;
  return out;
}

// Runs detect once per (shape, options) for the whole test binary.
const fs::path& detect_output(const std::string& builtin, const std::string& options = "--threads 2") {
  static std::map<std::string, fs::path> done;
  const std::string key = builtin + options;
  auto it = done.find(key);
  if (it != done.end()) return it->second;
  const fs::path dir = fresh_directory("discrete-" + std::to_string(done.size()));
  const fs::path out = dir / "out.h5";
  const CommandResult r = run_command(rsym_binary() + " detect -q builtin:" + builtin + " " + options + " -o " +
                                          out.string(),
                                      dir / "run");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  return done.emplace(key, out).first->second;
}

// Every ordered pair of tips has an image within 2 spacings of the true tip. offset[i] (none:
// all 0) is how far tip i's sample lies from the tip itself: an image within 2 spacings of
// that sample's true image (offset[i] from tip j, the arms being rigid copies) lies within
// 2 spacings + offset[i] + offset[j] of tip j's sample, and that bound is what is checked.
void require_every_tip_pair(const DiscreteOutput& out, const std::vector<int>& tips,
                            const std::vector<double>& offset = {}) {
  const double spacing = out.spacing();
  auto offset_of = [&](std::size_t i) { return offset.empty() ? 0.0 : offset.at(i); };
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const std::vector<int> images = out.images_of(tips[i]);
    for (std::size_t j = 0; j < tips.size(); ++j) {
      if (i == j) continue;
      double nearest = INFINITY;
      for (int image : images) nearest = std::min(nearest, out.table_distance(tips[j], image));
      const double bound = 2 * spacing + offset_of(i) + offset_of(j);
      INFO("tip " << i << " -> tip " << j << ": " << images.size() << " images, nearest to tip " << j
                  << "'s sample " << nearest / spacing << " spacings (bound " << bound / spacing << ")");
      CHECK(nearest <= bound);
    }
  }
}

// The sample nearest each tip (Euclidean, in the processed mesh's coordinates; at under a
// spacing, the geodesic distance) and, in `offset`, how far it lies from the tip.
std::vector<int> nearest_tip_samples(const DiscreteOutput& out, const ArmsBody& body, std::vector<double>& offset) {
  std::vector<int> tips;
  offset.clear();
  for (int v : body.tip_vertices) {
    const Eigen::Vector3d tip = Eigen::Map<const Eigen::Vector3d>(&out.vertices[3 * out.nearest_processed_vertex.at(v)]);
    int best = -1;
    double best_distance = INFINITY;
    for (std::size_t s = 0; s < out.sample_vertex.size(); ++s) {
      const double d = (Eigen::Map<const Eigen::Vector3d>(&out.vertices[3 * out.sample_vertex[s]]) - tip).norm();
      if (d < best_distance) best = static_cast<int>(s), best_distance = d;
    }
    REQUIRE(best >= 0);
    tips.push_back(best);
    offset.push_back(best_distance);
  }
  return tips;
}

// The samples nearest the arms body's tips (its generator's tip vertices, input numbering).
std::vector<int> tip_samples(const DiscreteOutput& out, const ArmsBody& body) {
  std::vector<double> offset;
  return nearest_tip_samples(out, body, offset);
}

}  // namespace

// On the 5.8k-vertex built-in every vertex is a sample and epsilon = 2 spacings = r / 2.2 (the
// sample nearest each tip stands in for it, so the test needs no tip to be a sample). The
// tips' own maps need epsilon of at least 1 spacing (at 0.8 spacings 13 of the 20 ordered pairs
// fail, at 1 spacing one does): the tips' copies are sampled differently.
TEST_CASE("arms: every ordered pair of tips is (epsilon, r)-symmetric, images within 2 spacings",
          "[engine][discrete]") {
  const DiscreteOutput out = read_output(detect_output("arms"));
  const ArmsBody body = arms_body(5, 1, 6000);
  REQUIRE(out.nearest_processed_vertex.size() == static_cast<std::size_t>(body.mesh.num_vertices()));
  std::vector<double> offset;
  const std::vector<int> tips = nearest_tip_samples(out, body, offset);
  require_every_tip_pair(out, tips, offset);
}

TEST_CASE("arms: the tips form one class of the symmetry-factored embedding", "[engine][discrete][sfe]") {
  const DiscreteOutput out = read_output(detect_output("arms"));
  const std::vector<int> tips = tip_samples(out, arms_body(5, 1, 6000));
  // The body's centre: the sample nearest the centroid of the vertices.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  const std::size_t num_vertices = out.vertices.size() / 3;
  for (std::size_t v = 0; v < num_vertices; ++v) centroid += Eigen::Map<const Eigen::Vector3d>(&out.vertices[3 * v]);
  centroid /= static_cast<double>(num_vertices);
  int centre = 0;
  double best = INFINITY;
  for (std::size_t s = 0; s < out.sample_vertex.size(); ++s) {
    const double d = (Eigen::Map<const Eigen::Vector3d>(&out.vertices[3 * out.sample_vertex[s]]) - centroid).norm();
    if (d < best) best = d, centre = static_cast<int>(s);
  }
  // The body: every sample farther than 2r from every tip (table distances reach 2r, so a
  // sample without a table entry to any tip is that far from all of them).
  std::vector<int> body_samples;
  for (std::size_t s = 0; s < out.sample_vertex.size(); ++s) {
    bool far_from_tips = true;
    for (int t : tips) far_from_tips = far_from_tips && !(out.table_distance(t, static_cast<int>(s)) <= 2 * out.r);
    if (far_from_tips) body_samples.push_back(static_cast<int>(s));
  }
  REQUIRE(body_samples.size() > out.sample_vertex.size() / 2);
  double tip_to_tip = 0, tip_to_centre = INFINITY, tip_to_body = INFINITY;
  for (int a : tips) {
    for (int b : tips) tip_to_tip = std::max(tip_to_tip, out.sfe_distance(a, b));
    tip_to_centre = std::min(tip_to_centre, out.sfe_distance(a, centre));
    for (int s : body_samples) tip_to_body = std::min(tip_to_body, out.sfe_distance(a, s));
  }
  INFO("SFE distance: tip to tip at most " << tip_to_tip << ", tip to body centre at least " << tip_to_centre
                                           << ", tip to any of " << body_samples.size() << " body samples at least "
                                           << tip_to_body);
  // One class: the tips lie much closer to each other than any tip lies to any body sample.
  // (Against the centre alone this read 0.0016 / 15 in the source-by-source seed order and
  // 0.49 / 4.0 with sources taking turns; against the whole body 0.0016 / 0.013 and 0.49 / 2.67.)
  CHECK(tip_to_body > 0);
  CHECK(tip_to_tip < 0.25 * tip_to_body);
  CHECK(tip_to_tip < 0.25 * tip_to_centre);
}

TEST_CASE("export --field sfe colours the other tips blue and the body red, as Fig. 5", "[engine][discrete][sfe]") {
  const fs::path& results = detect_output("arms");
  const DiscreteOutput out = read_output(results);
  const std::vector<int> tips = tip_samples(out, arms_body(5, 1, 6000));
  const fs::path dir = fresh_directory("export-sfe");
  const fs::path ply = dir / "sfe.ply";
  const int from = out.sample_vertex[tips[0]];
  const CommandResult r = run_command(rsym_binary() + " export " + results.string() + " --field sfe --from " +
                                          std::to_string(from) + " -o " + ply.string(),
                                      dir / "run");
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  // The PLY is on the input's vertex ids (the generated mesh is not remeshed).
  const PlyData data = read_ply(ply);
  REQUIRE(r.out.find("input vertex ids") != std::string::npos);
  const std::vector<int>& input_vertex = ResultFileReader(results.string()).mesh().input_vertex;
  const std::size_t num_vertices = out.vertices.size() / 3;
  REQUIRE(data.vertex.at("red").size() == num_vertices);
  std::vector<std::array<int, 3>> colour(num_vertices);
  for (std::size_t v = 0; v < num_vertices; ++v)
    colour[v] = {int(data.vertex.at("red")[v]), int(data.vertex.at("green")[v]), int(data.vertex.at("blue")[v])};
  for (int tip : tips) {
    const auto& c = colour[input_vertex[out.sample_vertex[tip]]];
    INFO("tip vertex colour " << c[0] << "," << c[1] << "," << c[2]);
    CHECK(c[2] > c[0]);  // blue: SFE distance near 0
  }
  long red = 0;
  for (const auto& c : colour) red += c[0] > 2 * c[2];
  CHECK(red > static_cast<long>(num_vertices) / 4);  // most of the body is far in SFE distance

  const CommandResult missing_from =
      run_command(rsym_binary() + " export " + results.string() + " --field sfe -o " + (dir / "x.ply").string(), dir / "run");
  CHECK(missing_from.exit_code == kExitUsage);
  CHECK_FALSE(fs::exists(dir / "x.ply"));
}

TEST_CASE("arms bent into different poses: the tip pairs are still found (intrinsic)",
          "[engine][discrete]") {
    const DiscreteOutput out = read_output(detect_output("arms-bent"));
  const ArmsBody body = arms_body(5, 1, 6000, builtin_arm_bend_angles());
  std::vector<double> offset;
  const std::vector<int> tips = nearest_tip_samples(out, body, offset);
  require_every_tip_pair(out, tips, offset);
}

// builtin:polyhedron-dihedral (kernels/primitive_shapes.h) has the isometry group D5 and no
// other partial symmetry at the defaults: flat faces between cone points whose deficits and
// distances differ from orbit to orbit. The processed mesh keeps its z axis (scaling and a
// shift along it), about which tests/support/shape_checks.h gives D5's elements.
TEST_CASE("the D5 polyhedron: 95 % of the pairs are images under D5, and the symmetry maps are its elements",
          "[engine][discrete]") {
  const fs::path& path = detect_output("polyhedron-dihedral");
  const ResultFileReader file(path.string());
  const ResultMesh& mesh = file.mesh();
  const ResultDiscrete& discrete = file.discrete();
  const std::vector<int>& sample_vertex = file.samples().vertex;
  const double spacing = discrete.epsilon / 2;  // epsilon is 2 spacings at the defaults
  auto position = [&](int vertex) -> Eigen::Vector3d { return mesh.mesh.vertices.row(vertex).transpose(); };
  const std::vector<Eigen::Matrix3d> group = dihedral_elements();
  REQUIRE(group.size() == 9);

  // Precision: a pair (s, f(s)) is right when f(s) lies within 2 spacings of g(s) for some g.
  const SymmetricPairTable& pairs = discrete.pairs;
  REQUIRE(pairs.size() > 10000);
  std::size_t right = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Eigen::Vector3d x = position(sample_vertex[pairs.sample[p]]);
    const Eigen::Vector3d y = position(sample_vertex[pairs.image[p]]);
    double nearest = INFINITY;
    for (const Eigen::Matrix3d& g : group) nearest = std::min(nearest, (g * x - y).norm());
    right += nearest <= 2 * spacing;
  }
  const double precision = static_cast<double>(right) / pairs.size();
  INFO(pairs.size() << " pairs, " << precision << " within 2 spacings of an element of D5");
  CHECK(precision >= 0.95);

  // Every element is some symmetry map: it sends 90 % of that map's domain within 2 spacings
  // of the element's image (on the input vertices, through their nearest processed vertex).
  REQUIRE(discrete.has_symmetry_maps);
  for (std::size_t e = 0; e < group.size(); ++e) {
    double best = 0;
    for (const SymmetryMapRecord& map : discrete.symmetry_maps) {
      std::size_t domain = 0, agree = 0;
      for (std::size_t v = 0; v < map.image.size(); ++v) {
        if (map.image[v] < 0) continue;
        ++domain;
        const Eigen::Vector3d x = position(mesh.nearest_processed_vertex[v]);
        const Eigen::Vector3d y = position(mesh.nearest_processed_vertex[static_cast<std::size_t>(map.image[v])]);
        agree += (group[e] * x - y).norm() <= 2 * spacing;
      }
      if (domain > 0) best = std::max(best, static_cast<double>(agree) / domain);
    }
    INFO("element " << e << " of D5 (" << discrete.symmetry_maps.size() << " symmetry maps): best agreement " << best);
    CHECK(best >= 0.9);
  }
}

// The tripods are made for r = 0.4 R (kernels/shape_generators.h): there every r-disk holds part
// of the hub or of a tip cap. Their meshes are finer than the sample spacing, so a tip is
// rarely a sample: the sample nearest it stands in (require_every_tip_pair's offsets).
const char* const kTripodOptions = "--threads 2 --radius-fraction 0.4";

TEST_CASE("tripod with identical arms (r = 0.4 R): every ordered pair of tips is (epsilon, r)-symmetric",
          "[engine][discrete]") {
  const DiscreteOutput out = read_output(detect_output("tripod", kTripodOptions));
  std::vector<double> offset;
  const std::vector<int> tips = nearest_tip_samples(out, tripod(TripodArms::identical), offset);
  require_every_tip_pair(out, tips, offset);
}

// The control for the test above: the same hub, angles and scale, but arms of distinct
// thickness, so that no non-slippable disk has an (epsilon, r)-symmetric partner farther than
// 2 r (the argument is in kernels/shape_generators.h). The run must not be vacuous: the tips
// are non-slippable, candidate pairs survive the pruning, and their seeds are grown; growth
// stops before any disk can be reported. (The built-in bumpy sphere cannot serve: measured
// from its table, its far disks lie within epsilon of a round sphere's, so by Definition 2
// they are symmetric; docs/DISCRETE.md, "The shape without repeated parts".)
TEST_CASE("a shape without repeated parts reports no pair farther apart than 2r", "[engine][discrete]") {
  const fs::path& results = detect_output("tripod-distinct", kTripodOptions);
  const DiscreteOutput out = read_output(results);
  const ResultFileReader file(results.string());
  const std::vector<std::uint8_t>& slippability = file.slippage().slippability;
  std::vector<double> offset;
  for (int tip : nearest_tip_samples(out, tripod(TripodArms::distinct), offset)) CHECK(slippability.at(tip) == 0);
  const std::int64_t kept = file.discrete_count("pairs_after_pruning").value_or(-1);
  const std::int64_t grown = file.discrete_count("seeds_grown").value_or(-1);
  const std::int64_t grown_samples = file.discrete_count("samples_grown").value_or(-1);
  INFO(kept << " candidate pairs kept, " << grown << " seeds grown over " << grown_samples << " samples");
  CHECK(kept > 0);
  CHECK(grown > 0);
  CHECK(grown_samples > grown);  // the regions did grow beyond their seeds

  const double two_r = 2 * out.r;
  long far_pairs = 0;
  for (std::size_t p = 0; p < out.pairs.size(); ++p) {
    const int a = out.pairs.sample[p], b = out.pairs.image[p];
    // Table rows reach 2 r: a pair missing from the row is farther apart than 2 r.
    if (!(out.table_distance(a, b) <= two_r)) ++far_pairs;
  }
  INFO(out.pairs.size() << " pairs reported in all");
  CHECK(far_pairs == 0);
}

TEST_CASE("discrete stages give identical results for 1 and 2 threads", "[engine][discrete][determinism]") {
  // Capped so the run is short: the cap counts seeds in seed order, never per thread.
  const ResultFileReader one(detect_output("arms", "--threads 1 --max-seeds-grown 200").string()),
      two(detect_output("arms", "--threads 2 --max-seeds-grown 200").string());
  const auto same = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
  };
  CHECK(one.discrete().candidates == two.discrete().candidates);
  CHECK(one.discrete().maps == two.discrete().maps);
  CHECK(one.discrete().pairs == two.discrete().pairs);
  CHECK(same(one.embedding().coordinates, two.embedding().coordinates));
  CHECK(same(one.embedding().eigenvalues, two.embedding().eigenvalues));
  CHECK(one.discrete().pairs.size() > 0);
}

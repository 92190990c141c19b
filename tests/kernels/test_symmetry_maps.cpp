// Symmetry maps assembled from partial maps (kernels/symmetry_maps.h), on a ring of samples
// whose symmetries are known exactly: rotations x -> x + k and mirrors x -> k - x (mod N).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "kernels/halfedge_mesh.h"
#include "kernels/primitive_shapes.h"
#include "kernels/symmetry_maps.h"

namespace {

using rsym::GeodesicRow;
using rsym::GeodesicTable;

constexpr int kRing = 120;

int wrap(int x) { return ((x % kRing) + kRing) % kRing; }

// Ring distance, one unit per step; rows reach 10 steps.
GeodesicTable ring_table() {
  std::vector<GeodesicRow> rows(kRing);
  for (int i = 0; i < kRing; ++i)
    for (int k = 0; k < kRing; ++k) {
      const int d = std::min(wrap(k - i), wrap(i - k));
      if (k == i || d > 10) continue;
      rows[i].neighbor.push_back(k);
      rows[i].distance.push_back(static_cast<float>(d));
      rows[i].angle.push_back(0.0f);
    }
  return GeodesicTable::from_rows(std::move(rows), 10.0);
}

// A partial map on the arc [begin, begin + length): x -> x + shift (mirror: shift - x), with
// `noise` added to every seventh image (an image off by that many steps).
struct Arc {
  std::vector<int> region, image;
};
Arc arc(int begin, int length, int shift, bool mirror, int noise = 0) {
  Arc a;
  for (int i = 0; i < length; ++i) {
    const int x = wrap(begin + i);
    a.region.push_back(x);
    a.image.push_back(wrap((mirror ? shift - x : x + shift) + (i % 7 == 0 ? noise : 0)));
  }
  return a;
}

rsym::SymmetryMapOptions options(double min_domain = 0.0) {
  rsym::SymmetryMapOptions o;
  o.agreement_distance = 2.5;
  o.min_domain_fraction = min_domain;
  return o;
}

// The fraction of the map's domain whose image is within `tolerance` steps of x + shift
// (mirror: shift - x).
double agreement(const rsym::SymmetryMap& map, int shift, bool mirror, int tolerance = 0) {
  int domain = 0, agree = 0;
  for (int x = 0; x < kRing; ++x) {
    if (map.image[x] < 0) continue;
    ++domain;
    const int expected = wrap(mirror ? shift - x : x + shift);
    if (std::min(wrap(map.image[x] - expected), wrap(expected - map.image[x])) <= tolerance) ++agree;
  }
  return domain ? double(agree) / domain : 0.0;
}

}  // namespace

TEST_CASE("partial maps of one rotation merge into one map over their union", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  // Two arcs of the rotation by 30 that overlap on 20 samples, and one that does not touch
  // them: only the overlapping ones can be recognised as one symmetry.
  const Arc a = arc(0, 60, 30, false), b = arc(40, 50, 30, false), c = arc(100, 15, 30, false);
  const std::vector<rsym::PartialMapView> views = {{1, &a.region, &a.image}, {1, &b.region, &b.image},
                                                   {1, &c.region, &c.image}};
  const std::vector<rsym::SymmetryMap> maps = rsym::assemble_symmetry_maps(table, views, options());
  // a + b (and their inverses, the rotation by -30, over the shifted union), then c and its inverse.
  REQUIRE(maps.size() == 4);
  CHECK(maps[0].domain_size == 90);
  CHECK(maps[1].domain_size == 90);
  const bool first_forward = agreement(maps[0], 30, false) == 1.0;
  CHECK(agreement(maps[first_forward ? 0 : 1], 30, false) == 1.0);
  CHECK(agreement(maps[first_forward ? 1 : 0], -30, false) == 1.0);
  CHECK(maps[0].members.size() == 2);
  CHECK(maps[2].domain_size == 15);
  CHECK(maps[3].domain_size == 15);
  // Every sample of a domain has exactly one image, and the counts say so.
  for (const rsym::SymmetryMap& map : maps) {
    int domain = 0;
    for (int y : map.image) domain += y >= 0;
    CHECK(domain == map.domain_size);
  }
}

TEST_CASE("a map that disagrees, or has the other orientation, stays separate", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  const Arc rotation = arc(0, 80, 30, false);
  const Arc other_rotation = arc(20, 60, 45, false);  // same domain part, images 15 steps away
  const Arc mirror = arc(10, 70, 50, true);           // orientation reversing
  const std::vector<rsym::PartialMapView> views = {
      {1, &rotation.region, &rotation.image}, {1, &other_rotation.region, &other_rotation.image},
      {-1, &mirror.region, &mirror.image}};
  const std::vector<rsym::SymmetryMap> maps = rsym::assemble_symmetry_maps(table, views, options());
  int rotations_by_30 = 0, rotations_by_45 = 0, mirrors = 0;
  for (const rsym::SymmetryMap& map : maps) {
    if (map.orientation == -1) {
      ++mirrors;
      CHECK(agreement(map, 50, true) == 1.0);
      continue;
    }
    if (agreement(map, 30, false) == 1.0) ++rotations_by_30;
    if (agreement(map, 45, false) == 1.0) ++rotations_by_45;
    CHECK(map.members.size() == 1);  // no rotation joined another
  }
  CHECK(rotations_by_30 == 1);
  CHECK(rotations_by_45 == 1);
  // The mirror x -> 50 - x is an involution: it and its inverse agree and merge.
  CHECK(mirrors == 1);
}

TEST_CASE("noisy members join within the tolerance; the largest member's images win", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  const Arc large = arc(0, 70, 40, false);
  const Arc noisy = arc(50, 40, 40, false, 2);  // every seventh image 2 steps off: still agrees
  const Arc far_off = arc(60, 40, 40, false, 8);  // every seventh image 8 steps off: 1 in 7 disagree
  const std::vector<rsym::PartialMapView> views = {
      {1, &large.region, &large.image}, {1, &noisy.region, &noisy.image}, {1, &far_off.region, &far_off.image}};
  const std::vector<rsym::SymmetryMap> maps = rsym::assemble_symmetry_maps(table, views, options());
  const rsym::SymmetryMap& forward = agreement(maps[0], 40, false, 8) > 0.5 ? maps[0] : maps[1];
  // All three join (6 of 7 of the far-off member's checked samples agree: above 80 %).
  CHECK(forward.members.size() == 3);
  CHECK(forward.domain_size == 100);
  // Where the large map has an image, it is the one kept: exact on [0, 70).
  for (int x = 0; x < 70; ++x) CHECK(forward.image[x] == wrap(x + 40));
}

TEST_CASE("only maps covering min_domain_fraction of the samples are reported", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  const Arc most = arc(0, 100, 60, false), piece = arc(0, 30, 17, false);
  const std::vector<rsym::PartialMapView> views = {{1, &most.region, &most.image}, {1, &piece.region, &piece.image}};
  const std::vector<rsym::SymmetryMap> maps = rsym::assemble_symmetry_maps(table, views, options(0.5));
  // The rotation by 60 = its own inverse on the ring of 120: one map over every sample.
  REQUIRE(maps.size() == 1);
  CHECK(maps[0].domain_size == kRing);
  CHECK(agreement(maps[0], 60, false) == 1.0);
  CHECK(rsym::assemble_symmetry_maps(table, {{1, &piece.region, &piece.image}}, options(0.5)).empty());
}

TEST_CASE("assemble_symmetry_maps rejects bad input", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  const Arc a = arc(0, 10, 5, false);
  std::vector<int> short_image(a.image.begin(), a.image.end() - 1), out_of_range = a.image;
  out_of_range[3] = kRing;
  CHECK_THROWS_AS(rsym::assemble_symmetry_maps(table, {{1, &a.region, &short_image}}, options()), std::invalid_argument);
  CHECK_THROWS_AS(rsym::assemble_symmetry_maps(table, {{1, &a.region, &out_of_range}}, options()),
                  std::invalid_argument);
  rsym::SymmetryMapOptions bad = options();
  bad.agreement_distance = 0;
  CHECK_THROWS_AS(rsym::assemble_symmetry_maps(table, {{1, &a.region, &a.image}}, bad), std::invalid_argument);
  bad = options();
  bad.min_agreement = 1.5;
  CHECK_THROWS_AS(rsym::assemble_symmetry_maps(table, {{1, &a.region, &a.image}}, bad), std::invalid_argument);
}

// Whole-surface distortion on an ellipsoid with axes a > b > c: the mirrors in its coordinate
// planes are isometries, a quarter turn about z (x -> y, which maps the a axis onto b) is not.
namespace {

// The image of every vertex under `transform`: the vertex nearest the transformed position.
std::vector<int> vertex_map(const rsym::TriangleMesh& mesh, Eigen::Vector3d (*transform)(const Eigen::Vector3d&)) {
  std::vector<int> image(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = transform(mesh.vertices.row(v).transpose());
    double best = 1e300;
    for (int u = 0; u < mesh.num_vertices(); ++u) {
      const double d = (mesh.vertices.row(u).transpose() - p).squaredNorm();
      if (d < best) {
        best = d;
        image[static_cast<std::size_t>(v)] = u;
      }
    }
  }
  return image;
}

Eigen::Vector3d mirror_x(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }
Eigen::Vector3d quarter_turn(const Eigen::Vector3d& p) { return {-p.y(), p.x(), p.z()}; }

}  // namespace

TEST_CASE("measure_symmetry_map_distortion keeps the isometries of an ellipsoid", "[symmetry_maps]") {
  const rsym::TriangleMesh triangles = rsym::ellipsoid(1.2, 0.9, 0.6, 1200);
  const rsym::HalfedgeMesh mesh(triangles);
  std::vector<int> sample_vertex(static_cast<std::size_t>(triangles.num_vertices()));
  for (std::size_t v = 0; v < sample_vertex.size(); ++v) sample_vertex[v] = static_cast<int>(v);
  rsym::SymmetryMap mirror, turn, half;
  mirror.orientation = -1;
  mirror.image = vertex_map(triangles, mirror_x);
  turn.image = vertex_map(triangles, quarter_turn);
  half = mirror;  // the mirror on x > 0.3 only: an isometry of less than half the surface
  for (int v = 0; v < triangles.num_vertices(); ++v)
    if (triangles.vertices(v, 0) <= 0.3) half.image[static_cast<std::size_t>(v)] = -1;
  std::vector<rsym::SymmetryMap> maps{turn, half, mirror};
  rsym::SymmetryMapOptions options;
  options.agreement_distance = 0.1;
  rsym::measure_symmetry_map_distortion(mesh, sample_vertex, maps, options);
  REQUIRE(maps.size() == 3);
  // Least distorted first; the quarter turn moves far pairs by a sizeable part of the axes, and
  // the partial mirror leaves most of the surface unmapped, which counts as distorted.
  CHECK(maps[0].orientation == -1);
  CHECK(maps[0].image == mirror.image);
  CHECK(maps[0].distortion < 0.03);
  CHECK(maps[1].orientation == 1);
  CHECK(maps[1].distortion > 0.06);
  CHECK(maps[1].distortion > 3 * maps[0].distortion);
  CHECK(maps[2].image == half.image);
  CHECK(std::isinf(maps[2].distortion));
  options.max_distortion = 0.05;
  std::vector<rsym::SymmetryMap> kept{turn, half, mirror};
  rsym::measure_symmetry_map_distortion(mesh, sample_vertex, kept, options);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].image == mirror.image);
  // Bad options and a map that is not one image per sample.
  options.max_distortion = -1;
  CHECK_THROWS_AS(rsym::measure_symmetry_map_distortion(mesh, sample_vertex, kept, options), std::invalid_argument);
  options.max_distortion = 0;
  options.distortion_landmarks = 0;
  CHECK_THROWS_AS(rsym::measure_symmetry_map_distortion(mesh, sample_vertex, kept, options), std::invalid_argument);
  options.distortion_landmarks = 3;
  kept[0].image.pop_back();
  CHECK_THROWS_AS(rsym::measure_symmetry_map_distortion(mesh, sample_vertex, kept, options), std::invalid_argument);
}

namespace {

// The dense map x -> x + shift (mirror: shift - x) on the whole ring.
rsym::SymmetryMap ring_map(int shift, bool mirror) {
  rsym::SymmetryMap map;
  map.orientation = mirror ? -1 : 1;
  for (int x = 0; x < kRing; ++x) map.image.push_back(wrap(mirror ? shift - x : x + shift));
  map.domain_size = kRing;
  map.members = {{mirror ? 1 : 0, 1}};
  return map;
}

}  // namespace

TEST_CASE("compositions of a rotation and a mirror fill in their dihedral group", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  // The rotation by 30 (order 4) and the mirror x -> -x generate D4: the rotations by 30, 60,
  // 90 and the mirrors x -> k - x for k = 0, 30, 60, 90, seven elements besides the identity.
  const std::vector<rsym::SymmetryMap> found = {ring_map(30, false), ring_map(0, true)};
  const std::vector<rsym::SymmetryMap> added = rsym::compose_symmetry_maps(table, found, options(0.5), 100);
  REQUIRE(added.size() == 5);
  std::vector<std::pair<int, bool>> elements;  // (shift, mirror) of each new map
  for (const rsym::SymmetryMap& map : added) {
    CHECK(map.domain_size == kRing);
    CHECK(map.distortion == -1);
    CHECK(map.members.size() >= 2);
    int matched = 0;
    for (int shift : {0, 30, 60, 90})
      for (bool mirror : {false, true})
        if (agreement(map, shift, mirror) == 1.0) {
          ++matched;
          elements.emplace_back(shift, mirror);
          CHECK(map.orientation == (mirror ? -1 : 1));
        }
    CHECK(matched == 1);
  }
  std::sort(elements.begin(), elements.end());
  const std::vector<std::pair<int, bool>> expected = {{30, true}, {60, false}, {60, true}, {90, false}, {90, true}};
  CHECK(elements == expected);  // neither the identity nor the two inputs again

  // At most max_new are added; the first ones are the compositions of the inputs themselves.
  CHECK(rsym::compose_symmetry_maps(table, found, options(0.5), 2).size() == 2);
  // The mirror alone composes only to the identity: nothing new.
  CHECK(rsym::compose_symmetry_maps(table, {ring_map(0, true)}, options(0.5), 100).empty());
}

TEST_CASE("a composition over less than min_domain_fraction of the samples is not kept", "[symmetry_maps]") {
  const GeodesicTable table = ring_table();
  rsym::SymmetryMap half = ring_map(30, false);  // the rotation by 30 on x < 70 only
  for (int x = 70; x < kRing; ++x) half.image[x] = -1;
  half.domain_size = 70;
  // half o half is defined where x < 70 and x + 30 < 70: 40 samples, a third of the ring.
  CHECK(rsym::compose_symmetry_maps(table, {half}, options(0.5), 100).empty());
  CHECK(rsym::compose_symmetry_maps(table, {half}, options(0.3), 100).size() == 1);  // half o (half o half) covers 10
  rsym::SymmetryMap short_map = half;
  short_map.image.pop_back();
  CHECK_THROWS_AS(rsym::compose_symmetry_maps(table, {short_map}, options(0.5), 100), std::invalid_argument);
}

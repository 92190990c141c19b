// The one geodesic table: row look-up, the distance order, the stored directions, and blocks
// filled in any order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include "kernels/errors.h"
#include "kernels/geodesic_table.h"
#include "kernels/shape_generators.h"

using namespace rsym;

namespace {

GeodesicRow random_row(std::mt19937& random, int size, int range) {
  GeodesicRow row;
  for (int i = 0; i < size; ++i) row.neighbor.push_back(static_cast<int>(random() % range));
  std::sort(row.neighbor.begin(), row.neighbor.end());
  row.neighbor.erase(std::unique(row.neighbor.begin(), row.neighbor.end()), row.neighbor.end());
  std::uniform_real_distribution<float> distance(0.0f, 1.0f), angle(0.0f, 6.28f);
  for (std::size_t j = 0; j < row.neighbor.size(); ++j) {
    // Repeated distances exercise the neighbour tie-break of the distance order.
    row.distance.push_back(j % 5 == 0 ? 0.5f : distance(random));
    row.angle.push_back(angle(random));
  }
  return row;
}

}  // namespace

TEST_CASE("GeodesicTable::Row::find agrees with std::lower_bound on sorted rows", "[geodesic-table]") {
  // find is a branch-free binary search (growth's hot loop); the reference is the standard
  // library's, on rows of every size from empty to a few hundred entries.
  std::mt19937 random(7);
  long checked = 0, found = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const GeodesicTable table = GeodesicTable::from_rows({random_row(random, trial % 300, 1000)}, 1.0);
    const GeodesicTable::Row& row = table.row(0);
    for (int k = -1; k <= 1000; k += 1 + trial % 7) {
      const auto it = std::lower_bound(row.neighbor.begin(), row.neighbor.end(), k);
      const int expected = (it != row.neighbor.end() && *it == k) ? static_cast<int>(it - row.neighbor.begin()) : -1;
      REQUIRE(row.find(k) == expected);
      REQUIRE(table.find(0, k) == expected);
      ++checked;
      found += expected >= 0;
    }
  }
  CHECK(found > checked / 10);  // both outcomes are exercised
  CHECK(found < checked);
}

TEST_CASE("GeodesicTable stores each row's entries, directions and distance order", "[geodesic-table]") {
  std::mt19937 random(3);
  std::vector<GeodesicRow> rows;
  for (int i = 0; i < 50; ++i) rows.push_back(random_row(random, i % 40, 200));
  rows[7].boundary_distance = 0.25f;
  const std::vector<GeodesicRow> expected = rows;
  const GeodesicTable table = GeodesicTable::from_rows(rows, 1.0);
  REQUIRE(table.num_rows() == 50);
  long long entries = 0;
  for (int i = 0; i < table.num_rows(); ++i) {
    const GeodesicTable::Row& row = table.row(i);
    REQUIRE(row.size() == expected[i].neighbor.size());
    entries += static_cast<long long>(row.size());
    CHECK(std::equal(row.neighbor.begin(), row.neighbor.end(), expected[i].neighbor.begin()));
    CHECK(std::equal(row.distance.begin(), row.distance.end(), expected[i].distance.begin()));
    CHECK(std::equal(row.angle.begin(), row.angle.end(), expected[i].angle.begin()));
    CHECK(row.boundary_distance == expected[i].boundary_distance);
    for (std::size_t j = 0; j < row.size(); ++j) {
      // The direction is the float cosine and sine of the float angle, bit for bit.
      CHECK(row.direction[2 * j] == std::cos(expected[i].angle[j]));
      CHECK(row.direction[2 * j + 1] == std::sin(expected[i].angle[j]));
    }
    // by_distance is a permutation of the entries in (distance, neighbour) order.
    std::vector<int> order(row.by_distance, row.by_distance + row.size());
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> identity(row.size());
    std::iota(identity.begin(), identity.end(), 0);
    CHECK(sorted == identity);
    for (std::size_t q = 1; q < order.size(); ++q) {
      const int u = order[q - 1], v = order[q];
      CHECK((row.distance[u] < row.distance[v] ||
             (row.distance[u] == row.distance[v] && row.neighbor[u] < row.neighbor[v])));
    }
    // copy_row gives the row back.
    const GeodesicRow copy = table.copy_row(i);
    CHECK(copy.neighbor == expected[i].neighbor);
    CHECK(copy.distance == expected[i].distance);
  }
  CHECK(table.num_entries() == entries);
  CHECK(table.entry_bytes() >= static_cast<std::size_t>(entries) * GeodesicTable::kBytesPerEntry);
  CHECK(GeodesicTable::kBytesPerEntry == 24);
  // from_rows links the reverse directions: 8 bytes more per entry.
  CHECK(table.has_reverse_directions());
  CHECK(table.entry_bytes() >= static_cast<std::size_t>(entries) * (GeodesicTable::kBytesPerEntry + 8));
}

TEST_CASE("GeodesicTable blocks filled in any order give the table of one block", "[geodesic-table]") {
  const HalfedgeMesh mesh(icosphere(1.0, 800));
  std::vector<int> samples;
  for (int v = 0; v < mesh.num_vertices(); v += 3) samples.push_back(v);
  const GeodesicTable whole = compute_geodesic_table(mesh, samples, {0.6, static_cast<int>(samples.size())});
  REQUIRE(whole.num_blocks() == 1);
  GeodesicTable blocks(static_cast<int>(samples.size()), 17, 0.6);
  REQUIRE(blocks.num_blocks() == (static_cast<int>(samples.size()) + 16) / 17);
  const std::vector<int> sample_of = sample_of_vertex(mesh.num_vertices(), samples);
  LocalGeodesicSolver solver(mesh);
  for (int b = blocks.num_blocks() - 1; b >= 0; --b) compute_geodesic_block(solver, samples, sample_of, b, blocks);
  REQUIRE(blocks.num_entries() == whole.num_entries());
  REQUIRE(whole.num_entries() > 1000);
  CHECK(whole.has_reverse_directions());
  CHECK_FALSE(blocks.has_reverse_directions());
  blocks.link_reverse_directions();
  REQUIRE(blocks.has_reverse_directions());
  long long one_sided = 0;
  for (int i = 0; i < whole.num_rows(); ++i) {
    const GeodesicTable::Row &a = whole.row(i), &b = blocks.row(i);
    REQUIRE(a.size() == b.size());
    CHECK(std::equal(a.neighbor.begin(), a.neighbor.end(), b.neighbor.begin()));
    CHECK(std::memcmp(a.distance.data(), b.distance.data(), 4 * a.size()) == 0);
    CHECK(std::memcmp(a.direction, b.direction, 8 * a.size()) == 0);
    CHECK(std::memcmp(a.reverse_direction, b.reverse_direction, 8 * a.size()) == 0);
    CHECK(std::equal(a.by_distance, a.by_distance + a.size(), b.by_distance));
    // The reverse direction of (i, k) is k's direction toward i, or (0, 0) without that entry.
    for (std::size_t j = 0; j < b.size(); ++j) {
      const GeodesicTable::Row& back_row = blocks.row(b.neighbor[j]);
      const int back = back_row.find(i);
      const float ux = back >= 0 ? back_row.direction[2 * back] : 0.0f;
      const float uy = back >= 0 ? back_row.direction[2 * back + 1] : 0.0f;
      one_sided += back < 0;
      CHECK(b.reverse_direction[2 * j] == ux);
      CHECK(b.reverse_direction[2 * j + 1] == uy);
    }
  }
  CHECK(one_sided < whole.num_entries() / 10);
  // A block's entries are its rows' entries back to back.
  long long total = 0;
  for (int b = 0; b < blocks.num_blocks(); ++b) {
    const GeodesicTable::BlockEntries entries = blocks.block_entries(b);
    std::size_t at = 0;
    for (int i = blocks.block_begin(b); i < blocks.block_end(b); ++i) {
      const GeodesicTable::Row& row = blocks.row(i);
      CHECK(std::equal(row.neighbor.begin(), row.neighbor.end(), entries.neighbor.begin() + at));
      at += row.size();
    }
    CHECK(at == entries.neighbor.size());
    total += static_cast<long long>(at);
  }
  CHECK(total == blocks.num_entries());
  CHECK(effective_sample_spacing(blocks) == effective_sample_spacing(whole));
}

TEST_CASE("restrict_geodesic_table gives the table the kept samples would have had", "[geodesic-table]") {
  const HalfedgeMesh mesh(icosphere(1.0, 800));
  std::vector<int> samples, kept, kept_vertices;
  for (int v = 0; v < mesh.num_vertices(); v += 2) samples.push_back(v);
  for (int k = 0; k < static_cast<int>(samples.size()); k += 3) kept.push_back(k), kept_vertices.push_back(samples[k]);
  const GeodesicTable all = compute_geodesic_table(mesh, samples, {0.6, 64});
  const GeodesicTable restricted = restrict_geodesic_table(all, kept, 10);
  const GeodesicTable direct = compute_geodesic_table(mesh, kept_vertices, {0.6, 10});
  REQUIRE(restricted.num_rows() == static_cast<int>(kept.size()));
  CHECK(restricted.num_blocks() == direct.num_blocks());
  CHECK(restricted.max_distance() == all.max_distance());
  REQUIRE(restricted.has_reverse_directions());
  REQUIRE(restricted.num_entries() == direct.num_entries());
  REQUIRE(direct.num_entries() > 500);
  for (int i = 0; i < direct.num_rows(); ++i) {
    const GeodesicTable::Row &a = restricted.row(i), &b = direct.row(i);
    REQUIRE(a.size() == b.size());
    CHECK(std::equal(a.neighbor.begin(), a.neighbor.end(), b.neighbor.begin()));
    CHECK(std::memcmp(a.distance.data(), b.distance.data(), 4 * a.size()) == 0);
    CHECK(std::memcmp(a.angle.data(), b.angle.data(), 4 * a.size()) == 0);
    CHECK(std::memcmp(a.reverse_direction, b.reverse_direction, 8 * a.size()) == 0);
    CHECK(std::equal(a.by_distance, a.by_distance + a.size(), b.by_distance));
  }
  CHECK_THROWS_AS(restrict_geodesic_table(all, {3, 2}, 10), InvalidInputException);
  CHECK_THROWS_AS(restrict_geodesic_table(all, {all.num_rows()}, 10), InvalidInputException);
}

TEST_CASE("GeodesicTable rejects rows whose arrays differ in length and blocks of the wrong size",
          "[geodesic-table]") {
  GeodesicRow bad;
  bad.neighbor = {1, 2};
  bad.distance = {0.1f};
  bad.angle = {0.0f, 1.0f};
  CHECK_THROWS_AS(GeodesicTable::from_rows({bad}, 1.0), InvalidInputException);
  GeodesicTable table(10, 4, 1.0);
  std::vector<GeodesicRow> three(3);
  CHECK_THROWS_AS(table.set_block(0, three), InvalidInputException);
  std::vector<GeodesicRow> two(2);
  CHECK_NOTHROW(table.set_block(2, two));  // the last block holds rows 8 and 9
  // A row's own distance order must hold one index per entry, each within the row.
  GeodesicRow ordered;
  ordered.neighbor = {1, 2, 3};
  ordered.distance = {0.3f, 0.1f, 0.2f};
  ordered.angle = {0.0f, 1.0f, 2.0f};
  ordered.by_distance = {1, 2};
  std::vector<GeodesicRow> block(4, GeodesicRow{});
  block[0] = ordered;
  CHECK_THROWS_AS(table.set_block(0, block), InvalidInputException);
  ordered.by_distance = {1, 2, 3};
  block[0] = ordered;
  CHECK_THROWS_AS(table.set_block(0, block), InvalidInputException);
  ordered.by_distance = {1, 2, 0};
  block[0] = ordered;
  CHECK_NOTHROW(table.set_block(0, block));
  CHECK(std::vector<int>(table.row(0).by_distance, table.row(0).by_distance + 3) == std::vector<int>{1, 2, 0});
}

TEST_CASE("GeodesicTable::keep_only_distances keeps what the embedding reads", "[geodesic-table]") {
  const HalfedgeMesh mesh(icosphere(1.0, 600));
  std::vector<int> samples;
  for (int v = 0; v < mesh.num_vertices(); v += 2) samples.push_back(v);
  const GeodesicTable whole = compute_geodesic_table(mesh, samples, {0.6, 40});
  GeodesicTable slim = compute_geodesic_table(mesh, samples, {0.6, 40});
  const std::size_t before = slim.entry_bytes();
  slim.keep_only_distances();
  REQUIRE(slim.num_entries() == whole.num_entries());
  CHECK(slim.entry_bytes() <= before / 3 + 64);  // 8 of the 32 bytes per entry remain
  for (int i = 0; i < slim.num_rows(); ++i) {
    const GeodesicTable::Row &a = whole.row(i), &b = slim.row(i);
    REQUIRE(a.size() == b.size());
    CHECK(std::equal(a.neighbor.begin(), a.neighbor.end(), b.neighbor.begin()));
    CHECK(std::equal(a.distance.begin(), a.distance.end(), b.distance.begin()));
    CHECK(b.angle.empty());
    CHECK(b.direction == nullptr);
    CHECK(b.by_distance == nullptr);
    if (a.size() > 0) CHECK(slim.find(i, a.neighbor[a.size() / 2]) == whole.find(i, a.neighbor[a.size() / 2]));
  }
}

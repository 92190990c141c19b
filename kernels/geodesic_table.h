// The local geodesic table: for every sample i, the samples k != i within R_t of it, with the
// geodesic distance d(i, k) and the direction at i of the geodesic to k. It is the one
// geodesic input of every later stage: slippage (Section 3, Eq. 9), point and direction
// pruning, ring profiles, region growing and seed coverage (Section 4.1), the
// symmetry-factored embedding (Section 4.2), and the results file's /geodesics.
//
// Storage: rows are grouped in blocks of consecutive samples (the unit the engine computes in
// parallel and streams to the file); a block holds its rows' entries back to back. Per entry
// it keeps the neighbour (int32), the distance (float), the angle (float, radians in i's
// tangent frame), the unit direction (cos, sin) as two floats, and the entry's rank in the
// row's (distance, neighbour) order (int32): 24 bytes per entry; once every block is set,
// link_reverse_directions adds each entry's reverse direction (the direction at k toward i, two
// floats), which region growing reads beside the forward one instead of searching k's row: 32
// bytes per entry. The direction is computed
// once, here, in float from the float angle, and is what growth, the file and the image
// distances read; the slippage Hessian alone reads the angle, because it is assembled in
// double and its normalization relies on exactly unit directions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/halfedge_mesh.h"
#include "kernels/local_geodesics.h"

namespace rsym {

// A read-only view of `size` consecutive T (C++17 has no std::span).
template <class T>
class ArrayView {
 public:
  ArrayView() = default;
  ArrayView(const T* data, std::size_t size) : data_(data), size_(size) {}
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T* data() const { return data_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

// One row as the geodesic solver produces it (owning); the table is built from these.
struct GeodesicRow {
  std::vector<std::int32_t> neighbor;  // sample indices k != row with d <= R_t, increasing
  std::vector<float> distance;         // d(row, k) in mesh units
  std::vector<float> angle;            // direction at the row's sample of the geodesic to k
  // Geodesic distance from the row's sample to the nearest boundary vertex of the mesh, +inf
  // when no boundary lies within R_t (an r-disk touches the boundary iff <= r).
  float boundary_distance = std::numeric_limits<float>::infinity();
  // Entry indices in (distance, neighbour) order (Row::by_distance), or empty: set_block then
  // sorts them itself. compute_geodesic_row fills it from the front's acceptance order, which
  // is nearly that order already. set_block checks its size and range and trusts its order.
  std::vector<std::int32_t> by_distance;
};

class GeodesicTable {
 public:
  // Row i of the table. Entries j = 0 .. size()-1 are in increasing neighbour index.
  struct Row {
    ArrayView<std::int32_t> neighbor;  // k
    ArrayView<float> distance;         // d(i, k)
    ArrayView<float> angle;            // direction at i toward k, radians in i's frame
    const float* direction = nullptr;  // 2 per entry: (cos, sin) of angle, float
    const std::int32_t* by_distance = nullptr;  // entry indices in (distance, neighbour) order
    // 2 per entry: (cos, sin) at k of the geodesic from k back to i, as stored in k's row, or
    // (0, 0) where k's row does not list i; null until link_reverse_directions.
    const float* reverse_direction = nullptr;
    float boundary_distance = std::numeric_limits<float>::infinity();

    std::size_t size() const { return neighbor.size(); }
    bool empty() const { return neighbor.empty(); }
    // Entry index of sample k in this row, or -1 (branch-free binary search: growth does two
    // per checked pair and candidate image, and std::lower_bound's branches mispredict).
    int find(int k) const;
  };

  GeodesicTable() = default;
  // An empty table of num_rows rows in blocks of rows_per_block (>= 1); fill every block
  // with set_block before reading rows.
  GeodesicTable(int num_rows, int rows_per_block, double max_distance);
  // The table of `rows` (row i = rows[i]) in one block.
  static GeodesicTable from_rows(std::vector<GeodesicRow> rows, double max_distance);

  int num_rows() const { return static_cast<int>(rows_.size()); }
  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  int rows_per_block() const { return rows_per_block_; }
  int block_begin(int block) const { return block * rows_per_block_; }
  int block_end(int block) const;
  // R_t: every pair within it is listed (mesh units).
  double max_distance() const { return max_distance_; }

  // Packs rows [block_begin(b), block_end(b)) of the block, rows[j] being row
  // block_begin(b) + j, and empties them (their capacity is kept for reuse). Distinct blocks
  // may be set concurrently.
  void set_block(int block, std::vector<GeodesicRow>& rows);

  const Row& row(int i) const { return rows_[i]; }
  const Row& operator[](int i) const { return rows_[i]; }
  // Entry index of k in row i, or -1.
  int find(int i, int k) const { return rows_[i].find(k); }
  // Copies into every entry (i, k) the direction of k's entry of i (see Row::reverse_direction),
  // in parallel over blocks. Call once every block is set; region growing requires it.
  void link_reverse_directions();
  bool has_reverse_directions() const { return rows_.empty() || rows_.front().reverse_direction != nullptr; }
  // Frees the angles, directions, reverse directions and distance orders of every row, keeping neighbours,
  // distances and boundary distances (all the embedding needs): the rows' angle views become
  // empty and their direction and by_distance pointers null. For the last stage of a shape,
  // once every reader of the rest (slippage, growth, the writer) is done.
  void keep_only_distances();
  // Row i as an owning GeodesicRow (to build a modified table from this one).
  GeodesicRow copy_row(int i) const;

  // The entries of one block, back to back in row order (for writing the block as a whole).
  struct BlockEntries {
    ArrayView<std::int32_t> neighbor;
    ArrayView<float> distance;
    const float* direction = nullptr;  // 2 per entry
  };
  BlockEntries block_entries(int block) const;

  long long num_entries() const;
  // Bytes held by the entries (not counting the per-row views): kBytesPerEntry per entry, 8
  // more once the reverse directions are linked, 8 after keep_only_distances.
  std::size_t entry_bytes() const;
  static constexpr std::size_t kBytesPerEntry =
      sizeof(std::int32_t) + 2 * sizeof(float) + 2 * sizeof(float) + sizeof(std::int32_t);

 private:
  struct Block {
    std::vector<std::int32_t> neighbor;
    std::vector<float> distance, angle, direction, reverse_direction;
    std::vector<std::int32_t> by_distance;
  };
  int rows_per_block_ = 1;
  double max_distance_ = 0;
  std::vector<Block> blocks_;
  std::vector<Row> rows_;
};

// Fills row `row` of the table: the samples within max_distance of sample_vertex[row].
// sample_vertex: S mesh vertices; sample_of_vertex: V entries, the sample of each vertex or -1.
void compute_geodesic_row(LocalGeodesicSolver& solver, const std::vector<int>& sample_vertex,
                          const std::vector<int>& sample_of_vertex, int row, double max_distance,
                          GeodesicRow& out);

// Computes and sets block `block` of `table` with `solver` (one solver per thread).
void compute_geodesic_block(LocalGeodesicSolver& solver, const std::vector<int>& sample_vertex,
                            const std::vector<int>& sample_of_vertex, int block, GeodesicTable& table);

struct GeodesicTableOptions {
  double max_distance = 0;  // R_t in mesh units (the engine's default is 2 r); required
  int rows_per_block = 256; // rows per block, the unit of parallel work
};

// The whole table, blocks in parallel with oneTBB; bitwise identical for any thread count.
GeodesicTable compute_geodesic_table(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                     const GeodesicTableOptions& options);

// The table of a subset of its samples: row j is row kept[j] of `table` with only the entries
// of kept samples, renumbered to their positions in kept (increasing sample indices, each
// < table.num_rows()); blocks of rows_per_block, parallel over blocks, reverse directions
// linked. The directions are the same floats (recomputed from the same angles).
GeodesicTable restrict_geodesic_table(const GeodesicTable& table, const std::vector<int>& kept, int rows_per_block);

// sample_of_vertex for compute_geodesic_row: V entries, -1 where a vertex is no sample.
std::vector<int> sample_of_vertex(int num_vertices, const std::vector<int>& sample_vertex);

// The spacing the samples actually have: the median over rows of the nearest neighbour's
// distance. It is s where the mesh is finer than s, and about the edge length where every
// vertex is a sample.
double effective_sample_spacing(const GeodesicTable& table);

}  // namespace rsym

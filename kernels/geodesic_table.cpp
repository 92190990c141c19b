#include "kernels/geodesic_table.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "kernels/errors.h"

namespace rsym {

namespace {

// The entries 0..n-1 of a row in (distance, entry index) order, into `order`: entries come in
// increasing neighbour, so this is the (distance, neighbour) order. Sorted as keys whose low 32
// bits are the entry (for distances >= 0 a float's bits order as its value), `keys` the scratch.
// `hint` (or null) lists the entries in an order close to that one: they are then placed by
// insertion, which costs little more than a pass when few are out of place; a hint far from
// the order falls back to a full sort, with the same result (the keys are distinct).
void distance_order(const float* distance, std::size_t n, const std::int32_t* hint, std::vector<std::uint64_t>& keys,
                    std::vector<std::int32_t>& order) {
  keys.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t entry = hint ? static_cast<std::size_t>(hint[j]) : j;
    std::uint32_t bits;
    std::memcpy(&bits, &distance[entry], sizeof bits);
    keys[j] = (static_cast<std::uint64_t>(bits) << 32) | entry;
  }
  std::size_t moves = 0;
  const std::size_t max_moves = 8 * n + 64;
  if (hint) {
    for (std::size_t j = 1; j < n && moves <= max_moves; ++j) {
      const std::uint64_t key = keys[j];
      std::size_t i = j;
      for (; i > 0 && keys[i - 1] > key; --i) keys[i] = keys[i - 1];
      keys[i] = key;
      moves += j - i;
    }
  }
  if (!hint || moves > max_moves) std::sort(keys.begin(), keys.end());
  order.resize(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<std::int32_t>(keys[j] & 0xffffffffu);
}

}  // namespace

int GeodesicTable::Row::find(int k) const {
  const std::size_t n_entries = neighbor.size();
  if (n_entries == 0) return -1;
  const std::int32_t* first = neighbor.data();
  const std::int32_t* base = first;
  for (std::size_t n = n_entries; n > 1;) {
    const std::size_t half = n / 2;
    base = base[half] < k ? base + half : base;
    n -= half;
  }
  const std::int32_t* found = base + (*base < k);
  return (found != first + n_entries && *found == k) ? static_cast<int>(found - first) : -1;
}

GeodesicTable::GeodesicTable(int num_rows, int rows_per_block, double max_distance)
    : rows_per_block_(std::max(1, rows_per_block)), max_distance_(max_distance) {
  if (num_rows < 0) throw InvalidInputException("geodesic table: negative row count");
  blocks_.resize((static_cast<std::size_t>(num_rows) + rows_per_block_ - 1) / rows_per_block_);
  rows_.resize(static_cast<std::size_t>(num_rows));
}

GeodesicTable GeodesicTable::from_rows(std::vector<GeodesicRow> rows, double max_distance) {
  const int n = static_cast<int>(rows.size());
  GeodesicTable table(n, std::max(1, n), max_distance);
  if (n > 0) table.set_block(0, rows);
  table.link_reverse_directions();
  return table;
}

int GeodesicTable::block_end(int block) const {
  return std::min(num_rows(), (block + 1) * rows_per_block_);
}

void GeodesicTable::set_block(int block, std::vector<GeodesicRow>& rows) {
  const int begin = block_begin(block), end = block_end(block);
  if (block < 0 || block >= num_blocks() || static_cast<int>(rows.size()) != end - begin)
    throw InvalidInputException("geodesic table: block " + std::to_string(block) + " has the wrong row count");
  Block& b = blocks_[block];
  std::size_t entries = 0;
  for (const GeodesicRow& row : rows) {
    if (row.distance.size() != row.neighbor.size() || row.angle.size() != row.neighbor.size())
      throw InvalidInputException("geodesic table: a row's neighbours, distances and angles differ in count");
    if (!row.by_distance.empty()) {
      if (row.by_distance.size() != row.neighbor.size())
        throw InvalidInputException("geodesic table: a row's distance order does not have one index per entry");
      for (const std::int32_t j : row.by_distance)
        if (j < 0 || static_cast<std::size_t>(j) >= row.neighbor.size())
          throw InvalidInputException("geodesic table: a row's distance order lists an index outside the row");
    }
    entries += row.neighbor.size();
  }
  // Appended rather than sized first: the arrays are written once, not zeroed and then written.
  b.neighbor.clear();
  b.distance.clear();
  b.angle.clear();
  b.direction.clear();
  b.by_distance.clear();
  b.neighbor.reserve(entries);
  b.distance.reserve(entries);
  b.angle.reserve(entries);
  b.direction.reserve(2 * entries);
  b.by_distance.reserve(entries);
  thread_local std::vector<std::uint64_t> keys;
  for (int r = 0; r < end - begin; ++r) {
    GeodesicRow& row = rows[r];
    const std::size_t n = row.neighbor.size(), start = b.neighbor.size();
    b.neighbor.insert(b.neighbor.end(), row.neighbor.begin(), row.neighbor.end());
    b.distance.insert(b.distance.end(), row.distance.begin(), row.distance.end());
    b.angle.insert(b.angle.end(), row.angle.begin(), row.angle.end());
    for (std::size_t j = 0; j < n; ++j) {
      const float angle = row.angle[j];  // float, from the float angle
      const float c = std::cos(angle), s = std::sin(angle);
      b.direction.push_back(c);
      b.direction.push_back(s);
    }
    if (row.by_distance.empty()) distance_order(row.distance.data(), n, nullptr, keys, row.by_distance);
    b.by_distance.insert(b.by_distance.end(), row.by_distance.begin(), row.by_distance.end());
    // The arrays were reserved whole above, so these pointers stay valid.
    Row& view = rows_[begin + r];
    view.neighbor = ArrayView<std::int32_t>(b.neighbor.data() + start, n);
    view.distance = ArrayView<float>(b.distance.data() + start, n);
    view.angle = ArrayView<float>(b.angle.data() + start, n);
    view.direction = b.direction.data() + 2 * start;
    view.by_distance = b.by_distance.data() + start;
    view.boundary_distance = row.boundary_distance;
    row.neighbor.clear();
    row.distance.clear();
    row.angle.clear();
    row.by_distance.clear();
  }
}

void GeodesicTable::link_reverse_directions() {
  // Rows list their neighbours in increasing id, and a block's rows i come in increasing id, so
  // the entries of i in a row k are met in increasing position: one cursor per row k, started by
  // a binary search the first time the block meets k, replaces a binary search per entry.
  struct Cursors {
    std::vector<int> position, stamp;  // per row k: next entry to look at, block that set it
  };
  tbb::enumerable_thread_specific<Cursors> scratch;
  tbb::parallel_for(tbb::blocked_range<int>(0, num_blocks(), 1), [&](const tbb::blocked_range<int>& range) {
    Cursors& cursors = scratch.local();
    if (cursors.stamp.size() != static_cast<std::size_t>(num_rows())) {
      cursors.position.assign(num_rows(), 0);
      cursors.stamp.assign(num_rows(), -1);
    }
    for (int block = range.begin(); block < range.end(); ++block) {
      Block& b = blocks_[block];
      b.reverse_direction.clear();  // written once, entry by entry, in order
      b.reverse_direction.reserve(2 * b.neighbor.size());
      for (int i = block_begin(block); i < block_end(block); ++i) {
        Row& view = rows_[i];
        for (std::size_t j = 0; j < view.size(); ++j) {
          const int k = view.neighbor[j];
          float cos_back = 0.0f, sin_back = 0.0f;  // (0, 0): k's row does not list i
          if (k >= 0 && k < num_rows()) {          // a row built by hand may list foreign ids
            const Row& back_row = rows_[k];
            int& at = cursors.position[k];
            if (cursors.stamp[k] != block) {
              cursors.stamp[k] = block;
              at = static_cast<int>(std::lower_bound(back_row.neighbor.begin(), back_row.neighbor.end(), i) -
                                    back_row.neighbor.begin());
            }
            const int size = static_cast<int>(back_row.size());
            while (at < size && back_row.neighbor[at] < i) ++at;
            if (at < size && back_row.neighbor[at] == i) {
              cos_back = back_row.direction[2 * at];
              sin_back = back_row.direction[2 * at + 1];
            }
          }
          b.reverse_direction.push_back(cos_back);
          b.reverse_direction.push_back(sin_back);
        }
      }
    }
  });
  for (int block = 0; block < num_blocks(); ++block) {
    std::size_t start = 0;
    for (int i = block_begin(block); i < block_end(block); ++i) {
      rows_[i].reverse_direction = blocks_[block].reverse_direction.data() + 2 * start;
      start += rows_[i].size();
    }
  }
}

void GeodesicTable::keep_only_distances() {
  for (Block& b : blocks_) {
    b.angle = std::vector<float>();
    b.direction = std::vector<float>();
    b.reverse_direction = std::vector<float>();
    b.by_distance = std::vector<std::int32_t>();
  }
  for (Row& row : rows_) {
    row.angle = ArrayView<float>();
    row.direction = nullptr;
    row.reverse_direction = nullptr;
    row.by_distance = nullptr;
  }
}

GeodesicRow GeodesicTable::copy_row(int i) const {
  const Row& view = rows_[i];
  GeodesicRow row;
  row.neighbor.assign(view.neighbor.begin(), view.neighbor.end());
  row.distance.assign(view.distance.begin(), view.distance.end());
  row.angle.assign(view.angle.begin(), view.angle.end());
  row.boundary_distance = view.boundary_distance;
  return row;
}

GeodesicTable restrict_geodesic_table(const GeodesicTable& table, const std::vector<int>& kept, int rows_per_block) {
  std::vector<int> position(static_cast<std::size_t>(table.num_rows()), -1);
  for (std::size_t j = 0; j < kept.size(); ++j) {
    const int k = kept[j];
    if (k < 0 || k >= table.num_rows() || (j > 0 && k <= kept[j - 1]))
      throw InvalidInputException("restrict_geodesic_table: kept samples must be increasing row indices");
    position[static_cast<std::size_t>(k)] = static_cast<int>(j);
  }
  GeodesicTable restricted(static_cast<int>(kept.size()), rows_per_block, table.max_distance());
  tbb::parallel_for(tbb::blocked_range<int>(0, restricted.num_blocks(), 1), [&](const tbb::blocked_range<int>& range) {
    for (int block = range.begin(); block < range.end(); ++block) {
      std::vector<GeodesicRow> rows;
      for (int j = restricted.block_begin(block); j < restricted.block_end(block); ++j) {
        const GeodesicTable::Row& source = table.row(kept[static_cast<std::size_t>(j)]);
        GeodesicRow row;
        row.boundary_distance = source.boundary_distance;
        for (std::size_t e = 0; e < source.size(); ++e) {
          const int k = position[static_cast<std::size_t>(source.neighbor[e])];
          if (k < 0) continue;
          row.neighbor.push_back(k);
          row.distance.push_back(source.distance[e]);
          row.angle.push_back(source.angle[e]);
        }
        rows.push_back(std::move(row));
      }
      restricted.set_block(block, rows);
    }
  });
  restricted.link_reverse_directions();
  return restricted;
}

GeodesicTable::BlockEntries GeodesicTable::block_entries(int block) const {
  const Block& b = blocks_[block];
  return {ArrayView<std::int32_t>(b.neighbor.data(), b.neighbor.size()),
          ArrayView<float>(b.distance.data(), b.distance.size()), b.direction.data()};
}

long long GeodesicTable::num_entries() const {
  long long n = 0;
  for (const Block& b : blocks_) n += static_cast<long long>(b.neighbor.size());
  return n;
}

std::size_t GeodesicTable::entry_bytes() const {
  std::size_t bytes = 0;
  for (const Block& b : blocks_)
    bytes += sizeof(std::int32_t) * (b.neighbor.capacity() + b.by_distance.capacity()) +
             sizeof(float) * (b.distance.capacity() + b.angle.capacity() + b.direction.capacity() +
                              b.reverse_direction.capacity());
  return bytes;
}

void compute_geodesic_row(LocalGeodesicSolver& solver, const std::vector<int>& sample_vertex,
                          const std::vector<int>& sample_of_vertex, int row, double max_distance,
                          GeodesicRow& out) {
  solver.solve(sample_vertex[row], max_distance);
  // The reached samples, marked in a bitmap over the sample ids and listed in the front's
  // acceptance order: the set bits, read in order, give the entries in increasing neighbour
  // without a sort, and the acceptance order, nearly by distance, seeds the distance order.
  // Reading the bits costs the span of the row's sample ids over 64 (samples are numbered in
  // their random drawing order, so about S / 64 words), far below a sort of the row at the
  // sample counts of real meshes. Nothing allocates between setting a bit and clearing it, so
  // the per-thread bitmap stays clear whatever throws.
  thread_local std::vector<std::uint64_t> marked;
  thread_local std::vector<std::int32_t> entry_of_sample, reached_entries;
  thread_local std::vector<std::uint64_t> keys;
  const std::size_t words = (sample_vertex.size() + 63) / 64;
  if (marked.size() != words) marked.assign(words, 0);
  if (entry_of_sample.size() != sample_vertex.size()) entry_of_sample.assign(sample_vertex.size(), -1);
  reached_entries.clear();
  reached_entries.reserve(solver.reached().size());
  out.neighbor.clear();
  out.neighbor.reserve(solver.reached().size());
  const HalfedgeMesh& mesh = solver.mesh();
  out.boundary_distance = std::numeric_limits<float>::infinity();
  std::size_t first_word = words, last_word = 0;
  for (int v : solver.reached()) {
    const int k = sample_of_vertex[v];
    if (k >= 0 && k != row) {
      const std::size_t w = static_cast<std::size_t>(k) / 64;
      marked[w] |= std::uint64_t(1) << (k % 64);
      first_word = std::min(first_word, w);
      last_word = std::max(last_word, w);
      reached_entries.push_back(k);
    }
    if (mesh.is_boundary_vertex(v))
      out.boundary_distance = std::min(out.boundary_distance, static_cast<float>(solver.distance(v)));
  }
  for (std::size_t w = first_word; w <= last_word; ++w) {
    for (std::uint64_t bits = marked[w]; bits != 0; bits &= bits - 1) {
      const int k = static_cast<int>(64 * w) + __builtin_ctzll(bits);
      entry_of_sample[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(out.neighbor.size());
      out.neighbor.push_back(k);
    }
    marked[w] = 0;
  }
  const std::size_t n = out.neighbor.size();
  out.distance.resize(n);
  out.angle.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const int v = sample_vertex[static_cast<std::size_t>(out.neighbor[j])];
    out.distance[j] = static_cast<float>(solver.distance(v));
    out.angle[j] = static_cast<float>(solver.source_angle(v));
  }
  for (std::int32_t& k : reached_entries) k = entry_of_sample[static_cast<std::size_t>(k)];
  distance_order(out.distance.data(), n, reached_entries.data(), keys, out.by_distance);
}

void compute_geodesic_block(LocalGeodesicSolver& solver, const std::vector<int>& sample_vertex,
                            const std::vector<int>& sample_of_vertex, int block, GeodesicTable& table) {
  const int begin = table.block_begin(block), end = table.block_end(block);
  // The rows' buffers are kept per thread: set_block empties them without freeing.
  thread_local std::vector<GeodesicRow> rows;
  rows.resize(static_cast<std::size_t>(end - begin));
  for (int row = begin; row < end; ++row)
    compute_geodesic_row(solver, sample_vertex, sample_of_vertex, row, table.max_distance(), rows[row - begin]);
  table.set_block(block, rows);
}

std::vector<int> sample_of_vertex(int num_vertices, const std::vector<int>& sample_vertex) {
  std::vector<int> sample_of(static_cast<std::size_t>(num_vertices), -1);
  for (std::size_t i = 0; i < sample_vertex.size(); ++i) sample_of[sample_vertex[i]] = static_cast<int>(i);
  return sample_of;
}

GeodesicTable compute_geodesic_table(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                     const GeodesicTableOptions& options) {
  const std::vector<int> sample_of = sample_of_vertex(mesh.num_vertices(), sample_vertex);
  GeodesicTable table(static_cast<int>(sample_vertex.size()), options.rows_per_block, options.max_distance);
  tbb::enumerable_thread_specific<LocalGeodesicSolver> solvers([&mesh] { return LocalGeodesicSolver(mesh); });
  tbb::parallel_for(tbb::blocked_range<int>(0, table.num_blocks(), 1), [&](const tbb::blocked_range<int>& range) {
    LocalGeodesicSolver& solver = solvers.local();
    for (int b = range.begin(); b < range.end(); ++b) compute_geodesic_block(solver, sample_vertex, sample_of, b, table);
  });
  table.link_reverse_directions();
  return table;
}

double effective_sample_spacing(const GeodesicTable& table) {
  std::vector<float> nearest;
  for (int i = 0; i < table.num_rows(); ++i) {
    const GeodesicTable::Row& row = table.row(i);
    if (!row.empty()) nearest.push_back(*std::min_element(row.distance.begin(), row.distance.end()));
  }
  if (nearest.empty()) return 0;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

}  // namespace rsym

// Local geodesic distances and log-map directions around a source vertex (the geodesic input
// of Sections 3 and 4 of the paper; kernels/geodesic_table.h collects them over all samples).
//
// Method: a label-correcting front propagation (Dijkstra order over vertices) whose triangle
// update unfolds the two known corners of a triangle into the plane and places the virtual
// source that is consistent with both distances (Novotni and Klein 2002); the direction at
// the source of the geodesic to each vertex is carried along the front by interpolating the
// source angle across the edge the unfolded ray crosses. Exact on flat and developable
// regions (an accepted vertex is reopened when a later triangle improves it), second order
// elsewhere; measured accuracy is in the README.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/halfedge_mesh.h"

namespace rsym {

// Reusable single-source solver: its buffers are sized once for the mesh and reset sparsely
// after each solve, so a solve costs O(vertices reached), not O(V).
class LocalGeodesicSolver {
 public:
  explicit LocalGeodesicSolver(const HalfedgeMesh& mesh);
  const HalfedgeMesh& mesh() const { return mesh_; }

  // Propagates from vertex `source` and stops once the front passes max_distance.
  void solve(int source, double max_distance);

  // Vertices with distance <= max_distance, in order of first acceptance.
  const std::vector<int>& reached() const { return reached_; }
  // Geodesic distance from the source: the front's value for every vertex it accepted (the
  // reached ones and those up to two edges beyond max_distance), its last offer (an upper
  // bound) for the vertices just beyond those, which patch extraction interpolates cut edges
  // with, and +inf elsewhere.
  double distance(int v) const { return vertex_[v].distance; }
  // Direction at the source of the geodesic to v, as an angle in [0, 2 pi) in the source's
  // tangent frame (HalfedgeMesh::outgoing_angle).
  double source_angle(int v) const { return vertex_[v].angle; }

 private:
  void reset();
  void update_from_triangle(int h, int v1, int v2, int v3);
  // Offers v the distance d with source angle a (see the .cpp).
  void offer(int v, double d, double a);
  // The front: an indexed 4-ary min-heap on (distance, vertex), one entry per open vertex,
  // lowered in place when the vertex's distance improves. Its order is total, so the vertices
  // leave it in the same order as from any other exact priority queue.
  struct HeapEntry {
    double distance;
    int vertex;
  };
  static bool before(const HeapEntry& a, const HeapEntry& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.vertex < b.vertex);
  }
  void sift_up(int position);
  void sift_down(int position);
  HeapEntry pop();

  const HalfedgeMesh& mesh_;
  // What the front knows of one vertex, together: the propagation reads a neighbour's fields
  // at once, at scattered vertices.
  struct VertexState {
    double distance = std::numeric_limits<double>::infinity();
    double angle = 0;
    int heap_position = -1;  // index in heap_, -1 when not in it
    char state = 0;          // 0 far, 1 in the heap, 2 accepted
    char ever_accepted = 0;  // accepted at least once (its distance is usable)
  };
  std::vector<VertexState> vertex_;
  // Each outgoing halfedge of every vertex, in HalfedgeMesh's outgoing order, with its face's
  // other corners: the propagation's inner loop reads one record per face.
  struct Fan {
    int h, back, a, b;  // h: v -> a, back: b -> v, face (v, a, b)
    bool a_repeats;     // a is the previous record's b, over the same edge
  };
  std::vector<Fan> fan_;
  const int* fan_origin() const { return mesh_.num_vertices() > 0 ? mesh_.outgoing_begin(0) : nullptr; }
  std::vector<int> touched_;
  std::vector<int> reached_;
  std::vector<HeapEntry> heap_;
  int source_ = -1;
  double stop_distance_ = 0;  // the front stops at the first vertex beyond it (see solve)
};

}  // namespace rsym

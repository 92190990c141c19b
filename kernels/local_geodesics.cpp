#include "kernels/local_geodesics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "kernels/angles.h"

namespace rsym {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
enum : char { kFar = 0, kInHeap = 1, kAccepted = 2 };
// Relative improvement below which an accepted vertex is not reopened (round-off level).
constexpr double kReopenFactor = 1 - 1e-12;

}  // namespace

LocalGeodesicSolver::LocalGeodesicSolver(const HalfedgeMesh& mesh)
    : mesh_(mesh),
      distance_(mesh.num_vertices(), kInfinity),
      angle_(mesh.num_vertices(), 0.0),
      state_(mesh.num_vertices(), kFar),
      ever_accepted_(mesh.num_vertices(), 0),
      heap_position_(mesh.num_vertices(), -1) {}

void LocalGeodesicSolver::reset() {
  for (int v : touched_) {
    distance_[v] = kInfinity;
    angle_[v] = 0;
    state_[v] = kFar;
    ever_accepted_[v] = 0;
    heap_position_[v] = -1;
  }
  touched_.clear();
  reached_.clear();
  heap_.clear();
}

void LocalGeodesicSolver::sift_up(int position) {
  const HeapEntry entry = heap_[position];
  while (position > 0) {
    const int parent = (position - 1) / 4;
    if (!before(entry, heap_[parent])) break;
    heap_[position] = heap_[parent];
    heap_position_[heap_[position].vertex] = position;
    position = parent;
  }
  heap_[position] = entry;
  heap_position_[entry.vertex] = position;
}

void LocalGeodesicSolver::sift_down(int position) {
  const int size = static_cast<int>(heap_.size());
  const HeapEntry entry = heap_[position];
  for (;;) {
    const int first = 4 * position + 1;
    if (first >= size) break;
    int best = first;
    const int last = std::min(first + 4, size);
    for (int c = first + 1; c < last; ++c)
      if (before(heap_[c], heap_[best])) best = c;
    if (!before(heap_[best], entry)) break;
    heap_[position] = heap_[best];
    heap_position_[heap_[position].vertex] = position;
    position = best;
  }
  heap_[position] = entry;
  heap_position_[entry.vertex] = position;
}

LocalGeodesicSolver::HeapEntry LocalGeodesicSolver::pop() {
  const HeapEntry top = heap_.front();
  heap_position_[top.vertex] = -1;
  const HeapEntry last = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) {
    heap_.front() = last;
    sift_down(0);
  }
  return top;
}

// Offers vertex v the distance d with source angle a; keeps the smaller distance. An already
// accepted vertex is reopened when the offer improves it noticeably (label correcting): at an
// obtuse corner the vertex is often accepted before the far vertex of the triangle its
// geodesic really crosses, and plain fast marching then keeps an edge-path overestimate.
// Reopening makes every distance the minimum over all its triangles' final updates, which
// is exact on flat and developable meshes.
inline void LocalGeodesicSolver::offer(int v, double d, double a) {
  if (!(d < distance_[v] * kReopenFactor)) return;
  if (state_[v] == kFar) touched_.push_back(v);
  distance_[v] = d;
  angle_[v] = a;
  state_[v] = kInHeap;
  int position = heap_position_[v];
  if (position < 0) {
    position = static_cast<int>(heap_.size());
    heap_.push_back({d, v});
  } else {
    heap_[position].distance = d;
  }
  sift_up(position);
}

// Updates the third corner of face(h) from the two accepted corners tail(h) and head(h).
// The triangle is laid out in the plane with v1 = tail(h) at the origin and v2 = head(h) on
// the x axis (v3 at HalfedgeMesh::apex); the virtual source S is the point at distances d1, d2
// from them on the far side of the edge (Novotni and Klein 2002). If the straight segment
// S -> v3 crosses the edge, the geodesic enters the triangle through it: distance |S v3|, and
// the direction at the source is interpolated between those of v1 and v2 by the angle the ray
// makes at S.
void LocalGeodesicSolver::update_from_triangle(int h) {
  const int v1 = mesh_.tail(h), v2 = mesh_.head(h), v3 = mesh_.tail(HalfedgeMesh::prev(h));
  if (v3 == source_) return;
  const double d1 = distance_[v1], d2 = distance_[v2];
  const double l12 = mesh_.edge_length(h);
  const double* apex = mesh_.apex(h);
  const double x3 = apex[0], y3 = apex[1];
  const double sx = (l12 * l12 + d1 * d1 - d2 * d2) / (2 * l12);
  const double sy2 = d1 * d1 - sx * sx;
  if (sy2 < 0) return;  // d1, d2, l12 violate the triangle inequality: no planar source
  const double sy = -std::sqrt(sy2);
  // Where the segment S -> v3 meets the line of the edge (y = 0).
  const double crossing = sx + (x3 - sx) * (-sy) / (y3 - sy);
  if (crossing < 0 || crossing > l12) return;  // passes beside the edge: edge updates cover it
  const double rx = x3 - sx, ry = y3 - sy;
  const double d3 = std::sqrt(rx * rx + ry * ry);
  if (!(d3 < distance_[v3] * kReopenFactor)) return;
  // Fraction of the angle at S between the rays to v1 and v2 that the ray to v3 sweeps: for a
  // true planar source it is exactly the fraction of the source angle between v1 and v2.
  const double u1x = -sx, u1y = -sy, u2x = l12 - sx, u2y = -sy;
  const double swept = std::atan2(u1x * ry - u1y * rx, u1x * rx + u1y * ry);
  const double span = std::atan2(u1x * u2y - u1y * u2x, u1x * u2x + u1y * u2y);
  const double weight = std::abs(span) > 1e-15 ? std::clamp(swept / span, 0.0, 1.0) : 0.5;
  const double a3 = wrap_angle(angle_[v1] + weight * angle_difference(angle_[v1], angle_[v2]));
  offer(v3, d3, a3);
}

void LocalGeodesicSolver::solve(int source, double max_distance) {
  reset();
  source_ = source;
  distance_[source] = 0;
  state_[source] = kAccepted;
  ever_accepted_[source] = 1;
  touched_.push_back(source);
  reached_.push_back(source);

  // The one-ring is exact: geodesics to the star's vertices are its edges.
  const double scale = mesh_.angle_scale(source);
  for (const int* it = mesh_.outgoing_begin(source); it != mesh_.outgoing_end(source); ++it) {
    const int h = *it;
    offer(mesh_.head(h), mesh_.edge_length(h), mesh_.outgoing_angle(h));
    // The far corner of the last boundary wedge is the head of no outgoing halfedge.
    const int back = HalfedgeMesh::prev(h);
    offer(mesh_.tail(back), mesh_.edge_length(back),
            wrap_angle(mesh_.outgoing_angle(h) + scale * mesh_.corner_angle(h)));
  }

  // The front runs two edge lengths past max_distance: a vertex near the rim may take its
  // distance from a triangle whose far corner lies just beyond it (obtuse corners).
  const double stop_distance = max_distance + 2 * mesh_.mean_edge_length();
  while (!heap_.empty() && heap_.front().distance <= stop_distance) {
    const int v = pop().vertex;
    if (!ever_accepted_[v]) {
      ever_accepted_[v] = 1;
      reached_.push_back(v);
    }
    state_[v] = kAccepted;
    const double dv = distance_[v];
    for (const int* it = mesh_.outgoing_begin(v); it != mesh_.outgoing_end(v); ++it) {
      const int h = *it;                       // v -> a in face (v, a, b)
      const int a = mesh_.head(h);
      const int back = HalfedgeMesh::prev(h);  // b -> v
      const int b = mesh_.tail(back);
      // Triangle updates through the edges (v, a) and (b, v) when their far end is known;
      // the source's star was set exactly above and is not recomputed.
      if (ever_accepted_[a] && a != source_) update_from_triangle(h);
      if (ever_accepted_[b] && b != source_) update_from_triangle(back);
      // Edge updates: the geodesic may pass through v itself (a saddle vertex).
      if (a != source_) offer(a, dv + mesh_.edge_length(h), angle_[v]);
      if (b != source_) offer(b, dv + mesh_.edge_length(back), angle_[v]);
    }
  }
  reached_.erase(std::remove_if(reached_.begin(), reached_.end(),
                                [&](int v) { return distance_[v] > max_distance; }),
                 reached_.end());
}

}  // namespace rsym

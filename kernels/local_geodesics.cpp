#include "kernels/local_geodesics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "kernels/angles.h"

namespace rsym {
namespace {

enum : char { kFar = 0, kInHeap = 1, kAccepted = 2 };
// Relative improvement below which an accepted vertex is not reopened (round-off level).
constexpr double kReopenFactor = 1 - 1e-12;

}  // namespace

LocalGeodesicSolver::LocalGeodesicSolver(const HalfedgeMesh& mesh)
    : mesh_(mesh),
      vertex_(static_cast<std::size_t>(mesh.num_vertices())) {
  fan_.reserve(static_cast<std::size_t>(mesh.num_halfedges()));  // one outgoing entry each
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    for (const int* it = mesh.outgoing_begin(v); it != mesh.outgoing_end(v); ++it) {
      const int h = *it, back = HalfedgeMesh::prev(h), a = mesh.head(h);
      // Counter-clockwise around v, the previous record's b is this one's a, over the same
      // edge: its edge offer to a, with the same value, came first (see solve).
      const bool a_repeats = it != mesh.outgoing_begin(v) && fan_.back().b == a &&
                             mesh.edge_length(fan_.back().back) == mesh.edge_length(h);
      fan_.push_back({h, back, a, mesh.tail(back), a_repeats});
    }
  }
}

void LocalGeodesicSolver::reset() {
  for (int v : touched_) vertex_[v] = VertexState();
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
    vertex_[heap_[position].vertex].heap_position = position;
    position = parent;
  }
  heap_[position] = entry;
  vertex_[entry.vertex].heap_position = position;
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
    vertex_[heap_[position].vertex].heap_position = position;
    position = best;
  }
  heap_[position] = entry;
  vertex_[entry.vertex].heap_position = position;
}

LocalGeodesicSolver::HeapEntry LocalGeodesicSolver::pop() {
  const HeapEntry top = heap_.front();
  vertex_[top.vertex].heap_position = -1;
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
  if (!(d < vertex_[v].distance * kReopenFactor)) return;
  if (vertex_[v].state == kFar) touched_.push_back(v);
  vertex_[v].distance = d;
  vertex_[v].angle = a;
  vertex_[v].state = kInHeap;
  // Beyond the stop the vertex keeps its offer but stays out of the heap: the front would never
  // take it, and a heap entry above the stop cannot change what the heap yields below it. (A
  // vertex in the heap has a key below the stop, so it never comes here.)
  if (d > stop_distance_) return;
  int position = vertex_[v].heap_position;
  if (position < 0) {
    position = static_cast<int>(heap_.size());
    heap_.push_back({d, v});
  } else {
    heap_[position].distance = d;
  }
  sift_up(position);
}

// Updates the third corner v3 = tail(prev(h)) of face(h) from the two accepted corners
// v1 = tail(h) and v2 = head(h) (the caller has them at hand).
// The triangle is laid out in the plane with v1 = tail(h) at the origin and v2 = head(h) on
// the x axis (v3 at HalfedgeMesh::apex); the virtual source S is the point at distances d1, d2
// from them on the far side of the edge (Novotni and Klein 2002). If the straight segment
// S -> v3 crosses the edge, the geodesic enters the triangle through it: distance |S v3|, and
// the direction at the source is interpolated between those of v1 and v2 by the angle the ray
// makes at S.
inline void LocalGeodesicSolver::update_from_triangle(int h, int v1, int v2, int v3) {
  if (v3 == source_) return;
  const double d1 = vertex_[v1].distance, d2 = vertex_[v2].distance;
  const double l12 = mesh_.edge_length(h);
  const double* apex = mesh_.apex(h);
  const double x3 = apex[0], y3 = apex[1];
  const double sx = (l12 * l12 + d1 * d1 - d2 * d2) / (2 * l12);
  const double sy2 = d1 * d1 - sx * sx;
  if (sy2 < 0) return;  // d1, d2, l12 violate the triangle inequality: no planar source
  const double sy = -std::sqrt(sy2);
  // |S v3| >= ry, also in floating point (sqrt of a rounded square is exact, and adding rx^2
  // only rounds up), so an update that cannot lower v3 stops here; most updates of a corner
  // behind the front (closer to the source) do.
  const double ry = y3 - sy;
  const double current = vertex_[v3].distance * kReopenFactor;
  if (!(ry < current)) return;
  // Where the segment S -> v3 meets the line of the edge (y = 0): crossing = sx + t / ry. Most
  // segments pass well beside the edge, which t against ry's multiples of the ends shows
  // without the division (the margin is far above the rounding of either form); the rest take
  // the division, whose rounding decides.
  const double t = (x3 - sx) * (-sy);
  const double margin = 1e-9 * (std::abs(t) + (std::abs(sx) + l12) * ry);
  if (t + margin < -sx * ry || t - margin > (l12 - sx) * ry) return;
  const double crossing = sx + t / ry;
  if (crossing < 0 || crossing > l12) return;  // passes beside the edge: edge updates cover it
  const double rx = x3 - sx;
  const double d3 = std::sqrt(rx * rx + ry * ry);
  if (!(d3 < current)) return;
  // Fraction of the angle at S between the rays to v1 and v2 that the ray to v3 sweeps: for a
  // true planar source it is exactly the fraction of the source angle between v1 and v2.
  const double u1x = -sx, u1y = -sy, u2x = l12 - sx, u2y = -sy;
  const double swept = std::atan2(u1x * ry - u1y * rx, u1x * rx + u1y * ry);
  const double span = std::atan2(u1x * u2y - u1y * u2x, u1x * u2x + u1y * u2y);
  const double weight = std::abs(span) > 1e-15 ? std::clamp(swept / span, 0.0, 1.0) : 0.5;
  const double a1 = vertex_[v1].angle;
  const double a3 = wrap_angle(a1 + weight * angle_difference(a1, vertex_[v2].angle));
  offer(v3, d3, a3);
}

void LocalGeodesicSolver::solve(int source, double max_distance) {
  reset();
  source_ = source;
  // The front runs two edge lengths past max_distance: a vertex near the rim may take its
  // distance from a triangle whose far corner lies just beyond it (obtuse corners).
  stop_distance_ = max_distance + 2 * mesh_.mean_edge_length();
  vertex_[source].distance = 0;
  vertex_[source].state = kAccepted;
  vertex_[source].ever_accepted = 1;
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

  while (!heap_.empty() && heap_.front().distance <= stop_distance_) {
    const int v = pop().vertex;
    if (!vertex_[v].ever_accepted) {
      vertex_[v].ever_accepted = 1;
      reached_.push_back(v);
    }
    vertex_[v].state = kAccepted;
    const double dv = vertex_[v].distance;
    const Fan* fan_end = fan_.data() + (mesh_.outgoing_end(v) - fan_origin());
    for (const Fan* f = fan_.data() + (mesh_.outgoing_begin(v) - fan_origin()); f != fan_end; ++f) {
      const int h = f->h, back = f->back;  // h: v -> a in face (v, a, b), back: b -> v
      const int a = f->a, b = f->b;
      // Triangle updates through the edges (v, a) and (b, v) when their far end is known;
      // the source's star was set exactly above and is not recomputed.
      if (vertex_[a].ever_accepted && a != source_) update_from_triangle(h, v, a, b);
      if (vertex_[b].ever_accepted && b != source_) update_from_triangle(back, b, v, a);
      // Edge updates: the geodesic may pass through v itself (a saddle vertex). An offer to a
      // that repeats the previous record's offer to b changes nothing: that offer set a's
      // distance to at most this value, and the strict test below then refuses it.
      if (a != source_ && !f->a_repeats) offer(a, dv + mesh_.edge_length(h), vertex_[v].angle);
      if (b != source_) offer(b, dv + mesh_.edge_length(back), vertex_[v].angle);
    }
  }
  reached_.erase(std::remove_if(reached_.begin(), reached_.end(),
                                [&](int v) { return vertex_[v].distance > max_distance; }),
                 reached_.end());
}

}  // namespace rsym

#include "kernels/polygon_triangulation.h"

#include <cmath>

namespace rsym {
namespace {

void append_fan(const int* corners, int corner_count, std::vector<int>& triangles) {
  for (int i = 1; i + 1 < corner_count; ++i) {
    triangles.insert(triangles.end(), {corners[0], corners[i], corners[i + 1]});
  }
}

}  // namespace

void PolygonTriangulator::triangulate(const VertexMatrix& vertices, const int* corners,
                                      int corner_count, std::vector<int>& triangles) {
  // VertexMatrix is row-major with 3 columns: vertex i's coordinates are xyz[3i .. 3i+2].
  const double* xyz = vertices.data();
  if (!project_to_best_fit_plane(xyz, corners, corner_count)) {
    // No plane (all corners collinear or coincident): no triangulation is better than
    // another, the validator reports the zero-area triangles.
    append_fan(corners, corner_count, triangles);
    return;
  }
  clip_ears(corners, corner_count, triangles);
}

// Fills u_, v_ with the corners in an orthonormal frame of the plane through the centroid
// perpendicular to the Newell normal, oriented so that the polygon runs counter-clockwise.
// False if the Newell normal vanishes.
bool PolygonTriangulator::project_to_best_fit_plane(const double* xyz, const int* corners,
                                                    int corner_count) {
  double centroid[3] = {0, 0, 0};
  for (int i = 0; i < corner_count; ++i) {
    for (int axis = 0; axis < 3; ++axis) centroid[axis] += xyz[3 * corners[i] + axis];
  }
  for (double& c : centroid) c /= corner_count;
  // Newell's formula on centred coordinates (better conditioned far from the origin): twice
  // the vector area, pointing the way the polygon's winding says "outside" is.
  double normal[3] = {0, 0, 0};
  for (int i = 0; i < corner_count; ++i) {
    const double* a = xyz + 3 * corners[i];
    const double* b = xyz + 3 * corners[(i + 1) % corner_count];
    const double ax = a[0] - centroid[0], ay = a[1] - centroid[1], az = a[2] - centroid[2];
    const double bx = b[0] - centroid[0], by = b[1] - centroid[1], bz = b[2] - centroid[2];
    normal[0] += (ay - by) * (az + bz);
    normal[1] += (az - bz) * (ax + bx);
    normal[2] += (ax - bx) * (ay + by);
  }
  const double length =
      std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  if (!(length > 0) || !std::isfinite(length)) return false;
  for (double& n : normal) n /= length;
  // u: perpendicular to the normal, from the coordinate axis least aligned with it;
  // v = normal x u, so (u, v, normal) is right-handed and the winding becomes CCW.
  int least_aligned = 0;
  for (int axis = 1; axis < 3; ++axis) {
    if (std::abs(normal[axis]) < std::abs(normal[least_aligned])) least_aligned = axis;
  }
  double axis_vector[3] = {0, 0, 0};
  axis_vector[least_aligned] = 1;
  double u[3] = {normal[1] * axis_vector[2] - normal[2] * axis_vector[1],
                 normal[2] * axis_vector[0] - normal[0] * axis_vector[2],
                 normal[0] * axis_vector[1] - normal[1] * axis_vector[0]};
  const double u_length = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& c : u) c /= u_length;
  const double v[3] = {normal[1] * u[2] - normal[2] * u[1], normal[2] * u[0] - normal[0] * u[2],
                       normal[0] * u[1] - normal[1] * u[0]};
  u_.resize(corner_count);
  v_.resize(corner_count);
  for (int i = 0; i < corner_count; ++i) {
    const double* p = xyz + 3 * corners[i];
    const double d[3] = {p[0] - centroid[0], p[1] - centroid[1], p[2] - centroid[2]};
    u_[i] = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
    v_[i] = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
  }
  return true;
}

// Twice the signed area of the projected triangle (a, b, c); positive when CCW.
double PolygonTriangulator::orientation(int a, int b, int c) const {
  return (u_[b] - u_[a]) * (v_[c] - v_[a]) - (v_[b] - v_[a]) * (u_[c] - u_[a]);
}

bool PolygonTriangulator::same_position(int a, int b) const {
  return u_[a] == u_[b] && v_[a] == v_[b];
}

// Whether the remaining corner `tip` with neighbours `before` and `after` is an ear: a
// strictly convex corner whose triangle contains no other remaining corner (on its boundary
// counts as inside, so no diagonal ever touches another corner).
bool PolygonTriangulator::is_ear(int before, int tip, int after) const {
  if (!(orientation(before, tip, after) > 0)) return false;
  for (int other = next_[after]; other != before; other = next_[other]) {
    // A corner at the same place as a triangle corner (a polygon touching itself, or a
    // repeated vertex) does not block the ear.
    if (same_position(other, before) || same_position(other, tip) || same_position(other, after))
      continue;
    if (orientation(before, tip, other) >= 0 && orientation(tip, after, other) >= 0 &&
        orientation(after, before, other) >= 0)
      return false;
  }
  return true;
}

void PolygonTriangulator::clip_ears(const int* corners, int corner_count,
                                    std::vector<int>& triangles) {
  previous_.resize(corner_count);
  next_.resize(corner_count);
  for (int i = 0; i < corner_count; ++i) {
    previous_[i] = (i + corner_count - 1) % corner_count;
    next_[i] = (i + 1) % corner_count;
  }
  int remaining = corner_count;
  // Starting at corner 1 makes a convex quad (0 1 2 3) into (0 1 2) (0 2 3), the split
  // most writers and viewers use.
  int current = 1;
  int corners_tried_without_ear = 0;
  while (remaining > 3) {
    const int before = previous_[current];
    const int after = next_[current];
    if (is_ear(before, current, after)) {
      triangles.insert(triangles.end(), {corners[before], corners[current], corners[after]});
      next_[before] = after;
      previous_[after] = before;
      --remaining;
      current = after;
      corners_tried_without_ear = 0;
    } else {
      current = after;
      if (++corners_tried_without_ear == remaining) {
        // No ear left (self-intersecting or numerically degenerate polygon): fan what
        // remains; the ears already clipped stay valid triangles.
        for (int k = 0, b = next_[current]; k < remaining - 2; ++k, b = next_[b]) {
          triangles.insert(triangles.end(), {corners[current], corners[b], corners[next_[b]]});
        }
        return;
      }
    }
  }
  triangles.insert(triangles.end(),
                   {corners[previous_[current]], corners[current], corners[next_[current]]});
}

}  // namespace rsym

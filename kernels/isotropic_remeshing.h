// Isotropic remeshing of a closed manifold triangle mesh lying on an implicit surface:
// edge splits, collapses and flips toward a target edge length L, area-weighted tangential
// smoothing, every moved vertex projected back onto the surface (the incremental scheme of
// Botsch and Kobbelt, "A remeshing approach to multiresolution modeling", SGP 2004).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kernels/implicit_surface.h"
#include "kernels/triangle_mesh.h"
#include "kernels/triangle_soup.h"

namespace rsym {

// Holds the mesh being edited; vertices and faces are only marked dead until compact().
// A face is only created or moved when it is non-degenerate and its normal is within about
// 73 degrees of the surface normal, so the mesh stays a manifold on the surface.
class IsotropicRemesher {
 public:
  // surface: kept by reference, must outlive the remesher.
  // points, triangles: a closed manifold mesh near the surface, consistently oriented.
  IsotropicRemesher(const ImplicitSurface& surface, std::vector<Eigen::Vector3d> points,
                    std::vector<SoupTriangle> triangles);

  // Projects every unlocked vertex onto the surface.
  void project_all();

  // `iterations` rounds of: split edges longer than 4/3 L, collapse edges shorter than
  // 0.8 L (unless that makes an edge longer than 4/3 L), flip edges toward valence 6,
  // 3 smoothing steps of step 0.5.
  void iterate(double L, int iterations);

  // `rounds` rounds of angle-improving (Delaunay-like) flips and 2 smoothing steps, then a
  // last round of flips.
  void finish(int rounds);

  int alive_vertices() const;
  double area() const;

  // Index of the live vertex closest to p (Euclidean).
  int nearest_vertex(const Eigen::Vector3d& p) const;

  // Moves vertex v to p and keeps it there: no later pass moves or removes it.
  void lock_at(int v, const Eigen::Vector3d& p);

  // The live mesh with vertices renumbered in their order; remap[old] = new index (-1 for a
  // removed vertex), one entry per vertex ever created.
  TriangleMesh compact(std::vector<int>& remap) const;

 private:
  const ImplicitSurface& surface_;
  std::vector<Eigen::Vector3d> P_;
  std::vector<SoupTriangle> F_;
  std::vector<char> valive_, falive_, locked_;
  std::vector<std::vector<int>> vf_;

  Eigen::Vector3d face_normal_raw(const SoupTriangle& t) const;
  bool face_ok(const SoupTriangle& t, const Eigen::Vector3d* override_v = nullptr,
               int override_id = -1) const;
  void remove_vf(int v, int f);
  bool edge_faces(int a, int b, int& f1, int& f2) const;
  std::vector<int> neighbors(int v) const;
  std::vector<std::pair<int, int>> edges() const;
  void split_pass(double hi);
  void collapse_pass(double lo, double hi);
  void flip_pass(bool delaunay);
  void smooth_pass(int iterations, double step);
};

}  // namespace rsym

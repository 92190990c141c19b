// Mesh preparation (paper, Section 5): validate and orient, scale to total area 100, and
// optionally remesh uniformly with CGAL's isotropic remeshing, keeping vertex maps back to the
// input file's vertex ids.
#include "io/mesh_preparation.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include <boost/iterator/counting_iterator.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exceptions.h>
#include <CGAL/property_map.h>

#include <Eigen/Geometry>

#include "kernels/errors.h"
#include "kernels/mesh_validation.h"

namespace rsym {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using CgalMesh = CGAL::Surface_mesh<Point>;
using CgalVertex = CgalMesh::Vertex_index;
using CgalEdge = CgalMesh::Edge_index;

using PointIndexMap = CGAL::Pointer_property_map<Point>::type;
using IndexedSearchTraits =
    CGAL::Search_traits_adapter<std::size_t, PointIndexMap, CGAL::Search_traits_3<Kernel>>;
using NearestNeighborSearch = CGAL::Orthogonal_k_neighbor_search<IndexedSearchTraits>;
using PointTree = NearestNeighborSearch::Tree;

double total_area(const TriangleMesh& mesh) {
  double area = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

// Multiplies every coordinate by `factor`.
void scale_vertices(TriangleMesh& mesh, double factor) { mesh.vertices *= factor; }

// CGAL's failure messages span several lines (expression, file, line, explanation); rsym's
// exceptions are one line, so keep the explanation (or the failed expression) only.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

std::string describe_cgal_failure(const CGAL::Failure_exception& failure) {
  return one_line(failure.message().empty() ? failure.expression() : failure.message());
}

void validate_options(const MeshPreparationOptions& options) {
  if (!(options.target_area > 0) || !std::isfinite(options.target_area))
    throw InvalidInputException("the target area must be positive (got " +
                                std::to_string(options.target_area) + ")");
  if (!(options.remesh_edge_length >= 0) || !std::isfinite(options.remesh_edge_length))
    throw InvalidInputException("the remeshing edge length must be 0 or positive (got " +
                                std::to_string(options.remesh_edge_length) + ")");
  if (options.max_faces <= 0)
    throw InvalidInputException("the maximum face count must be positive (got " +
                                std::to_string(options.max_faces) + ")");
  if (options.remesh_iterations <= 0)
    throw InvalidInputException("the number of remeshing iterations must be positive (got " +
                                std::to_string(options.remesh_iterations) + ")");
}

// The requested remeshing edge length, raised so that the face count of an equilateral
// tiling of the area, 4 A / (sqrt(3) L^2), does not exceed max_faces.
double capped_edge_length(double requested, double area, int max_faces) {
  const double estimated_faces = 4.0 * area / (std::sqrt(3.0) * requested * requested);
  if (estimated_faces <= max_faces) return requested;
  return std::sqrt(4.0 * area / (std::sqrt(3.0) * max_faces));
}

// Vertex i of `mesh` becomes CGAL vertex i.
CgalMesh to_cgal_mesh(const TriangleMesh& mesh) {
  CgalMesh cgal_mesh;
  cgal_mesh.reserve(mesh.num_vertices(), 3 * mesh.num_faces() / 2 + 3, mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    cgal_mesh.add_vertex(Point(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2)));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto added = cgal_mesh.add_face(CgalVertex(mesh.faces(f, 0)),
                                          CgalVertex(mesh.faces(f, 1)),
                                          CgalVertex(mesh.faces(f, 2)));
    if (added == CgalMesh::null_face())
      throw InvalidInputException("face " + std::to_string(f) +
                                  " cannot be added to a halfedge mesh (non-manifold configuration)");
  }
  return cgal_mesh;
}

// `cgal_mesh` must have been garbage-collected, so its indices run over 0 .. n-1.
TriangleMesh from_cgal_mesh(const CgalMesh& cgal_mesh) {
  TriangleMesh mesh;
  mesh.vertices.resize(cgal_mesh.number_of_vertices(), 3);
  for (CgalVertex v : cgal_mesh.vertices()) {
    const Point& p = cgal_mesh.point(v);
    mesh.vertices.row(static_cast<int>(v)) << p.x(), p.y(), p.z();
  }
  mesh.faces.resize(cgal_mesh.number_of_faces(), 3);
  int row = 0;
  for (auto f : cgal_mesh.faces()) {
    int corner = 0;
    for (CgalVertex v : CGAL::vertices_around_face(cgal_mesh.halfedge(f), cgal_mesh)) {
      if (corner == 3) throw SolverException("isotropic remeshing produced a non-triangular face");
      mesh.faces(row, corner++) = static_cast<int>(v);
    }
    if (corner != 3) throw SolverException("isotropic remeshing produced a degenerate face");
    ++row;
  }
  return mesh;
}

std::vector<CgalEdge> border_edges(const CgalMesh& cgal_mesh) {
  std::vector<CgalEdge> edges;
  for (CgalEdge e : cgal_mesh.edges())
    if (cgal_mesh.is_border(e)) edges.push_back(e);
  return edges;
}

// Isotropic remeshing of `mesh` (scaled units) to `edge_length`, with the boundary kept in
// place: border edges are first split to the target length (required by protect_constraints,
// which refuses constraints longer than 4/3 of it), then protected from splits, collapses,
// flips and smoothing.
TriangleMesh remesh_isotropically(const TriangleMesh& mesh, double edge_length, int iterations) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  CgalMesh cgal_mesh = to_cgal_mesh(mesh);
  try {
    PMP::split_long_edges(border_edges(cgal_mesh), edge_length, cgal_mesh);

    auto edge_is_constrained =
        cgal_mesh.add_property_map<CgalEdge, bool>("e:is_constrained", false).first;
    for (CgalEdge e : border_edges(cgal_mesh)) edge_is_constrained[e] = true;

    PMP::isotropic_remeshing(cgal_mesh.faces(), edge_length, cgal_mesh,
                             CGAL::parameters::number_of_iterations(iterations)
                                 .protect_constraints(true)
                                 .edge_is_constrained_map(edge_is_constrained));
    cgal_mesh.remove_property_map(edge_is_constrained);
    cgal_mesh.collect_garbage();
  } catch (const CGAL::Failure_exception& failure) {
    throw SolverException("CGAL isotropic remeshing failed: " + describe_cgal_failure(failure));
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& error) {
    throw SolverException("CGAL isotropic remeshing failed: " + one_line(error.what()));
  }
  return from_cgal_mesh(cgal_mesh);
}

// For every query row, the index of the nearest row of `reference_points` (Euclidean; CGAL's
// kd-tree with the sliding-midpoint splitter, built deterministically from the point order).
std::vector<int> nearest_point_indices(const VertexMatrix& reference_points,
                                       const VertexMatrix& query_points) {
  std::vector<Point> points;
  points.reserve(reference_points.rows());
  for (int i = 0; i < reference_points.rows(); ++i)
    points.emplace_back(reference_points(i, 0), reference_points(i, 1), reference_points(i, 2));
  const PointIndexMap point_of_index(points.data());
  PointTree tree(boost::counting_iterator<std::size_t>(0),
                 boost::counting_iterator<std::size_t>(points.size()),
                 PointTree::Splitter(), IndexedSearchTraits(point_of_index));
  tree.build();
  const NearestNeighborSearch::Distance distance(point_of_index);

  std::vector<int> nearest(query_points.rows(), -1);
  for (int q = 0; q < query_points.rows(); ++q) {
    const Point query(query_points(q, 0), query_points(q, 1), query_points(q, 2));
    NearestNeighborSearch search(tree, query, 1, 0, true, distance);
    nearest[q] = static_cast<int>(search.begin()->first);
  }
  return nearest;
}

VertexMatrix rows_of(const VertexMatrix& matrix, const std::vector<int>& rows) {
  VertexMatrix selected(static_cast<int>(rows.size()), 3);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) selected.row(i) = matrix.row(rows[i]);
  return selected;
}

}  // namespace

PreparedMesh prepare_mesh(const TriangleMesh& input, const MeshPreparationOptions& options) {
  validate_options(options);
  MeshValidationResult validated = validate_and_orient(input);

  PreparedMesh prepared;
  prepared.isolated_vertices_dropped = validated.isolated_vertices_dropped;
  prepared.faces_flipped = validated.faces_flipped;
  prepared.non_manifold_vertices_split = validated.non_manifold_vertices_split;
  prepared.num_components = validated.num_components;

  // Section 5: every surface is normalised to total area 100 (options.target_area).
  const double validated_area = total_area(validated.mesh);
  if (!(validated_area > 0) || !std::isfinite(validated_area))
    throw InvalidInputException("the surface area cannot be normalised (area " +
                                std::to_string(validated_area) + ")");
  prepared.area_scale = std::sqrt(options.target_area / validated_area);
  scale_vertices(validated.mesh, prepared.area_scale);

  const int num_input_vertices = input.num_vertices();
  if (options.remesh_edge_length <= 0) {
    prepared.mesh = std::move(validated.mesh);
    prepared.input_vertex = validated.original_vertex;
    prepared.nearest_processed_vertex.assign(num_input_vertices, -1);
    for (int v = 0; v < prepared.mesh.num_vertices(); ++v)  // a split vertex: its first copy
      if (prepared.nearest_processed_vertex[prepared.input_vertex[v]] < 0)
        prepared.nearest_processed_vertex[prepared.input_vertex[v]] = v;

    std::vector<int> dropped_vertices;
    for (int u = 0; u < num_input_vertices; ++u)
      if (prepared.nearest_processed_vertex[u] < 0) dropped_vertices.push_back(u);
    if (!dropped_vertices.empty()) {
      const VertexMatrix dropped_positions =
          rows_of(input.vertices, dropped_vertices) * prepared.area_scale;
      const std::vector<int> nearest =
          nearest_point_indices(prepared.mesh.vertices, dropped_positions);
      for (std::size_t i = 0; i < dropped_vertices.size(); ++i)
        prepared.nearest_processed_vertex[dropped_vertices[i]] = nearest[i];
    }
    return prepared;
  }

  // Section 5: optional uniform remeshing, at a length capped by the face budget.
  prepared.remesh_edge_length_used =
      capped_edge_length(options.remesh_edge_length, options.target_area, options.max_faces);
  TriangleMesh remeshed = remesh_isotropically(
      validated.mesh, prepared.remesh_edge_length_used, options.remesh_iterations);
  // The equilateral-tiling estimate undercounts CGAL's output by 15-30 %; the cap is a
  // promise, so lengthen the edges by the measured excess and remesh again until it holds.
  for (int attempt = 0; attempt < 4 && remeshed.num_faces() > options.max_faces; ++attempt) {
    prepared.remesh_edge_length_used *=
        1.03 * std::sqrt(static_cast<double>(remeshed.num_faces()) / options.max_faces);
    remeshed = remesh_isotropically(validated.mesh, prepared.remesh_edge_length_used,
                                    options.remesh_iterations);
  }
  if (remeshed.num_faces() > options.max_faces) {
    throw SolverException("isotropic remeshing could not meet the face cap of " +
                          std::to_string(options.max_faces) + " (got " +
                          std::to_string(remeshed.num_faces()) + " faces)");
  }

  MeshValidationResult revalidated;
  try {
    revalidated = validate_and_orient(remeshed);
  } catch (const InvalidInputException& error) {
    throw SolverException(std::string("isotropic remeshing produced an unusable mesh: ") +
                          error.what());
  }
  prepared.num_components = revalidated.num_components;

  // Remeshing moves vertices off the input triangles' plane where it is curved, so the area
  // drifts slightly: restore it exactly.
  const double remeshed_area = total_area(revalidated.mesh);
  if (!(remeshed_area > 0) || !std::isfinite(remeshed_area))
    throw SolverException("isotropic remeshing produced a mesh of zero area");
  const double area_correction = std::sqrt(options.target_area / remeshed_area);
  scale_vertices(revalidated.mesh, area_correction);
  prepared.area_scale *= area_correction;
  prepared.mesh = std::move(revalidated.mesh);

  // Both maps are computed in the final coordinates.
  const VertexMatrix kept_input_positions = validated.mesh.vertices * area_correction;
  const std::vector<int> nearest_kept =
      nearest_point_indices(kept_input_positions, prepared.mesh.vertices);
  prepared.input_vertex.resize(nearest_kept.size());
  for (std::size_t v = 0; v < nearest_kept.size(); ++v)
    prepared.input_vertex[v] = validated.original_vertex[nearest_kept[v]];

  const VertexMatrix input_positions = input.vertices * prepared.area_scale;
  prepared.nearest_processed_vertex =
      nearest_point_indices(prepared.mesh.vertices, input_positions);
  return prepared;
}

}  // namespace rsym

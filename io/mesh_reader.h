// Mesh file readers: OFF, OBJ, PLY (ASCII, binary little and big endian) and STL (ASCII and
// binary), all returned as one TriangleMesh.
//
// The readers check the file, not the surface: every problem that makes the file unreadable
// (missing, not a regular file, larger than 2 GiB, truncated, non-numeric, NaN/Inf coordinates
// or coordinates beyond 1e150 in magnitude, face indices out of range, faces with fewer than 3
// corners, no faces, a binary STL whose triangle count disagrees with its size) is an
// InvalidInputException. Topology (zero-area faces, repeated corners, non-manifold edges,
// orientation, isolated vertices) is left to validate_and_orient(), which sees the
// TriangleMesh exactly as the file describes it.
#pragma once

#include <string>

#include "kernels/triangle_mesh.h"

namespace rsym {

struct MeshReadResult {
  // Vertices in file order with their file ids (OBJ's 1-based ids become 0-based; STL's
  // per-facet corners are merged when their coordinates are bitwise identical, numbered in
  // order of first occurrence). Faces in file order; a polygon with n > 3 corners becomes
  // n - 2 consecutive triangles with the polygon's orientation.
  TriangleMesh mesh;
  // The format actually read: "off", "obj", "ply-ascii", "ply-binary-le", "ply-binary-be",
  // "stl-ascii" or "stl-binary".
  std::string format;
  // How many input faces had more than 3 corners and were triangulated.
  int polygons_triangulated = 0;
};

// Reads the mesh file at `path` (any of the formats above). Text may start with a UTF-8 byte
// order mark and may end its lines with LF, CRLF or CR. The format is chosen from the content
// first ("OFF"/"COFF"/"NOFF" keyword, "ply" magic, "solid" followed by "facet", a binary STL
// whose size is exactly 84 + 50 * triangle count even if its header starts with "solid") and
// from the extension (.off .obj .ply .stl) only when the content is not conclusive.
//
// Polygons are triangulated by ear clipping in their best-fit (Newell) plane
// (kernels/polygon_triangulation.h), so non-convex planar polygons get triangles inside the
// polygon; only when no ear can be found is the remaining polygon fanned.
//
// Throws InvalidInputException with a one-line message "<path>: <problem>", for example
// "bunny.off: line 17: face 12 refers to vertex 5003 but the file has 5000 vertices".
// Vertex and face numbers in messages are counted as the format counts them: from 1 in OBJ,
// from 0 in OFF, PLY and STL (STL facets).
MeshReadResult read_mesh(const std::string& path);

}  // namespace rsym

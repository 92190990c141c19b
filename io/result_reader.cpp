#include "io/result_reader.h"

#include "kernels/errors.h"

namespace rsym {

TriangleMesh read_result_mesh(const Hdf5Reader& file) {
  for (const char* path : {"/mesh/vertices", "/mesh/faces"}) {
    const std::vector<std::size_t> shape = file.shape(path);
    if (shape.size() != 2 || shape[1] != 3)
      throw InvalidInputException(file.path() + ": " + path + " is not an N x 3 table");
  }
  const std::vector<double> vertices = file.read<double>("/mesh/vertices");
  const std::vector<std::int32_t> faces = file.read<std::int32_t>("/mesh/faces");
  TriangleMesh mesh;
  mesh.vertices = Eigen::Map<const VertexMatrix>(vertices.data(), vertices.size() / 3, 3);
  mesh.faces = Eigen::Map<const FaceMatrix>(faces.data(), faces.size() / 3, 3);
  return mesh;
}

}  // namespace rsym

// Typed, read-only access to an rsym results file (docs/FORMAT.md; names in io/result_schema.h).
//
// Each group is read on first use and kept: a command that needs only /slippage reads
// neither the geodesic table nor the discrete stages. Every accessor checks what it returns
// (shapes, index ranges) and throws InvalidInputException with one line naming the file and
// the dataset, e.g. "out.h5: /mesh/faces has vertex index 12 out of range [0, 8)"; opening a
// missing or non-HDF5 file throws the same way ("out.h5: file not found").
//
// What the commands need is required (a missing dataset or attribute throws); the rest of a
// group is read when present and left empty (0, "") otherwise, so files of older writers that
// lack a descriptive field still open.
//
// Not thread-safe (io/hdf5_file.h): one thread at a time in the whole process.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/result_file.h"
#include "kernels/geodesic_table.h"
#include "kernels/triangle_mesh.h"

namespace rsym {

class Hdf5Reader;

// /mesh. mesh: V x 3 vertices, F x 3 faces (F > 0, indices in [0, V)).
struct ResultMesh {
  TriangleMesh mesh;
  std::vector<int> input_vertex;              // V: nearest input-file vertex of each processed vertex
  std::vector<int> nearest_processed_vertex;  // V_input: each in [0, V)
};

// /samples.
struct ResultSamples {
  std::vector<int> vertex;                 // S: processed vertex of each sample, in [0, V)
  std::vector<double> tangent_frame;       // S x 6 row-major: e1 then e2
  std::vector<float> boundary_distance;    // S
};

// /geodesics: the CSR table (row i = entries offsets[i] .. offsets[i+1] - 1).
struct ResultGeodesics {
  double max_distance = 0;
  std::vector<std::int64_t> offsets;    // S + 1
  std::vector<std::int32_t> neighbor;   // nnz
  std::vector<float> distance;          // nnz
  std::vector<float> direction;         // nnz x 2 row-major: (cos a, sin a)
};

// /slippage (paper Section 3).
struct ResultSlippage {
  Eigen::MatrixXd eigenvalues;              // S x k, normalized
  std::vector<std::uint8_t> slippability;   // S, each 0..3
  std::vector<int> disk_size;               // S
  std::vector<double> mean_eigenvalue;      // S
  std::optional<double> threshold;          // absent in hand-made files
  std::string threshold_rule;
  std::string normalization;
  double radius = 0;
  std::int64_t disk_size_min = 0, disk_size_max = 0;
  double disk_size_mean = 0;
};

// /discrete (paper Section 4.1). The int64 counts: ResultFileReader::discrete_count.
// The tables are checked: columns of one length, samples in [0, S), pair map ids in [0, M),
// orientations +1 or -1, finite reals.
struct ResultDiscrete {
  std::vector<int> candidate_samples;  // C
  CandidatePairTable candidates;       // Q (empty when the file has none)
  GrownMapTable maps;                  // M
  SymmetricPairTable pairs;            // P
  double epsilon = 0;
  // The global symmetry maps, largest domain first; empty when there are none or the file
  // predates them (has_symmetry_maps says which). Images in [-1, V_input), checked.
  bool has_symmetry_maps = false;
  std::vector<SymmetryMapRecord> symmetry_maps;
};

// /sfe (paper Section 4.2).
struct ResultEmbedding {
  Eigen::MatrixXd coordinates;  // S x k
  Eigen::VectorXd eigenvalues;  // k
  double sigma = 0;
};

// Row counts of the main datasets, from their shapes (no data read).
struct ResultSizes {
  long long input_vertices = 0;  // /mesh/nearest_processed_vertex
  long long vertices = 0;
  long long faces = 0;
  long long samples = 0;
  long long table_entries = 0;   // /geodesics/neighbor
};

class ResultFileReader {
 public:
  // Opens scale `scale` of `path` read-only (io/result_schema.h: 0 is the root, k the group
  // /scales/<k>; every accessor below reads that scale); throws InvalidInputException when the
  // file is missing, not HDF5, or has no such scale.
  explicit ResultFileReader(const std::string& path, int scale = 0);
  ~ResultFileReader();
  ResultFileReader(ResultFileReader&&) noexcept;
  ResultFileReader& operator=(ResultFileReader&&) noexcept;

  const std::string& path() const { return path_; }

  std::int64_t format_version() const;
  // The scales in the file (root attribute scale_count; 1 when absent) and the one read.
  int scale_count() const { return static_cast<int>(scale_count_); }
  int scale() const { return scale_; }
  // The root attributes; rsym_version, created_utc, input_sha256 and parameters are required.
  const ResultHeader& header() const;
  ResultSizes sizes() const;

  const ResultMesh& mesh() const;            // requires vertices, faces, nearest_processed_vertex
  const ResultSamples& samples() const;      // requires vertex
  const ResultGeodesics& geodesics() const;  // requires the whole group
  // Requires eigenvalues and slippability ("FILE: no /slippage/eigenvalues (...)" when absent).
  const ResultSlippage& slippage() const;

  // /discrete/pairs exists (the discrete stages ran).
  bool has_discrete() const;
  const ResultDiscrete& discrete() const;  // requires pairs
  // /discrete's slippage_threshold attribute (set by `rsym reclassify`), if present.
  std::optional<double> discrete_threshold() const;
  // The int64 attribute `name` of /discrete (discrete_counts in engine/shape_state.h), if present.
  std::optional<std::int64_t> discrete_count(const std::string& name) const;

  // /sfe/embedding exists (some pairs were found).
  bool has_embedding() const;
  const ResultEmbedding& embedding() const;  // requires embedding ("FILE: no /sfe/embedding (...)")

  // Reads and checks every group the file has (mesh, samples, slippage, and geodesics,
  // discrete, sfe when present), for commands that pass the whole file on (`rsym reclassify`).
  void validate() const;

  // Wall seconds of each stage (/timing "<stage>_seconds"), nullopt where absent.
  std::vector<std::optional<double>> stage_seconds(const std::vector<std::string>& stages) const;

 private:
  std::size_t rows_of(const char* dataset) const;

  std::string path_;
  std::unique_ptr<Hdf5Reader> file_;
  std::int64_t scale_count_ = 1;
  int scale_ = 0;
  mutable std::optional<ResultHeader> header_;
  mutable std::optional<ResultMesh> mesh_;
  mutable std::optional<ResultSamples> samples_;
  mutable std::optional<ResultGeodesics> geodesics_;
  mutable std::optional<ResultSlippage> slippage_;
  void read_symmetry_maps(ResultDiscrete& out) const;
  mutable std::optional<ResultDiscrete> discrete_;
  mutable std::optional<ResultEmbedding> embedding_;
};

// The file's /geodesics as the engine's geodesic table (kernels/geodesic_table.h): the same
// rows, each entry's angle atan2 of its stored (cos, sin). Throws as geodesics() does, and
// InvalidInputException naming the file when a row's neighbours are not increasing.
GeodesicTable read_geodesic_table(const ResultFileReader& file);

}  // namespace rsym

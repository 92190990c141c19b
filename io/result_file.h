// The rsym results file (docs/FORMAT.md), written incrementally by the engine's single
// serial writer node: header and mesh first, geodesic rows in blocks as they are computed,
// then the row offsets. Everything goes to a temporary unique to the run (io/output_file.h), renamed to PATH by commit(), so an
// interrupted run never leaves a file that looks finished.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "io/result_schema.h"
#include "kernels/discrete_candidates.h"
#include "kernels/isometric_region_growing.h"
#include "kernels/geodesic_table.h"
#include "kernels/triangle_mesh.h"

namespace rsym {

struct ResultHeader {
  std::string rsym_version;
  std::string command_line;
  std::string created_utc;     // ISO 8601, e.g. 2026-12-13T10:00:00Z
  std::string input_path;
  std::string input_sha256;
  std::string parameters_json;
  double area_scale = 1;       // linear factor applied to the input coordinates
  double intrinsic_radius = 0; // R = sqrt(100 / pi)
  double radius = 0;           // r
  double sample_spacing = 0;   // s
  int scale_count = 1;         // K scales in the file (stored at the root by scale 0's header)
};

class Hdf5Writer;

// What /slippage holds (paper Section 3); pointers to the engine's arrays, S rows each.
struct SlippageRecord {
  const Eigen::MatrixXd* eigenvalues = nullptr;            // S x k normalized, ascending
  const std::vector<std::uint8_t>* slippability = nullptr;  // S, 0..3
  const std::vector<int>* disk_size = nullptr;              // S, samples in the r-disk
  const std::vector<double>* mean_eigenvalue = nullptr;     // S, trace(A) / 2n (raw scale)
  double threshold = 0;        // on the normalized eigenvalues
  std::string threshold_rule;  // how the threshold was chosen
  double radius = 0;           // r
};

// The tables of /discrete (docs/FORMAT.md), one vector per named column, every column of a
// table the same length (an entry per row). Samples are indices into /samples/vertex.
// /discrete/candidates: the point pairs kept by descriptor pruning.
struct CandidatePairTable {
  std::vector<std::int32_t> source_sample, target_sample;
  std::vector<double> wks_distance, context_distance;
  std::size_t size() const { return source_sample.size(); }
  bool operator==(const CandidatePairTable& o) const {
    return source_sample == o.source_sample && target_sample == o.target_sample && wks_distance == o.wks_distance &&
           context_distance == o.context_distance;
  }
};
// /discrete/maps: the grown maps that found pairs, entry index = map id.
struct GrownMapTable {
  std::vector<std::int32_t> source_sample, target_sample;  // the seed
  std::vector<double> angle;                                // the seed's rotation (radians)
  std::vector<std::int32_t> orientation;                    // +1 preserving, -1 reversing
  std::vector<std::int32_t> region_size;                    // samples in V
  std::vector<double> max_stretch;                          // largest checked stretch
  std::size_t size() const { return source_sample.size(); }
  void push_back(std::int32_t source, std::int32_t target, double a, std::int32_t o, std::int32_t size, double stretch) {
    source_sample.push_back(source);
    target_sample.push_back(target);
    angle.push_back(a);
    orientation.push_back(o);
    region_size.push_back(size);
    max_stretch.push_back(stretch);
  }
  bool operator==(const GrownMapTable& o) const {
    return source_sample == o.source_sample && target_sample == o.target_sample && angle == o.angle &&
           orientation == o.orientation && region_size == o.region_size && max_stretch == o.max_stretch;
  }
};
// /discrete/pairs: the (epsilon, r)-symmetric sample pairs.
struct SymmetricPairTable {
  std::vector<std::int32_t> sample, image;  // s and f(s)
  std::vector<std::int32_t> map;            // the map id (entry of GrownMapTable)
  std::vector<double> stretch;              // the largest stretch over s's disk
  std::size_t size() const { return sample.size(); }
  void clear() {
    sample.clear();
    image.clear();
    map.clear();
    stretch.clear();
  }
  void push_back(std::int32_t s, std::int32_t f, std::int32_t m, double e) {
    sample.push_back(s);
    image.push_back(f);
    map.push_back(m);
    stretch.push_back(e);
  }
  bool operator==(const SymmetricPairTable& o) const {
    return sample == o.sample && image == o.image && map == o.map && stretch == o.stretch;
  }
};

// What /discrete starts with (paper Section 4.1).
struct DiscreteRecord {
  const DiscreteCandidates* candidates = nullptr;
  double epsilon = 0;
  double slippage_threshold = 0;  // the tolerance the seeds are non-slippable at
};

// One global symmetry map (kernels/symmetry_maps.h) on the input mesh's vertices: a row of
// /discrete/symmetry_maps with its row of symmetry_map_info and its member rows.
struct SymmetryMapRecord {
  int orientation = 1;      // +1 orientation preserving, -1 reversing
  int domain_samples = 0;   // samples with an image
  int domain_vertices = 0;  // input vertices with an image
  std::vector<int> image;   // V_input: the image input vertex of each input vertex, -1 outside
  struct Member {
    int map = 0;        // row of /discrete/maps
    int direction = 1;  // +1 the map, -1 its inverse
  };
  std::vector<Member> members;
  double distortion = -1;  // median whole-surface distortion (mesh units); -1 unknown (older files)
};

class ResultFileWriter {
 public:
  // Creates the temporary of final_path; throws OutputException when it cannot.
  explicit ResultFileWriter(const std::string& final_path);
  ~ResultFileWriter();  // abandons (removes the temporary) unless committed

  void write_header(const ResultHeader& header);
  // Scale `scale` >= 1 of a file of several: later writes go to /scales/<scale> (io/result_schema.h),
  // which gets the header's attributes and a soft link to /mesh; the samples, geodesics, discrete
  // and embedding of the previous scale must be complete. Scale 0 is the root (write_header).
  void begin_scale(int scale, const ResultHeader& header);
  // mesh: V x 3 / F x 3; input_vertex: V; nearest_processed_vertex: V_input.
  void write_mesh(const TriangleMesh& mesh, const std::vector<int>& input_vertex,
                  const std::vector<int>& nearest_processed_vertex);
  // sample_vertex: S; tangent_frames: S x 6 row-major (e1 then e2 of each sample's frame).
  void write_samples(const std::vector<int>& sample_vertex, const std::vector<double>& tangent_frames);
  // Appends the table's blocks in order (block 0, 1, ...), each as a whole.
  void begin_geodesics(double max_distance);
  void append_geodesic_block(const GeodesicTable& table, int block);
  // Writes /geodesics/offsets and /samples/boundary_distance from the rows appended so far.
  void end_geodesics();
  long long geodesic_entries() const { return static_cast<long long>(offsets_.back()); }
  long long geodesic_rows() const { return static_cast<long long>(offsets_.size()) - 1; }

  // Writes the /slippage group.
  void write_slippage(const SlippageRecord& record);

  // The /discrete group: candidates and pruning counts first, then grown maps as they come
  // (map ids in order of arrival), then the attributes with the totals.
  void begin_discrete(const DiscreteRecord& record);
  void append_grown_map(const RegionGrowingSeed& seed, int region_size, double max_stretch,
                        const std::vector<SymmetricSamplePair>& pairs);
  void end_discrete();
  // /discrete/symmetry_maps, symmetry_map_info and symmetry_map_members (G may be 0; every
  // map's image has input_vertices entries).
  void write_symmetry_maps(const std::vector<SymmetryMapRecord>& maps, std::size_t input_vertices);
  // int64 attributes `name` = value on `group`.
  void write_counts(const std::string& group, const std::vector<std::pair<std::string, long long>>& counts);
  // The /discrete counts (write_counts on /discrete).
  void write_discrete_counts(const std::vector<std::pair<std::string, long long>>& counts);
  long long maps_written() const { return maps_written_; }
  long long pairs_written() const { return pairs_written_; }
  // The /sfe group (Section 4.2): S x K coordinates, K eigenvalues.
  void write_embedding(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& eigenvalues, double sigma);

  // The /timing group: one float64 attribute `<name>_seconds` per (name, seconds), one int64
  // attribute `<name>` per (name, count).
  void write_timing(const std::vector<std::pair<std::string, double>>& stage_seconds,
                    const std::vector<std::pair<std::string, std::int64_t>>& counts = {});

  // Closes and renames the temporary to PATH.
  void commit();
  // Closes and removes the temporary (a failed or interrupted shape leaves nothing behind).
  void abandon();

  const std::string& final_path() const { return final_path_; }

 private:
  struct Streams;
  struct DiscreteStreams;
  std::string final_path_;
  std::unique_ptr<Hdf5Writer> file_;
  // Declared after file_: the datasets are destroyed (flushed) before the file.
  std::unique_ptr<Streams> streams_;
  std::unique_ptr<DiscreteStreams> discrete_;
  long long maps_written_ = 0, pairs_written_ = 0;
  std::vector<std::int64_t> offsets_{0};
  std::vector<float> boundary_distance_;  // per row, written with the offsets
  bool finished_ = false;
};

// Edits an existing results file in place (Hdf5Writer::Mode::Edit: not atomic; `rsym
// reclassify` therefore edits a temporary copy and renames it). Opening a
// missing or non-HDF5 file throws InvalidInputException naming it; writes throw
// OutputException. Changes are on disk after close() (or the destructor, quietly).
class ResultFileUpdater {
 public:
  // Edits scale `scale` of the file (io/result_schema.h: 0 the root, k the group /scales/<k>).
  explicit ResultFileUpdater(const std::string& path, int scale = 0);
  ~ResultFileUpdater();

  // Replaces /slippage/slippability (S classes) and the threshold and threshold_rule attributes
  // (`rsym reclassify`); nothing else changes.
  void write_slippability(const std::vector<std::uint8_t>& classes, double threshold, const std::string& rule);
  // Sets /discrete's slippage_threshold attribute: the threshold the discrete stages ran at.
  void write_discrete_threshold(double threshold);
  // Replace /discrete/maps or /discrete/pairs with the table (hand-made files in tests; a
  // pair's map must be an entry of the maps table for the reader to accept it).
  void write_discrete_maps(const GrownMapTable& maps);
  void write_discrete_pairs(const SymmetricPairTable& pairs);
  // Replaces the /sfe group's embedding (S x K), eigenvalues (K) and sigma.
  void write_embedding(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& eigenvalues, double sigma);
  // Removes the /discrete or /sfe group (no-op if absent).
  void remove_discrete();
  void remove_embedding();

  void close();

 private:
  std::unique_ptr<Hdf5Writer> file_;
};

// Current UTC time as ISO 8601 ("2026-12-13T10:00:00Z").
std::string utc_timestamp();

}  // namespace rsym

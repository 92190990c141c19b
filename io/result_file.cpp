#include "io/result_file.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "io/hdf5_file.h"
#include "kernels/errors.h"

namespace rsym {

// The growable geodesic datasets, fed block by block.
struct ResultFileWriter::Streams {
  AppendableDataset<std::int32_t> neighbor;
  AppendableDataset<float> distance;
  AppendableDataset<float> direction;
};

// The growable /discrete datasets: one row per map and per pair, appended as maps arrive.
struct ResultFileWriter::DiscreteStreams {
  AppendableDataset<double> maps;   // source, target, angle, orientation, region size, max stretch
  AppendableDataset<double> pairs;  // sample, image, map id, stretch
  std::vector<double> buffer;
};

ResultFileWriter::ResultFileWriter(const std::string& final_path)
    : final_path_(final_path), file_(std::make_unique<Hdf5Writer>(final_path)) {}

ResultFileWriter::~ResultFileWriter() {
  if (!finished_) abandon();
}

void ResultFileWriter::write_header(const ResultHeader& header) {
  Hdf5Writer& f = *file_;
  f.write_attribute("/", "format_version", static_cast<std::int64_t>(kResultFormatVersion));
  f.write_attribute("/", "rsym_version", header.rsym_version);
  f.write_attribute("/", "command_line", header.command_line);
  f.write_attribute("/", "created_utc", header.created_utc);
  f.write_attribute("/", "input_path", header.input_path);
  f.write_attribute("/", "input_sha256", header.input_sha256);
  f.write_attribute("/", "parameters", header.parameters_json);
  f.write_attribute("/", "area_scale", header.area_scale);
  f.write_attribute("/", "R", header.intrinsic_radius);
  f.write_attribute("/", "r", header.radius);
  f.write_attribute("/", "sample_spacing", header.sample_spacing);
}

void ResultFileWriter::write_mesh(const TriangleMesh& mesh, const std::vector<int>& input_vertex,
                                  const std::vector<int>& nearest_processed_vertex) {
  file_->write_dataset("/mesh/vertices", mesh.vertices.data(), mesh.vertices.rows(), 3);
  file_->write_dataset("/mesh/faces", mesh.faces.data(), mesh.faces.rows(), 3);
  file_->write_dataset("/mesh/input_vertex", input_vertex);
  file_->write_dataset("/mesh/nearest_processed_vertex", nearest_processed_vertex);
}

void ResultFileWriter::write_samples(const std::vector<int>& sample_vertex,
                                     const std::vector<double>& tangent_frames) {
  file_->write_dataset("/samples/vertex", sample_vertex);
  file_->write_dataset("/samples/tangent_frame", tangent_frames, 6);
}

void ResultFileWriter::begin_geodesics(double max_distance) {
  file_->write_attribute("/geodesics", "max_distance", max_distance);
  streams_.reset(new Streams{file_->create_appendable<std::int32_t>("/geodesics/neighbor"),
                             file_->create_appendable<float>("/geodesics/distance"),
                             file_->create_appendable<float>("/geodesics/direction", 2)});
}

void ResultFileWriter::append_geodesic_block(const GeodesicTable& table, int block) {
  const GeodesicTable::BlockEntries entries = table.block_entries(block);
  const std::size_t n = entries.neighbor.size();
  streams_->neighbor.append(entries.neighbor.data(), n);
  streams_->distance.append(entries.distance.data(), n);
  // The file stores the unit direction (cos a, sin a): no angle convention to get wrong.
  streams_->direction.append(entries.direction, n);
  for (int i = table.block_begin(block); i < table.block_end(block); ++i) {
    offsets_.push_back(offsets_.back() + static_cast<std::int64_t>(table.row(i).size()));
    boundary_distance_.push_back(table.row(i).boundary_distance);
  }
}

void ResultFileWriter::end_geodesics() {
  streams_->neighbor.close();
  streams_->distance.close();
  streams_->direction.close();
  file_->write_dataset("/geodesics/offsets", offsets_);
  file_->write_dataset("/samples/boundary_distance", boundary_distance_);
}

void ResultFileWriter::write_slippage(const SlippageRecord& record) {
  // Row-major copy: HDF5 rows are samples.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> eigenvalues =
      *record.eigenvalues;
  file_->write_dataset("/slippage/eigenvalues", eigenvalues.data(), eigenvalues.rows(),
                       eigenvalues.cols());
  file_->write_dataset("/slippage/slippability", *record.slippability);
  file_->write_dataset("/slippage/disk_size", *record.disk_size);
  file_->write_dataset("/slippage/mean_eigenvalue", *record.mean_eigenvalue);
  file_->write_attribute("/slippage", "threshold", record.threshold);
  file_->write_attribute("/slippage", "threshold_rule", record.threshold_rule);
  file_->write_attribute("/slippage", "normalization", kSlippageNormalization);
  file_->write_attribute("/slippage", "radius", record.radius);
  const std::vector<int>& n = *record.disk_size;
  long long total = 0;
  int smallest = n.empty() ? 0 : n.front(), largest = smallest;
  for (int size : n) {
    total += size;
    smallest = std::min(smallest, size);
    largest = std::max(largest, size);
  }
  file_->write_attribute("/slippage", "disk_size_min", static_cast<std::int64_t>(smallest));
  file_->write_attribute("/slippage", "disk_size_max", static_cast<std::int64_t>(largest));
  file_->write_attribute("/slippage", "disk_size_mean", n.empty() ? 0.0 : double(total) / n.size());
}

void ResultFileWriter::begin_discrete(const DiscreteRecord& record) {
  const DiscreteCandidates& c = *record.candidates;
  std::vector<double> candidates;
  candidates.reserve(4 * c.pairs_after_descriptor.size());
  for (const CandidatePair& pair : c.pairs_after_descriptor) {
    candidates.push_back(pair.source);
    candidates.push_back(pair.target);
    candidates.push_back(pair.descriptor_distance);
    candidates.push_back(pair.context_distance);
  }
  file_->write_dataset("/discrete/candidates", candidates, 4);
  std::vector<std::int32_t> candidate_samples(c.candidate_samples.begin(), c.candidate_samples.end());
  file_->write_dataset("/discrete/candidate_samples", candidate_samples);
  file_->write_attribute("/discrete", "epsilon", record.epsilon);
  discrete_.reset(new DiscreteStreams{file_->create_appendable<double>("/discrete/maps", 6),
                                      file_->create_appendable<double>("/discrete/pairs", 4), {}});
}

void ResultFileWriter::append_grown_map(const RegionGrowingSeed& seed, int region_size, double max_stretch,
                                        const std::vector<SymmetricSamplePair>& pairs) {
  const double map_row[6] = {double(seed.source), double(seed.target), seed.angle, double(seed.orientation),
                             double(region_size), max_stretch};
  discrete_->maps.append(map_row, 1);
  std::vector<double>& buffer = discrete_->buffer;
  buffer.clear();
  for (const SymmetricSamplePair& pair : pairs) {
    buffer.push_back(pair.sample);
    buffer.push_back(pair.image);
    buffer.push_back(static_cast<double>(maps_written_));
    buffer.push_back(pair.stretch);
  }
  discrete_->pairs.append(buffer.data(), pairs.size());
  ++maps_written_;
  pairs_written_ += static_cast<long long>(pairs.size());
}

void ResultFileWriter::end_discrete() {
  if (!discrete_) return;
  discrete_->maps.close();
  discrete_->pairs.close();
}

void ResultFileWriter::write_counts(const std::string& group,
                                    const std::vector<std::pair<std::string, long long>>& counts) {
  for (const auto& [name, value] : counts) file_->write_attribute(group, name, static_cast<std::int64_t>(value));
}

void ResultFileWriter::write_embedding(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& eigenvalues,
                                       double sigma) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = coordinates;
  file_->write_dataset("/sfe/embedding", rows.data(), rows.rows(), rows.cols());
  file_->write_dataset("/sfe/eigenvalues", eigenvalues.data(), eigenvalues.size());
  file_->write_attribute("/sfe", "sigma", sigma);
}

void ResultFileWriter::write_timing(const std::vector<std::pair<std::string, double>>& stage_seconds) {
  for (const auto& [stage, seconds] : stage_seconds) file_->write_attribute("/timing", stage + "_seconds", seconds);
}

void ResultFileWriter::commit() {
  file_->close();  // renames PATH.tmp to PATH
  finished_ = true;
}

void ResultFileWriter::abandon() {
  discrete_.reset();
  streams_.reset();
  file_.reset();  // the writer removes PATH.tmp when destroyed unclosed
  finished_ = true;
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace rsym

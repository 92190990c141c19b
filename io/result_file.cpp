#include "io/result_file.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "io/hdf5_file.h"
#include "kernels/errors.h"

namespace rsym {

namespace {
namespace schema = result_schema;
constexpr const char* kRoot = schema::root::kGroup;

// The /sfe group (Section 4.2): S x K coordinates (a 1-D dataset when K = 1), K eigenvalues.
void write_embedding_group(Hdf5Writer& file, const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& eigenvalues,
                           double sigma) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = coordinates;
  file.write_dataset(schema::sfe::kEmbedding, rows.data(), rows.rows(), rows.cols());
  file.write_dataset(schema::sfe::kEigenvalues, eigenvalues.data(), eigenvalues.size());
  file.write_attribute(schema::sfe::kGroup, schema::sfe::kSigma, sigma);
}

// Each /discrete table as its columns (whole datasets).
void write_candidate_table(Hdf5Writer& file, const CandidatePairTable& candidates) {
  namespace columns = schema::discrete::candidates;
  file.write_dataset(columns::kSourceSample, candidates.source_sample);
  file.write_dataset(columns::kTargetSample, candidates.target_sample);
  file.write_dataset(columns::kWksDistance, candidates.wks_distance);
  file.write_dataset(columns::kContextDistance, candidates.context_distance);
}

void write_map_table(Hdf5Writer& file, const GrownMapTable& maps) {
  namespace columns = schema::discrete::maps;
  file.write_dataset(columns::kSourceSample, maps.source_sample);
  file.write_dataset(columns::kTargetSample, maps.target_sample);
  file.write_dataset(columns::kAngle, maps.angle);
  file.write_dataset(columns::kOrientation, maps.orientation);
  file.write_dataset(columns::kRegionSize, maps.region_size);
  file.write_dataset(columns::kMaxStretch, maps.max_stretch);
}

void write_pair_table(Hdf5Writer& file, const SymmetricPairTable& pairs) {
  file.write_dataset(schema::discrete::pairs::kSample, pairs.sample);
  file.write_dataset(schema::discrete::pairs::kImage, pairs.image);
  file.write_dataset(schema::discrete::pairs::kMap, pairs.map);
  file.write_dataset(schema::discrete::pairs::kStretch, pairs.stretch);
}

}  // namespace

// The growable geodesic datasets, fed block by block.
struct ResultFileWriter::Streams {
  AppendableDataset<std::int32_t> neighbor;
  AppendableDataset<float> distance;
  AppendableDataset<float> direction;
};

// The growable /discrete columns: one entry per map and per pair, appended as maps arrive.
struct ResultFileWriter::DiscreteStreams {
  explicit DiscreteStreams(Hdf5Writer& f)
      : map_source(f.create_appendable<std::int32_t>(schema::discrete::maps::kSourceSample)),
        map_target(f.create_appendable<std::int32_t>(schema::discrete::maps::kTargetSample)),
        map_angle(f.create_appendable<double>(schema::discrete::maps::kAngle)),
        map_orientation(f.create_appendable<std::int32_t>(schema::discrete::maps::kOrientation)),
        map_region_size(f.create_appendable<std::int32_t>(schema::discrete::maps::kRegionSize)),
        map_max_stretch(f.create_appendable<double>(schema::discrete::maps::kMaxStretch)),
        pair_sample(f.create_appendable<std::int32_t>(schema::discrete::pairs::kSample)),
        pair_image(f.create_appendable<std::int32_t>(schema::discrete::pairs::kImage)),
        pair_map(f.create_appendable<std::int32_t>(schema::discrete::pairs::kMap)),
        pair_stretch(f.create_appendable<double>(schema::discrete::pairs::kStretch)) {}
  void close() {
    map_source.close();
    map_target.close();
    map_angle.close();
    map_orientation.close();
    map_region_size.close();
    map_max_stretch.close();
    pair_sample.close();
    pair_image.close();
    pair_map.close();
    pair_stretch.close();
  }
  AppendableDataset<std::int32_t> map_source, map_target;
  AppendableDataset<double> map_angle;
  AppendableDataset<std::int32_t> map_orientation, map_region_size;
  AppendableDataset<double> map_max_stretch;
  AppendableDataset<std::int32_t> pair_sample, pair_image, pair_map;
  AppendableDataset<double> pair_stretch;
  SymmetricPairTable buffer;
};

ResultFileWriter::ResultFileWriter(const std::string& final_path)
    : final_path_(final_path), file_(std::make_unique<Hdf5Writer>(final_path)) {}

ResultFileWriter::~ResultFileWriter() {
  if (!finished_) abandon();
}

void ResultFileWriter::write_header(const ResultHeader& header) {
  Hdf5Writer& f = *file_;
  f.write_attribute(kRoot, schema::root::kFormatVersion, static_cast<std::int64_t>(kResultFormatVersion));
  f.write_attribute(kRoot, schema::root::kRsymVersion, header.rsym_version);
  f.write_attribute(kRoot, schema::root::kCommandLine, header.command_line);
  f.write_attribute(kRoot, schema::root::kCreatedUtc, header.created_utc);
  f.write_attribute(kRoot, schema::root::kInputPath, header.input_path);
  f.write_attribute(kRoot, schema::root::kInputSha256, header.input_sha256);
  f.write_attribute(kRoot, schema::root::kParameters, header.parameters_json);
  f.write_attribute(kRoot, schema::root::kAreaScale, header.area_scale);
  f.write_attribute(kRoot, schema::root::kIntrinsicRadius, header.intrinsic_radius);
  f.write_attribute(kRoot, schema::root::kRadius, header.radius);
  f.write_attribute(kRoot, schema::root::kSampleSpacing, header.sample_spacing);
  if (header.scale_count > 1)
    f.write_attribute(kRoot, schema::root::kScaleCount, static_cast<std::int64_t>(header.scale_count));
}

void ResultFileWriter::begin_scale(int scale, const ResultHeader& header) {
  if (scale < 1) throw std::invalid_argument("ResultFileWriter::begin_scale: scale 0 is the root");
  discrete_.reset();
  streams_.reset();
  offsets_.assign(1, 0);
  boundary_distance_.clear();
  maps_written_ = pairs_written_ = 0;
  file_->set_base_group(schema::scales::group(scale));
  ResultHeader scale_header = header;
  scale_header.scale_count = 1;  // the count is the file's, at the root only
  write_header(scale_header);
  file_->write_soft_link(schema::mesh::kGroup, schema::mesh::kGroup);
}

void ResultFileWriter::write_mesh(const TriangleMesh& mesh, const std::vector<int>& input_vertex,
                                  const std::vector<int>& nearest_processed_vertex) {
  file_->write_dataset(schema::mesh::kVertices, mesh.vertices.data(), mesh.vertices.rows(), 3);
  file_->write_dataset(schema::mesh::kFaces, mesh.faces.data(), mesh.faces.rows(), 3);
  file_->write_dataset(schema::mesh::kInputVertex, input_vertex);
  file_->write_dataset(schema::mesh::kNearestProcessedVertex, nearest_processed_vertex);
}

void ResultFileWriter::write_samples(const std::vector<int>& sample_vertex,
                                     const std::vector<double>& tangent_frames) {
  file_->write_dataset(schema::samples::kVertex, sample_vertex);
  file_->write_dataset(schema::samples::kTangentFrame, tangent_frames, 6);
}

void ResultFileWriter::begin_geodesics(double max_distance) {
  file_->write_attribute(schema::geodesics::kGroup, schema::geodesics::kMaxDistance, max_distance);
  // Only the neighbour ids are deflated (to about a quarter). Deflate saves a fifth of the
  // float distances and less of the unit directions, at most of the writer's time for the
  // table, so those two are stored as they are.
  streams_.reset(new Streams{file_->create_appendable<std::int32_t>(schema::geodesics::kNeighbor),
                             file_->create_appendable<float>(schema::geodesics::kDistance, 1, 65536,
                                                             Hdf5Writer::Compression::None),
                             file_->create_appendable<float>(schema::geodesics::kDirection, 2, 65536,
                                                             Hdf5Writer::Compression::None)});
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
  file_->write_dataset(schema::geodesics::kOffsets, offsets_);
  file_->write_dataset(schema::samples::kBoundaryDistance, boundary_distance_);
}

void ResultFileWriter::write_slippage(const SlippageRecord& record) {
  // Row-major copy: HDF5 rows are samples.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> eigenvalues =
      *record.eigenvalues;
  file_->write_dataset(schema::slippage::kEigenvalues, eigenvalues.data(), eigenvalues.rows(),
                       eigenvalues.cols());
  file_->write_dataset(schema::slippage::kSlippability, *record.slippability);
  file_->write_dataset(schema::slippage::kDiskSize, *record.disk_size);
  file_->write_dataset(schema::slippage::kMeanEigenvalue, *record.mean_eigenvalue);
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kThreshold, record.threshold);
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kThresholdRule, record.threshold_rule);
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kNormalization, kSlippageNormalization);
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kRadius, record.radius);
  const std::vector<int>& n = *record.disk_size;
  long long total = 0;
  int smallest = n.empty() ? 0 : n.front(), largest = smallest;
  for (int size : n) {
    total += size;
    smallest = std::min(smallest, size);
    largest = std::max(largest, size);
  }
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kDiskSizeMin, static_cast<std::int64_t>(smallest));
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kDiskSizeMax, static_cast<std::int64_t>(largest));
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kDiskSizeMean,
                         n.empty() ? 0.0 : double(total) / n.size());
}

void ResultFileWriter::begin_discrete(const DiscreteRecord& record) {
  const DiscreteCandidates& c = *record.candidates;
  CandidatePairTable candidates;
  for (const CandidatePair& pair : c.pairs_after_descriptor) {
    candidates.source_sample.push_back(pair.source);
    candidates.target_sample.push_back(pair.target);
    candidates.wks_distance.push_back(pair.descriptor_distance);
    candidates.context_distance.push_back(pair.context_distance);
  }
  write_candidate_table(*file_, candidates);
  std::vector<std::int32_t> candidate_samples(c.candidate_samples.begin(), c.candidate_samples.end());
  file_->write_dataset(schema::discrete::kCandidateSamples, candidate_samples);
  file_->write_attribute(schema::discrete::kGroup, schema::discrete::kEpsilon, record.epsilon);
  file_->write_attribute(schema::discrete::kGroup, schema::discrete::kSlippageThreshold, record.slippage_threshold);
  discrete_ = std::make_unique<DiscreteStreams>(*file_);
}

void ResultFileWriter::append_grown_map(const RegionGrowingSeed& seed, int region_size, double max_stretch,
                                        const std::vector<SymmetricSamplePair>& pairs) {
  DiscreteStreams& d = *discrete_;
  const std::int32_t source = seed.source, target = seed.target, orientation = seed.orientation, size = region_size;
  d.map_source.append(&source, 1);
  d.map_target.append(&target, 1);
  d.map_angle.append(&seed.angle, 1);
  d.map_orientation.append(&orientation, 1);
  d.map_region_size.append(&size, 1);
  d.map_max_stretch.append(&max_stretch, 1);
  SymmetricPairTable& buffer = d.buffer;
  buffer.clear();  // keeps its capacity from map to map
  for (const SymmetricSamplePair& pair : pairs)
    buffer.push_back(pair.sample, pair.image, static_cast<std::int32_t>(maps_written_), pair.stretch);
  d.pair_sample.append(buffer.sample);
  d.pair_image.append(buffer.image);
  d.pair_map.append(buffer.map);
  d.pair_stretch.append(buffer.stretch);
  ++maps_written_;
  pairs_written_ += static_cast<long long>(pairs.size());
}

void ResultFileWriter::end_discrete() {
  if (!discrete_) return;
  discrete_->close();
}

void ResultFileWriter::write_symmetry_maps(const std::vector<SymmetryMapRecord>& maps,
                                           std::size_t input_vertices) {
  std::vector<std::int32_t> images, info, members;
  std::vector<double> distortion;
  images.reserve(maps.size() * input_vertices);
  for (std::size_t g = 0; g < maps.size(); ++g) {
    const SymmetryMapRecord& map = maps[g];
    if (map.image.size() != input_vertices)
      throw std::invalid_argument("write_symmetry_maps: map " + std::to_string(g) + " has " +
                                  std::to_string(map.image.size()) + " images, not one per input vertex");
    images.insert(images.end(), map.image.begin(), map.image.end());
    info.insert(info.end(), {map.orientation, static_cast<std::int32_t>(map.members.size()), map.domain_samples,
                             map.domain_vertices});
    for (const SymmetryMapRecord::Member& member : map.members)
      members.insert(members.end(), {static_cast<std::int32_t>(g), member.map, member.direction});
    distortion.push_back(map.distortion);
  }
  file_->write_dataset(schema::discrete::kSymmetryMaps, images, input_vertices);
  file_->write_dataset(schema::discrete::kSymmetryMapInfo, info, 4);
  file_->write_dataset(schema::discrete::kSymmetryMapMembers, members, 3);
  file_->write_dataset(schema::discrete::kSymmetryMapDistortion, distortion, 1);
}

void ResultFileWriter::write_counts(const std::string& group,
                                    const std::vector<std::pair<std::string, long long>>& counts) {
  for (const auto& [name, value] : counts) file_->write_attribute(group, name, static_cast<std::int64_t>(value));
}

void ResultFileWriter::write_discrete_counts(const std::vector<std::pair<std::string, long long>>& counts) {
  write_counts(schema::discrete::kGroup, counts);
}

void ResultFileWriter::write_embedding(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& eigenvalues,
                                       double sigma) {
  write_embedding_group(*file_, coordinates, eigenvalues, sigma);
}

void ResultFileWriter::write_timing(const std::vector<std::pair<std::string, double>>& stage_seconds,
                                    const std::vector<std::pair<std::string, std::int64_t>>& counts) {
  for (const auto& [stage, seconds] : stage_seconds)
    file_->write_attribute(schema::timing::kGroup, stage + schema::timing::kSecondsSuffix, seconds);
  for (const auto& [name, count] : counts) file_->write_attribute(schema::timing::kGroup, name, count);
}

void ResultFileWriter::commit() {
  file_->close();  // renames the temporary to PATH
  finished_ = true;
}

void ResultFileWriter::abandon() {
  discrete_.reset();
  streams_.reset();
  file_.reset();  // the writer removes the temporary when destroyed unclosed
  finished_ = true;
}

ResultFileUpdater::ResultFileUpdater(const std::string& path, int scale)
    : file_(std::make_unique<Hdf5Writer>(path, Hdf5Writer::Mode::Edit)) {
  file_->set_base_group(schema::scales::group(scale));
}

ResultFileUpdater::~ResultFileUpdater() = default;

void ResultFileUpdater::write_slippability(const std::vector<std::uint8_t>& classes, double threshold,
                                           const std::string& rule) {
  file_->write_dataset(schema::slippage::kSlippability, classes);
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kThreshold, threshold);
  file_->write_attribute(schema::slippage::kGroup, schema::slippage::kThresholdRule, rule);
}

void ResultFileUpdater::write_discrete_threshold(double threshold) {
  file_->write_attribute(schema::discrete::kGroup, schema::discrete::kSlippageThreshold, threshold);
}

void ResultFileUpdater::write_discrete_maps(const GrownMapTable& maps) { write_map_table(*file_, maps); }

void ResultFileUpdater::write_discrete_pairs(const SymmetricPairTable& pairs) {
  write_pair_table(*file_, pairs);
}

void ResultFileUpdater::write_embedding(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& eigenvalues,
                                        double sigma) {
  write_embedding_group(*file_, coordinates, eigenvalues, sigma);
}

void ResultFileUpdater::remove_discrete() { file_->remove(schema::discrete::kGroup); }
void ResultFileUpdater::remove_embedding() { file_->remove(schema::sfe::kGroup); }

void ResultFileUpdater::close() { file_->close(); }

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace rsym

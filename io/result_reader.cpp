#include "io/result_reader.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "io/hdf5_file.h"
#include "io/result_schema.h"
#include "kernels/errors.h"
#include "kernels/slippage_analysis.h"

namespace rsym {
namespace {

namespace schema = result_schema;

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<int> to_int(const std::vector<std::int32_t>& values) { return std::vector<int>(values.begin(), values.end()); }

// The dataset, or an empty vector when it is absent.
template <class T>
std::vector<T> read_if_present(const Hdf5Reader& file, const char* dataset) {
  return file.has(dataset) ? file.read<T>(dataset) : std::vector<T>{};
}

std::string string_if_present(const Hdf5Reader& file, const char* object, const char* name) {
  return file.has_attribute(object, name) ? file.read_string_attribute(object, name) : std::string();
}

double double_if_present(const Hdf5Reader& file, const char* object, const char* name) {
  return file.has_attribute(object, name) ? file.read_double_attribute(object, name) : 0.0;
}

// Throws "FILE: DATASET has a non-finite value at row R" for a NaN or infinity.
template <class Values>
void require_finite(const std::string& file, const char* dataset, const Values& values, std::size_t columns) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(values.size()); ++i)
    if (!std::isfinite(values.data()[i]))
      throw InvalidInputException(file + ": " + dataset + " has a non-finite value at row " +
                                  std::to_string(i / std::max<std::size_t>(columns, 1)));
}

// Throws "FILE: DATASET has N rows for M samples" unless an optional dataset is absent (empty)
// or has `expected` rows.
void require_rows(const std::string& file, const char* dataset, std::size_t rows, std::size_t expected,
                  const char* of_what) {
  if (rows != 0 && rows != expected)
    throw InvalidInputException(file + ": " + dataset + " has " + std::to_string(rows) + " rows for " +
                                std::to_string(expected) + " " + of_what);
}

void require_columns(const Hdf5Reader& file, const char* dataset, std::size_t columns) {
  const std::vector<std::size_t> shape = file.shape(dataset);
  if (shape.size() != 2 || shape[1] != columns)
    throw InvalidInputException(file.path() + ": " + dataset + " is not an N x " + std::to_string(columns) +
                                " dataset");
}

// A rows x columns float64 dataset (columns 0: any k; a 1-D dataset is rows x 1) as a matrix.
Eigen::MatrixXd read_matrix(const Hdf5Reader& file, const char* dataset, std::size_t rows, std::size_t columns) {
  std::vector<std::size_t> shape = file.shape(dataset);
  if (shape.size() == 1 && columns == 0) shape.push_back(1);  // Hdf5Writer stores k = 1 as 1-D
  if (shape.size() != 2 || shape[0] != rows || (columns > 0 && shape[1] != columns))
    throw InvalidInputException(file.path() + ": " + dataset + " is not " + std::to_string(rows) + " x " +
                                (columns > 0 ? std::to_string(columns) : std::string("k")));
  const std::vector<double> values = file.read<double>(dataset);
  return Eigen::Map<const RowMajorMatrix>(values.data(), static_cast<Eigen::Index>(shape[0]),
                                          static_cast<Eigen::Index>(shape[1]));
}

// One column of a /discrete table: a 1-D dataset of `length` entries (any length when the
// first column of its table is read: length = nullopt), which sets `length`.
template <class T>
std::vector<T> read_column(const Hdf5Reader& file, const char* dataset, std::optional<std::size_t>& length) {
  const std::vector<std::size_t> shape = file.shape(dataset);  // "dataset ... not found" if absent
  if (shape.size() != 1)
    throw InvalidInputException(file.path() + ": " + dataset + " is not a 1-D column");
  if (length && shape[0] != *length)
    throw InvalidInputException(file.path() + ": " + dataset + " has " + std::to_string(shape[0]) +
                                " entries where the other columns of its table have " + std::to_string(*length));
  length = shape[0];
  std::vector<T> values = file.read<T>(dataset);
  if constexpr (std::is_floating_point_v<T>) require_finite(file.path(), dataset, values, 1);
  return values;
}

// Throws "FILE: DATASET entry K is V, outside [lo, hi)" for any value outside the range.
void require_in_range(const std::string& file, const char* dataset, const std::vector<std::int32_t>& values,
                      std::int64_t lo, std::int64_t hi) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (values[k] < lo || values[k] >= hi)
      throw InvalidInputException(file + ": " + dataset + " entry " + std::to_string(k) + " is " +
                                  std::to_string(values[k]) + ", outside [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + ")");
}

}  // namespace

ResultFileReader::ResultFileReader(const std::string& path, int scale)
    : path_(path), file_(std::make_unique<Hdf5Reader>(path)) {
  if (!file_->has_attribute(schema::root::kGroup, schema::root::kFormatVersion))
    throw InvalidInputException(path_ + ": no format_version attribute (not an rsym results file)");
  const std::int64_t version = format_version();
  std::string readable;
  bool known_version = false;
  for (int known : kReadableResultFormatVersions) {
    known_version = known_version || version == known;
    readable += (readable.empty() ? "" : ", ") + std::to_string(known);
  }
  if (!known_version)
    throw InvalidInputException(path_ + ": format_version " + std::to_string(version) +
                                " is not one this rsym reads (" + readable + ")");
  scale_count_ = file_->has_attribute(schema::root::kGroup, schema::root::kScaleCount)
                     ? file_->read_int_attribute(schema::root::kGroup, schema::root::kScaleCount)
                     : 1;
  if (scale_count_ < 1 || scale_count_ > 1000)
    throw InvalidInputException(path_ + ": scale_count " + std::to_string(scale_count_) + " is not in [1, 1000]");
  if (scale < 0 || scale >= scale_count_)
    throw InvalidInputException(path_ + ": has " + std::to_string(scale_count_) + " scale" +
                                (scale_count_ > 1 ? "s (0 to " + std::to_string(scale_count_ - 1) + ")" : " (0)") +
                                ", not scale " + std::to_string(scale));
  if (scale > 0) {
    const std::string group = schema::scales::group(scale);
    if (!file_->has(group)) throw InvalidInputException(path_ + ": no group " + group + " (scale " + std::to_string(scale) + ")");
    file_->set_base_group(group);
  }
  scale_ = scale;
}
ResultFileReader::~ResultFileReader() = default;
ResultFileReader::ResultFileReader(ResultFileReader&&) noexcept = default;
ResultFileReader& ResultFileReader::operator=(ResultFileReader&&) noexcept = default;

std::size_t ResultFileReader::rows_of(const char* dataset) const {
  const std::vector<std::size_t> dims = file_->shape(dataset);
  return dims.empty() ? 0 : dims[0];
}

std::int64_t ResultFileReader::format_version() const {
  return file_->read_int_attribute(schema::root::kGroup, schema::root::kFormatVersion);
}

const ResultHeader& ResultFileReader::header() const {
  if (header_) return *header_;
  const Hdf5Reader& f = *file_;
  const char* root = schema::root::kGroup;
  ResultHeader h;
  h.rsym_version = f.read_string_attribute(root, schema::root::kRsymVersion);
  h.created_utc = f.read_string_attribute(root, schema::root::kCreatedUtc);
  h.input_sha256 = f.read_string_attribute(root, schema::root::kInputSha256);
  h.parameters_json = f.read_string_attribute(root, schema::root::kParameters);
  h.command_line = string_if_present(f, root, schema::root::kCommandLine);
  h.input_path = string_if_present(f, root, schema::root::kInputPath);
  if (f.has_attribute(root, schema::root::kAreaScale)) h.area_scale = f.read_double_attribute(root, schema::root::kAreaScale);
  h.intrinsic_radius = double_if_present(f, root, schema::root::kIntrinsicRadius);
  h.radius = double_if_present(f, root, schema::root::kRadius);
  h.sample_spacing = double_if_present(f, root, schema::root::kSampleSpacing);
  header_ = std::move(h);
  return *header_;
}

ResultSizes ResultFileReader::sizes() const {
  ResultSizes s;
  s.input_vertices = static_cast<long long>(rows_of(schema::mesh::kNearestProcessedVertex));
  s.vertices = static_cast<long long>(rows_of(schema::mesh::kVertices));
  s.faces = static_cast<long long>(rows_of(schema::mesh::kFaces));
  s.samples = static_cast<long long>(rows_of(schema::samples::kVertex));
  s.table_entries = static_cast<long long>(rows_of(schema::geodesics::kNeighbor));
  return s;
}

const ResultMesh& ResultFileReader::mesh() const {
  if (mesh_) return *mesh_;
  const Hdf5Reader& f = *file_;
  require_columns(f, schema::mesh::kVertices, 3);
  require_columns(f, schema::mesh::kFaces, 3);
  const std::vector<double> vertices = f.read<double>(schema::mesh::kVertices);
  require_finite(path_, schema::mesh::kVertices, vertices, 3);
  const std::vector<std::int32_t> faces = f.read<std::int32_t>(schema::mesh::kFaces);
  ResultMesh out;
  out.mesh.vertices = Eigen::Map<const VertexMatrix>(vertices.data(), vertices.size() / 3, 3);
  out.mesh.faces = Eigen::Map<const FaceMatrix>(faces.data(), faces.size() / 3, 3);
  const int num_v = out.mesh.num_vertices();
  if (out.mesh.num_faces() == 0) throw InvalidInputException(path_ + ": " + schema::mesh::kFaces + " is empty");
  for (std::int32_t v : faces)
    if (v < 0 || v >= num_v)
      throw InvalidInputException(path_ + ": " + schema::mesh::kFaces + " has vertex index " + std::to_string(v) +
                                  " out of range [0, " + std::to_string(num_v) + ")");
  out.input_vertex = to_int(read_if_present<std::int32_t>(f, schema::mesh::kInputVertex));
  require_rows(path_, schema::mesh::kInputVertex, out.input_vertex.size(), num_v, "vertices");
  out.nearest_processed_vertex = to_int(f.read<std::int32_t>(schema::mesh::kNearestProcessedVertex));
  const std::vector<int>& nearest = out.nearest_processed_vertex;
  for (std::size_t i = 0; i < nearest.size(); ++i)
    if (nearest[i] < 0 || nearest[i] >= num_v)
      throw InvalidInputException(path_ + ": " + schema::mesh::kNearestProcessedVertex + " entry " +
                                  std::to_string(i) + " is " + std::to_string(nearest[i]) + ", outside [0, " +
                                  std::to_string(num_v) + ")");
  mesh_ = std::move(out);
  return *mesh_;
}

const ResultSamples& ResultFileReader::samples() const {
  if (samples_) return *samples_;
  const Hdf5Reader& f = *file_;
  const std::size_t num_v = rows_of(schema::mesh::kVertices);
  ResultSamples out;
  out.vertex = to_int(f.read<std::int32_t>(schema::samples::kVertex));
  for (int v : out.vertex)
    if (v < 0 || static_cast<std::size_t>(v) >= num_v)
      throw InvalidInputException(path_ + ": " + schema::samples::kVertex + " has vertex index " + std::to_string(v) +
                                  " out of range");
  out.tangent_frame = read_if_present<double>(f, schema::samples::kTangentFrame);
  if (!out.tangent_frame.empty() && out.tangent_frame.size() != 6 * out.vertex.size())
    throw InvalidInputException(path_ + ": " + schema::samples::kTangentFrame + " is not " +
                                std::to_string(out.vertex.size()) + " x 6");
  require_finite(path_, schema::samples::kTangentFrame, out.tangent_frame, 6);
  out.boundary_distance = read_if_present<float>(f, schema::samples::kBoundaryDistance);
  require_rows(path_, schema::samples::kBoundaryDistance, out.boundary_distance.size(), out.vertex.size(), "samples");
  samples_ = std::move(out);
  return *samples_;
}

const ResultGeodesics& ResultFileReader::geodesics() const {
  if (geodesics_) return *geodesics_;
  const Hdf5Reader& f = *file_;
  ResultGeodesics out;
  out.max_distance = f.read_double_attribute(schema::geodesics::kGroup, schema::geodesics::kMaxDistance);
  out.offsets = f.read<std::int64_t>(schema::geodesics::kOffsets);
  out.neighbor = f.read<std::int32_t>(schema::geodesics::kNeighbor);
  out.distance = f.read<float>(schema::geodesics::kDistance);
  out.direction = f.read<float>(schema::geodesics::kDirection);
  const std::size_t nnz = out.neighbor.size();
  if (out.offsets.empty() || out.offsets.front() != 0 || static_cast<std::size_t>(out.offsets.back()) != nnz)
    throw InvalidInputException(path_ + ": " + schema::geodesics::kOffsets + " does not run from 0 to the " +
                                std::to_string(nnz) + " entries of " + schema::geodesics::kNeighbor);
  if (out.distance.size() != nnz || out.direction.size() != 2 * nnz)
    throw InvalidInputException(path_ + ": " + schema::geodesics::kGroup + " datasets differ in length");
  const std::size_t num_samples = rows_of(schema::samples::kVertex);
  if (out.offsets.size() != num_samples + 1)
    throw InvalidInputException(path_ + ": " + schema::geodesics::kOffsets + " has " +
                                std::to_string(out.offsets.size()) + " values for " + std::to_string(num_samples) +
                                " samples (needs samples + 1)");
  if (!std::is_sorted(out.offsets.begin(), out.offsets.end()))
    throw InvalidInputException(path_ + ": " + schema::geodesics::kOffsets + " is not non-decreasing");
  require_finite(path_, schema::geodesics::kDistance, out.distance, 1);
  for (std::int32_t k : out.neighbor)
    if (k < 0 || static_cast<std::size_t>(k) >= num_samples)
      throw InvalidInputException(path_ + ": " + schema::geodesics::kNeighbor + " has sample index " +
                                  std::to_string(k) + " outside [0, " + std::to_string(num_samples) + ")");
  geodesics_ = std::move(out);
  return *geodesics_;
}

const ResultSlippage& ResultFileReader::slippage() const {
  if (slippage_) return *slippage_;
  const Hdf5Reader& f = *file_;
  for (const char* dataset : {schema::slippage::kEigenvalues, schema::slippage::kSlippability})
    if (!f.has(dataset)) throw InvalidInputException(path_ + ": no " + dataset + " (not an rsym detect result?)");
  const std::size_t num_samples = rows_of(schema::samples::kVertex);
  ResultSlippage out;
  out.eigenvalues = read_matrix(f, schema::slippage::kEigenvalues, num_samples, 0);
  out.slippability = f.read<std::uint8_t>(schema::slippage::kSlippability);
  if (out.slippability.size() != num_samples)
    throw InvalidInputException(path_ + ": " + schema::slippage::kSlippability + " has " +
                                std::to_string(out.slippability.size()) + " values for " +
                                std::to_string(num_samples) + " samples");
  for (std::uint8_t t : out.slippability)
    if (t > 3)
      throw InvalidInputException(path_ + ": " + schema::slippage::kSlippability + " has class " + std::to_string(t));
  out.disk_size = to_int(read_if_present<std::int32_t>(f, schema::slippage::kDiskSize));
  out.mean_eigenvalue = read_if_present<double>(f, schema::slippage::kMeanEigenvalue);
  require_rows(path_, schema::slippage::kDiskSize, out.disk_size.size(), num_samples, "samples");
  require_rows(path_, schema::slippage::kMeanEigenvalue, out.mean_eigenvalue.size(), num_samples, "samples");
  // NaN marks a disk too small for the analysis (docs/FORMAT.md); anything else must be finite.
  const int min_disk_size = SlippageOptions{}.min_disk_size;
  for (Eigen::Index s = 0; s < out.eigenvalues.rows(); ++s)
    for (Eigen::Index j = 0; j < out.eigenvalues.cols(); ++j) {
      const double mu = out.eigenvalues(s, j);
      const bool small_disk = !out.disk_size.empty() && out.disk_size[s] < min_disk_size;
      if (!std::isfinite(mu) && !(std::isnan(mu) && small_disk))
        throw InvalidInputException(path_ + ": " + schema::slippage::kEigenvalues + " has a non-finite value at row " +
                                    std::to_string(s) + (std::isnan(mu) ? " (a disk of enough samples)" : ""));
    }
  const char* group = schema::slippage::kGroup;
  if (f.has_attribute(group, schema::slippage::kThreshold))
    out.threshold = f.read_double_attribute(group, schema::slippage::kThreshold);
  out.threshold_rule = string_if_present(f, group, schema::slippage::kThresholdRule);
  out.normalization = string_if_present(f, group, schema::slippage::kNormalization);
  out.radius = double_if_present(f, group, schema::slippage::kRadius);
  if (f.has_attribute(group, schema::slippage::kDiskSizeMin))
    out.disk_size_min = f.read_int_attribute(group, schema::slippage::kDiskSizeMin);
  if (f.has_attribute(group, schema::slippage::kDiskSizeMax))
    out.disk_size_max = f.read_int_attribute(group, schema::slippage::kDiskSizeMax);
  out.disk_size_mean = double_if_present(f, group, schema::slippage::kDiskSizeMean);
  slippage_ = std::move(out);
  return *slippage_;
}

bool ResultFileReader::has_discrete() const { return file_->has(schema::discrete::pairs::kSample); }

const ResultDiscrete& ResultFileReader::discrete() const {
  if (discrete_) return *discrete_;
  const Hdf5Reader& f = *file_;
  namespace d = schema::discrete;
  const std::int64_t num_samples = static_cast<std::int64_t>(rows_of(schema::samples::kVertex));
  ResultDiscrete out;
  std::optional<std::size_t> maps, pairs, candidates;
  if (f.has(d::maps::kGroup)) {
    GrownMapTable& m = out.maps;
    m.source_sample = read_column<std::int32_t>(f, d::maps::kSourceSample, maps);
    m.target_sample = read_column<std::int32_t>(f, d::maps::kTargetSample, maps);
    m.angle = read_column<double>(f, d::maps::kAngle, maps);
    m.orientation = read_column<std::int32_t>(f, d::maps::kOrientation, maps);
    m.region_size = read_column<std::int32_t>(f, d::maps::kRegionSize, maps);
    m.max_stretch = read_column<double>(f, d::maps::kMaxStretch, maps);
    require_in_range(path_, d::maps::kSourceSample, m.source_sample, 0, num_samples);
    require_in_range(path_, d::maps::kTargetSample, m.target_sample, 0, num_samples);
    require_in_range(path_, d::maps::kRegionSize, m.region_size, 0, num_samples + 1);
    for (std::size_t k = 0; k < m.size(); ++k)
      if (m.orientation[k] != 1 && m.orientation[k] != -1)
        throw InvalidInputException(path_ + ": " + d::maps::kOrientation + " entry " + std::to_string(k) +
                                    " is neither +1 nor -1");
  }
  SymmetricPairTable& p = out.pairs;
  p.sample = read_column<std::int32_t>(f, d::pairs::kSample, pairs);
  p.image = read_column<std::int32_t>(f, d::pairs::kImage, pairs);
  p.map = read_column<std::int32_t>(f, d::pairs::kMap, pairs);
  p.stretch = read_column<double>(f, d::pairs::kStretch, pairs);
  require_in_range(path_, d::pairs::kSample, p.sample, 0, num_samples);
  require_in_range(path_, d::pairs::kImage, p.image, 0, num_samples);
  require_in_range(path_, d::pairs::kMap, p.map, 0, static_cast<std::int64_t>(out.maps.size()));
  if (f.has(d::candidates::kGroup)) {
    CandidatePairTable& c = out.candidates;
    c.source_sample = read_column<std::int32_t>(f, d::candidates::kSourceSample, candidates);
    c.target_sample = read_column<std::int32_t>(f, d::candidates::kTargetSample, candidates);
    c.wks_distance = read_column<double>(f, d::candidates::kWksDistance, candidates);
    c.context_distance = read_column<double>(f, d::candidates::kContextDistance, candidates);
    require_in_range(path_, d::candidates::kSourceSample, c.source_sample, 0, num_samples);
    require_in_range(path_, d::candidates::kTargetSample, c.target_sample, 0, num_samples);
  }
  out.candidate_samples = to_int(read_if_present<std::int32_t>(f, d::kCandidateSamples));
  for (int s : out.candidate_samples)
    if (s < 0 || s >= num_samples)
      throw InvalidInputException(path_ + ": " + d::kCandidateSamples + " has sample index " + std::to_string(s) +
                                  " outside [0, " + std::to_string(num_samples) + ")");
  out.epsilon = double_if_present(f, d::kGroup, d::kEpsilon);
  read_symmetry_maps(out);
  discrete_ = std::move(out);
  return *discrete_;
}

void ResultFileReader::read_symmetry_maps(ResultDiscrete& out) const {
  const Hdf5Reader& f = *file_;
  namespace d = schema::discrete;
  out.has_symmetry_maps = f.has(d::kSymmetryMaps);
  if (!out.has_symmetry_maps) return;
  const std::size_t input_vertices = rows_of(schema::mesh::kNearestProcessedVertex);
  const std::size_t num_maps_in_file = out.maps.size();
  const auto fail = [&](const char* dataset, const std::string& problem) {
    throw InvalidInputException(path_ + ": " + dataset + " " + problem);
  };
  const std::vector<std::size_t> shape = f.shape(d::kSymmetryMaps);
  if (shape.size() != 2 || (shape[0] > 0 && shape[1] != input_vertices))
    fail(d::kSymmetryMaps, "is not a G x " + std::to_string(input_vertices) + " dataset (one column per input vertex)");
  const std::size_t num_maps = shape[0];
  const std::vector<std::int32_t> images = num_maps > 0 ? f.read<std::int32_t>(d::kSymmetryMaps) : std::vector<std::int32_t>{};
  const std::vector<std::int32_t> info = read_if_present<std::int32_t>(f, d::kSymmetryMapInfo);
  const std::vector<std::int32_t> members = read_if_present<std::int32_t>(f, d::kSymmetryMapMembers);
  if (info.size() != 4 * num_maps) fail(d::kSymmetryMapInfo, "does not have 4 columns for each of the " + std::to_string(num_maps) + " maps");
  if (members.size() % 3 != 0) fail(d::kSymmetryMapMembers, "does not have 3 columns");
  // Files written before the distortion existed lack it: -1 (unknown) for every map.
  const std::vector<double> distortion = read_if_present<double>(f, d::kSymmetryMapDistortion);
  if (f.has(d::kSymmetryMapDistortion) && distortion.size() != num_maps)
    fail(d::kSymmetryMapDistortion, "does not have one value for each of the " + std::to_string(num_maps) + " maps");
  out.symmetry_maps.resize(num_maps);
  for (std::size_t g = 0; g < num_maps; ++g) {
    SymmetryMapRecord& map = out.symmetry_maps[g];
    map.orientation = info[4 * g];
    map.domain_samples = info[4 * g + 2];
    map.domain_vertices = info[4 * g + 3];
    if (!distortion.empty()) {
      map.distortion = distortion[g];
      if (!(map.distortion >= 0) && map.distortion != -1)
        fail(d::kSymmetryMapDistortion, "row " + std::to_string(g) + " is NaN or negative (only -1, not measured, is)");
    }
    if (map.orientation != 1 && map.orientation != -1) fail(d::kSymmetryMapInfo, "row " + std::to_string(g) + " has an orientation other than +1 or -1");
    map.image.assign(images.begin() + static_cast<std::ptrdiff_t>(g * input_vertices),
                     images.begin() + static_cast<std::ptrdiff_t>((g + 1) * input_vertices));
    for (int v : map.image)
      if (v < -1 || v >= static_cast<int>(input_vertices))
        fail(d::kSymmetryMaps, "row " + std::to_string(g) + " has vertex id " + std::to_string(v) + " outside [-1, " +
                                   std::to_string(input_vertices) + ")");
  }
  for (std::size_t k = 0; k + 2 < members.size(); k += 3) {
    const std::int32_t g = members[k], map = members[k + 1], direction = members[k + 2];
    if (g < 0 || static_cast<std::size_t>(g) >= num_maps || map < 0 || static_cast<std::size_t>(map) >= num_maps_in_file ||
        (direction != 1 && direction != -1))
      fail(d::kSymmetryMapMembers, "row " + std::to_string(k / 3) + " names a map that does not exist");
    out.symmetry_maps[static_cast<std::size_t>(g)].members.push_back({map, direction});
  }
}

std::optional<std::int64_t> ResultFileReader::discrete_count(const std::string& name) const {
  if (!file_->has_attribute(schema::discrete::kGroup, name)) return std::nullopt;
  return file_->read_int_attribute(schema::discrete::kGroup, name);
}

std::optional<double> ResultFileReader::discrete_threshold() const {
  if (!file_->has_attribute(schema::discrete::kGroup, schema::discrete::kSlippageThreshold)) return std::nullopt;
  return file_->read_double_attribute(schema::discrete::kGroup, schema::discrete::kSlippageThreshold);
}

bool ResultFileReader::has_embedding() const { return file_->has(schema::sfe::kEmbedding); }

const ResultEmbedding& ResultFileReader::embedding() const {
  if (embedding_) return *embedding_;
  const Hdf5Reader& f = *file_;
  if (!f.has(schema::sfe::kEmbedding))
    throw InvalidInputException(path_ + ": no " + schema::sfe::kEmbedding +
                                " (the shape has no symmetric pairs, or the file predates the discrete stages)");
  ResultEmbedding out;
  out.coordinates = read_matrix(f, schema::sfe::kEmbedding, rows_of(schema::samples::kVertex), 0);
  const std::vector<double> eigenvalues = read_if_present<double>(f, schema::sfe::kEigenvalues);
  out.eigenvalues = Eigen::Map<const Eigen::VectorXd>(eigenvalues.data(), static_cast<Eigen::Index>(eigenvalues.size()));
  require_finite(path_, schema::sfe::kEmbedding, out.coordinates, static_cast<std::size_t>(out.coordinates.cols()));
  require_finite(path_, schema::sfe::kEigenvalues, out.eigenvalues, 1);
  if (!eigenvalues.empty() && out.eigenvalues.size() != out.coordinates.cols())
    throw InvalidInputException(path_ + ": " + schema::sfe::kEigenvalues + " has " +
                                std::to_string(eigenvalues.size()) + " values for the " +
                                std::to_string(out.coordinates.cols()) + " columns of " + schema::sfe::kEmbedding);
  out.sigma = double_if_present(f, schema::sfe::kGroup, schema::sfe::kSigma);
  embedding_ = std::move(out);
  return *embedding_;
}

void ResultFileReader::validate() const {
  mesh();
  samples();
  slippage();
  if (file_->has(schema::geodesics::kOffsets)) geodesics();
  if (has_discrete()) discrete();
  if (has_embedding()) embedding();
}

std::vector<std::optional<double>> ResultFileReader::stage_seconds(const std::vector<std::string>& stages) const {
  const bool has_timing = file_->has(schema::timing::kGroup);
  std::vector<std::optional<double>> seconds;
  for (const std::string& stage : stages) {
    const std::string name = stage + schema::timing::kSecondsSuffix;
    if (has_timing && file_->has_attribute(schema::timing::kGroup, name))
      seconds.push_back(file_->read_double_attribute(schema::timing::kGroup, name));
    else
      seconds.push_back(std::nullopt);
  }
  return seconds;
}

GeodesicTable read_geodesic_table(const ResultFileReader& file) {
  const ResultGeodesics& g = file.geodesics();
  const std::size_t num_samples = g.offsets.size() - 1;
  std::vector<GeodesicRow> rows(num_samples);
  for (std::size_t i = 0; i < num_samples; ++i) {
    GeodesicRow& row = rows[i];
    const std::size_t begin = static_cast<std::size_t>(g.offsets[i]), end = static_cast<std::size_t>(g.offsets[i + 1]);
    row.neighbor.assign(g.neighbor.begin() + begin, g.neighbor.begin() + end);
    row.distance.assign(g.distance.begin() + begin, g.distance.begin() + end);
    row.angle.reserve(end - begin);
    for (std::size_t e = begin; e < end; ++e) row.angle.push_back(std::atan2(g.direction[2 * e + 1], g.direction[2 * e]));
    for (std::size_t k = 1; k < row.neighbor.size(); ++k)
      if (row.neighbor[k] <= row.neighbor[k - 1])
        throw InvalidInputException(file.path() + ": /geodesics row " + std::to_string(i) +
                                    " does not list its neighbours in increasing order");
  }
  return GeodesicTable::from_rows(std::move(rows), g.max_distance);
}

}  // namespace rsym

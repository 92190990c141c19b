#include "engine/result_stream.h"

#include <cstdio>
#include <string>
#include <utility>

#include "engine/detect_stages.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

std::vector<double> tangent_frames(const HalfedgeMesh& mesh, const std::vector<int>& samples) {
  std::vector<double> frames(6 * samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    Eigen::Vector3d e1, e2;
    mesh.tangent_axes(samples[i], e1, e2);
    for (int c = 0; c < 3; ++c) {
      frames[6 * i + c] = e1[c];
      frames[6 * i + 3 + c] = e2[c];
    }
  }
  return frames;
}

ResultHeader result_header(const ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  ResultHeader header;
  header.rsym_version = RSYM_VERSION;
  header.command_line = shape.job.command_line;
  header.created_utc = utc_timestamp();
  header.input_path = shape.job.input;
  header.input_sha256 = shape.input_sha256;
  header.parameters_json = p.to_json();
  header.area_scale = shape.prepared.area_scale;
  header.intrinsic_radius = p.intrinsic_radius();
  header.radius = p.radius();
  header.sample_spacing = shape.samples.spacing;  // s, or more where max_samples binds
  header.scale_count = static_cast<int>(p.scales().size());
  return header;
}

// Opens the results of the shape's current scale: the file with its header and mesh for scale
// 0, the scale's group for the others; then the samples and the geodesic streams.
// The file is handed to `file` only once its start is written: a failure before that removes
// the temporary as it unwinds.
void open_scale(std::unique_ptr<ResultFileWriter>& file, const ShapeState& shape) {
  const ResultHeader header = result_header(shape);
  std::unique_ptr<ResultFileWriter> opened;
  if (shape.scale == 0) {
    opened = std::make_unique<ResultFileWriter>(shape.job.output_path);
    opened->write_header(header);
    opened->write_mesh(shape.prepared.mesh, shape.prepared.input_vertex, shape.prepared.nearest_processed_vertex);
  } else {
    opened = std::move(file);
    opened->begin_scale(shape.scale, header);
  }
  opened->write_samples(shape.samples.sample_vertex, tangent_frames(*shape.halfedge, shape.samples.sample_vertex));
  opened->begin_geodesics(shape.job.parameters.table_radius());
  file = std::move(opened);
}

void write_slippage(ResultFileWriter& file, const ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  SlippageRecord record;
  record.eigenvalues = &shape.slippage.eigenvalues;
  record.slippability = &shape.slippability;
  record.disk_size = &shape.slippage.disk_size;
  record.mean_eigenvalue = &shape.slippage.mean_eigenvalue;
  record.threshold = shape.slippage_threshold;
  record.threshold_rule = p.slippage_threshold >= 0 ? "user override (--slippage-threshold)"
                                                    : slippage_threshold_rule_description();
  record.radius = p.radius();
  file.write_slippage(record);
}

void write_candidates(ResultFileWriter& file, const ShapeState& shape) {
  DiscreteRecord record;
  record.candidates = &shape.candidates;
  record.epsilon = shape.epsilon;
  record.slippage_threshold = shape.job.parameters.seed_slippage_threshold();
  file.begin_discrete(record);
}

void write_grown_maps(ResultFileWriter& file, ShapeState& shape, const std::vector<GrownMap>& maps) {
  for (const GrownMap& map : maps) file.append_grown_map(map.seed, static_cast<int>(map.region.size()), map.max_stretch, map.pairs);
  shape.maps_found = file.maps_written();
  shape.pairs_found = file.pairs_written();
}

void write_embedding(ResultFileWriter& file, const ShapeState& shape) {
  file.end_discrete();
  file.write_symmetry_maps(shape.symmetry_maps, shape.prepared.nearest_processed_vertex.size());
  file.write_discrete_counts(discrete_counts(shape));
  // No pairs: no embedding (C~ would be the identity), so no /sfe group (docs/FORMAT.md).
  if (shape.embedding.coordinates.cols() > 0)
    file.write_embedding(shape.embedding.coordinates, shape.embedding.eigenvalues,
                         shape.job.parameters.sfe_sigma);
}

// The scale's stage wall times so far (read and prepare are scale 0's); the write stage includes
// this message's work up to now.
void write_timing(ResultFileWriter& file, const ShapeState& shape, double current_write_seconds) {
  std::vector<std::pair<std::string, double>> seconds;
  for (int stage = 0; stage < kNumStages; ++stage)
    seconds.emplace_back(stage_name(stage), shape.stage_seconds[stage] - shape.scale_started_seconds[stage] +
                                                (stage == kStageWrite ? current_write_seconds : 0.0));
  std::vector<std::pair<std::string, std::int64_t>> counts;
  for (int stage = 0; stage < kNumStages; ++stage) {
    const StageProfile& profile = shape.profile[stage];
    if (profile.waves == 0) continue;
    const std::string name = stage_name(stage);
    seconds.emplace_back(name + "_task", profile.task_seconds);
    seconds.emplace_back(name + "_critical", profile.critical_seconds);
    seconds.emplace_back(name + "_serial", profile.serial_seconds);
    seconds.emplace_back(name + "_beside", profile.beside_seconds);
    counts.emplace_back(name + "_waves", profile.waves);
    counts.emplace_back(name + "_tasks", profile.tasks);
  }
  file.write_timing(seconds, counts);
}

}  // namespace

ResultStreams::Written ResultStreams::write(const WriterMessage& message) {
  ShapeState& shape = *message.shape;
  if (closed_.count(&shape)) return Written::kNothingClosed;  // a late block of a closed shape
  OpenFile& slot = open_[&shape];
  const auto start = DetectClock::now();
  const bool finishing = message.kind == WriterMessage::kShapeFinished;
  // Rows are written inside the geodesic stage, which ends once they are in the file; the
  // write stage is the writer's time for everything after the table.
  const bool table_message =
      message.kind == WriterMessage::kGeodesicRows || message.kind == WriterMessage::kGeodesicsComputed;
  if (finishing) shape.current_stage = kStageWrite;
  if (!shape.failed()) {
    try {
      if (slot.open_scale != shape.scale) {
        open_scale(slot.file, shape);
        slot.open_scale = shape.scale;
      }
      ResultFileWriter& file = *slot.file;
      if (message.kind == WriterMessage::kGeodesicRows) slot.rows.ready.insert(message.block);
      if (message.kind == WriterMessage::kGrownMaps) slot.pending_maps[message.block] = message.maps;
      // Blocks go to the file in order, as soon as their predecessors are there. Any later
      // message means every row block is computed, so the rest is written from memory.
      const bool rows_complete = message.kind != WriterMessage::kGeodesicRows;
      while (slot.rows.next < shape.num_blocks && (rows_complete || slot.rows.ready.count(slot.rows.next))) {
        file.append_geodesic_block(shape.table, slot.rows.next);
        slot.rows.ready.erase(slot.rows.next++);
        shape.blocks_written.store(slot.rows.next, std::memory_order_release);
      }
      shape.table_entries = file.geodesic_entries();
      if (!table_message && !slot.discrete_started) {
        file.end_geodesics();
        write_slippage(file, shape);
        write_candidates(file, shape);
        slot.discrete_started = true;
      }
      // Waves reach the file in order (a wave's maps are sent before the next wave grows).
      for (auto next = slot.pending_maps.find(slot.next_wave); next != slot.pending_maps.end();
           next = slot.pending_maps.find(slot.next_wave)) {
        write_grown_maps(file, shape, *next->second);
        slot.pending_maps.erase(next);
        ++slot.next_wave;
      }
      if (finishing) {
        write_embedding(file, shape);
        write_timing(file, shape, seconds_since(start));
        if (shape.last_scale()) file.commit();
      }
    } catch (const OutputException& e) {
      shape.fail(ShapeStatus::kOutputFailed, e.what());
    } catch (const std::exception& e) {
      shape.fail(ShapeStatus::kOutputFailed, shape.job.output_path + ": " + e.what());
    }
  }
  if (table_message)
    shape.profile[kStageGeodesics].beside_seconds += seconds_since(start);
  else
    shape.stage_seconds[kStageWrite] += seconds_since(start);
  if (message.kind == WriterMessage::kGeodesicsComputed) return Written::kTableClosed;
  if (!finishing) return Written::kNothingClosed;
  if (!shape.failed() && !shape.last_scale()) {  // the file stays open for the next scale
    slot.rows = BlockOrder();
    slot.pending_maps.clear();
    slot.next_wave = 0;
    slot.discrete_started = false;
    return Written::kScaleClosed;
  }
  if (slot.file && shape.failed()) slot.file->abandon();
  open_.erase(&shape);
  closed_.insert(&shape);
  return Written::kShapeClosed;
}

}  // namespace rsym

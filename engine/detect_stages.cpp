#include "engine/detect_stages.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <optional>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "engine/kernel_options.h"
#include "io/mesh_reader.h"
#include "io/sha256.h"
#include "kernels/candidate_selection.h"
#include "kernels/landmark_symmetry_map.h"
#include "kernels/nearest_sample.h"
#include "kernels/seed_coverage.h"
#include "kernels/seed_order.h"
#include "kernels/shape_generators.h"
#include "kernels/spectral_symmetry.h"
#include "kernels/symmetry_maps.h"

namespace rsym {
namespace {

constexpr const char* kBuiltinPrefix = "builtin:";

}  // namespace

void fail_from_current_exception(ShapeState& shape, int stage) {
  const std::string where = shape.job.name + ": " + stage_name(stage) + ": ";
  try {
    throw;
  } catch (const InvalidInputException& e) {
    shape.fail(ShapeStatus::kInvalidInput, e.what());
  } catch (const OutputException& e) {
    shape.fail(ShapeStatus::kOutputFailed, e.what());
  } catch (const std::bad_alloc&) {
    shape.fail(ShapeStatus::kSolverFailed, where + "out of memory");
  } catch (const std::exception& e) {
    shape.fail(ShapeStatus::kSolverFailed, where + e.what());
  } catch (...) {
    shape.fail(ShapeStatus::kSolverFailed, where + "unknown error");
  }
}

void warn(ShapeState& shape, const DetectGraphOptions& options, const std::string& message) {
  shape.warnings.push_back(message);
  if (options.print_warnings) {
    if (options.progress) {
      options.progress->message("rsym: warning: " + message);
    } else {
      std::fprintf(stderr, "rsym: warning: %s\n", message.c_str());
    }
  }
}

void read_mesh_stage(ShapeState& shape) {
  const std::string& input = shape.job.input;
  if (input.rfind(kBuiltinPrefix, 0) == 0) {
    const std::string name = input.substr(std::string(kBuiltinPrefix).size());
    try {
      shape.input_mesh = make_builtin_shape(name);
    } catch (const std::invalid_argument& e) {
      throw InvalidInputException(input + ": " + e.what());
    }
    shape.input_format = "builtin";
    // Hash of the generated arrays: identifies the shape as a file hash would.
    std::string bytes(reinterpret_cast<const char*>(shape.input_mesh.vertices.data()),
                      sizeof(double) * shape.input_mesh.vertices.size());
    bytes.append(reinterpret_cast<const char*>(shape.input_mesh.faces.data()),
                 sizeof(int) * shape.input_mesh.faces.size());
    shape.input_sha256 = sha256_hex(bytes.data(), bytes.size());
    return;
  }
  MeshReadResult read = read_mesh(input);
  shape.input_mesh = std::move(read.mesh);
  shape.input_format = read.format;
  shape.polygons_triangulated = read.polygons_triangulated;
  shape.input_sha256 = sha256_file_hex(input);
}

void prepare_mesh_stage(ShapeState& shape, const DetectGraphOptions& options) {
  const DetectParameters& p = shape.job.parameters;
  const MeshPreparationOptions preparation = mesh_preparation_options(p);
  try {
    shape.prepared = prepare_mesh(shape.input_mesh, preparation);
    shape.halfedge = std::make_unique<HalfedgeMesh>(shape.prepared.mesh);
  } catch (const InvalidInputException& e) {
    throw InvalidInputException(shape.job.input + ": " + e.what());
  }
  if (shape.prepared.isolated_vertices_dropped > 0) {
    warn(shape, options, shape.job.input + ": dropped " +
                             std::to_string(shape.prepared.isolated_vertices_dropped) +
                             " isolated vertices");
  }
  if (shape.prepared.non_manifold_vertices_split > 0) {
    warn(shape, options, shape.job.input + ": split " + std::to_string(shape.prepared.non_manifold_vertices_split) +
                             " non-manifold vertices (surfaces touching at a point) into one copy per fan");
  }
  shape.input_mesh = TriangleMesh();  // the prepared mesh and the vertex maps replace it
}

void sample_vertices_stage(ShapeState& shape, const DetectGraphOptions& options) {
  const DetectParameters& p = shape.job.parameters;
  shape.samples = poisson_disk_sample_vertices(*shape.halfedge, poisson_sampling_options(p));
  shape.samples_at_spacing = static_cast<int>(shape.samples.sample_vertex.size());
  if (shape.samples.every_vertex_is_sample) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "the mesh is coarser than the sample spacing s = %.4g (mean edge length %.4g): "
                  "every vertex is a sample",
                  shape.samples.spacing, shape.halfedge->mean_edge_length());
    warn(shape, options, shape.job.input + ": " + message);
  }
}

namespace {

// Under --max-samples: the samples and the table become the kept ones (the file's, and the
// discrete stage's); their slippage rows are already the kept samples' disks. False when every
// sample is kept.
bool keep_capped_samples(ShapeState& shape) {
  if (shape.samples.kept.empty()) return false;
  shape.table = restrict_geodesic_table(shape.table, shape.samples.kept, shape.job.parameters.rows_per_block);
  shape.num_blocks = shape.table.num_blocks();
  shape.samples = kept_samples(shape.samples);
  return true;
}

}  // namespace

// Section 3.3: the threshold in force, the class of every sample, and the epsilon of the
// discrete stage from the samples' actual spacing. Under a sample cap the stretch rule's
// epsilon is that of the density the disks were measured at (every sample at s: the spectra's
// discretization floor follows it), and the discrete stage's that of the kept samples (region
// growth needs 1-2 of their spacings); without one the two are the same epsilon.
void classify_slippage_stage(ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  const double measured_spacing = effective_sample_spacing(shape.table);
  shape.slippage_threshold = p.slippage_threshold_in_force(p.epsilon_factor * measured_spacing);
  shape.sample_spacing = keep_capped_samples(shape) ? effective_sample_spacing(shape.table) : measured_spacing;
  shape.epsilon = p.epsilon_factor * shape.sample_spacing;
  shape.slippability = classify_slippability(shape.slippage.eigenvalues, shape.slippage_threshold);
}

// Section 4.1: the non-slippable samples thinned into sources and targets
// (kernels/candidate_selection.h), then point and direction pruning into seeds.
void find_candidates_stage(ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  // The seeds are non-slippable at the strict seed tolerance, not at the classes' (stretch rule)
  // tolerance, at which smooth shapes can have no 0-slippable sample at all.
  const std::vector<std::uint8_t> seed_classes =
      classify_slippability(shape.slippage.eigenvalues, p.seed_slippage_threshold());
  shape.progress.non_slippable = std::count(seed_classes.begin(), seed_classes.end(), 0);
  const CandidateSelection selection = select_candidates(shape.table, seed_classes, shape.slippage.eigenvalues,
                                                         candidate_selection_options(p));
  shape.non_slippable_samples = static_cast<int>(selection.non_slippable.size());
  shape.candidates = find_discrete_candidates(*shape.halfedge, shape.samples.sample_vertex, shape.table,
                                              selection.candidates, discrete_candidates_options(p),
                                              selection.targets, &shape.progress.candidates);
  const double spacing = shape.sample_spacing;
  const RegionGrowingOptions growing = region_growing_options(p, spacing, shape.epsilon);
  const GeodesicTable* table = &shape.table;
  shape.growers = std::make_unique<tbb::enumerable_thread_specific<RegionGrowingSolver>>(
      [table, growing] { return RegionGrowingSolver(*table, growing); });
  shape.coverage = std::make_unique<SeedCoverage>(shape.table, seed_coverage_options(p, spacing));
  // Best seeds first, sources taking turns (kernels/seed_order.h). The map a good seed grows
  // explains the worse seeds of the same symmetry, which are never grown.
  shape.seed_order = order_seeds(shape.candidates.seeds, selection.source_rank, p.seeds_per_source_turn);
  shape.next_seed = 0;
}

// After a wave: its grown maps in seed order, each kept unless a map kept before it (in this
// or an earlier wave) explains its seed. Returns the kept maps for the writer.
std::shared_ptr<const std::vector<GrownMap>> keep_new_maps(ShapeState& shape) {
  auto kept = std::make_shared<std::vector<GrownMap>>();
  for (ShapeState::WaveSlot& slot : shape.wave) {
    const long long size = static_cast<long long>(slot.grown.region.size());
    shape.samples_grown += size;
    if (slot.pairs.empty()) {
      shape.samples_grown_failed += size;
      continue;
    }
    if (shape.coverage->covers(slot.grown.seed)) {
      shape.samples_grown_failed += size;
      ++shape.maps_redundant;
      continue;
    }
    shape.coverage->add(slot.grown);
    for (const SymmetricSamplePair& pair : slot.pairs) shape.symmetric_pairs.push_back({pair.sample, pair.image});
    kept->push_back({slot.grown.seed, slot.grown.max_stretch, std::move(slot.pairs), std::move(slot.grown.region),
                     std::move(slot.grown.image)});
  }
  shape.wave.clear();
  shape.kept_maps.push_back(kept);
  return kept;
}

// The next wave: up to seeds_per_wave seeds, in seed order, that no kept map explains.
void choose_next_wave(ShapeState& shape) {
  const std::vector<RegionGrowingSeed>& seeds = shape.candidates.seeds;
  const std::size_t wave_size = static_cast<std::size_t>(std::max(1, shape.job.parameters.seeds_per_wave));
  while (shape.next_seed < shape.seed_order.size() && shape.wave.size() < wave_size) {
    const RegionGrowingSeed& seed = seeds[shape.seed_order[shape.next_seed++]];
    if (shape.coverage->covers(seed)) {
      ++shape.seeds_explained;
      continue;
    }
    const DetectParameters& p = shape.job.parameters;
    if ((p.max_seeds_grown > 0 && shape.seeds_grown >= p.max_seeds_grown) ||
        (p.max_grown_samples > 0 && shape.samples_grown >= p.max_grown_samples)) {
      shape.seeds_over_cap = static_cast<long long>(shape.seed_order.size() - shape.next_seed + 1);
      shape.next_seed = shape.seed_order.size();
      break;
    }
    ShapeState::WaveSlot slot;
    slot.grown.seed = seed;
    shape.wave.push_back(std::move(slot));
    ++shape.seeds_grown;
  }
}

namespace {

// The consensus map of the kept maps' correspondences (kernels/landmark_symmetry_map.h), as a
// symmetry map whose members are the kept maps that proposed its consensus landmarks (view
// ids: the kept maps follow the `first_kept_view` regrown ones). Two sets of correspondences:
// the kept maps' seeds, largest region first, and entries (x, f(x)) spread evenly over every
// kept map of each orientation. Nothing when the map's domain is below symmetry_map_min_domain.
std::optional<SymmetryMap> consensus_symmetry_map(const ShapeState& shape, const std::vector<const GrownMap*>& kept,
                                                  int first_kept_view) {
  const DetectParameters& p = shape.job.parameters;
  if (p.symmetry_map_landmarks <= 0 || kept.empty()) return std::nullopt;
  const LandmarkSymmetryMapOptions options = landmark_symmetry_map_options(p);
  std::vector<int> by_size(kept.size());
  std::iota(by_size.begin(), by_size.end(), 0);
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](int a, int b) { return kept[static_cast<std::size_t>(a)]->region.size() > kept[static_cast<std::size_t>(b)]->region.size(); });
  std::vector<SampleCorrespondence> seeds, entries;
  for (const int m : by_size) {
    const RegionGrowingSeed& seed = kept[static_cast<std::size_t>(m)]->seed;
    seeds.push_back({seed.source, seed.target, seed.orientation, m});
  }
  const auto orientation_of = [](const GrownMap* map) { return map->seed.orientation >= 0 ? 1 : -1; };
  for (const int orientation : {-1, 1}) {
    std::size_t total = 0;
    for (const GrownMap* map : kept)
      if (orientation_of(map) == orientation) total += map->region.size();
    const std::size_t stride = std::max<std::size_t>(1, total / static_cast<std::size_t>(options.max_candidates));
    std::size_t index = 0;
    for (std::size_t m = 0; m < kept.size(); ++m) {
      if (orientation_of(kept[m]) != orientation) continue;
      for (std::size_t i = 0; i < kept[m]->region.size(); ++i, ++index)
        if (index % stride == 0) entries.push_back({kept[m]->region[i], kept[m]->image[i], orientation, static_cast<int>(m)});
    }
  }
  const std::optional<LandmarkSymmetryMap> consensus =
      landmark_symmetry_map(*shape.halfedge, shape.samples.sample_vertex, {seeds, entries}, options);
  if (!consensus || consensus->domain_size < p.symmetry_map_min_domain * static_cast<double>(consensus->image.size()))
    return std::nullopt;
  SymmetryMap map;
  map.orientation = consensus->orientation;
  map.image = consensus->image;
  map.domain_size = consensus->domain_size;
  for (const int m : consensus->members) map.members.push_back({first_kept_view + m, 1});
  return map;
}

}  // namespace

namespace {

// The assembled and consensus maps of the kept maps (the stage's comment), bounded and least
// distorted first; view_map: the partial map (row of /discrete/maps) of each view a member
// names. Empty when interrupted.
std::vector<SymmetryMap> assembled_symmetry_maps(ShapeState& shape, const std::vector<const GrownMap*>& kept,
                                                 std::vector<int>& view_map, const std::atomic<bool>* interrupted) {
  const DetectParameters& p = shape.job.parameters;
  const SymmetryMapOptions map_options = symmetry_map_options(p);

  std::vector<PartialMapView> kept_views;
  for (const GrownMap* map : kept) kept_views.push_back({map->seed.orientation, &map->region, &map->image});
  SymmetryMapOptions every_merge = map_options;
  every_merge.min_domain_fraction = 0;
  std::vector<SymmetryMap> merged = assemble_symmetry_maps(shape.table, kept_views, every_merge);
  std::stable_sort(merged.begin(), merged.end(),
                   [](const SymmetryMap& a, const SymmetryMap& b) { return a.members.size() > b.members.size(); });
  std::vector<int> candidates;  // kept map indices, in regrowth order
  std::vector<char> listed(kept.size(), 0);
  for (const SymmetryMap& group : merged)
    for (const SymmetryMapMember& member : group.members)
      if (!listed[static_cast<std::size_t>(member.map)]) {
        listed[static_cast<std::size_t>(member.map)] = 1;
        candidates.push_back(member.map);
      }

  RegionGrowingOptions full_extent = region_growing_options(p, shape.sample_spacing, shape.epsilon);
  full_extent.max_region = 0;
  full_extent.max_growth_distance = 0;
  const GeodesicTable* table = &shape.table;
  tbb::enumerable_thread_specific<RegionGrowingSolver> solvers([table, full_extent] { return RegionGrowingSolver(*table, full_extent); });
  std::vector<std::pair<int, std::vector<int>>> regrown_images;  // orientation, S images
  const auto explained = [&](const GrownMap& map) {
    const PartialMapView view{map.seed.orientation, &map.region, &map.image};
    for (const auto& [orientation, image] : regrown_images)
      if (orientation == (map.seed.orientation >= 0 ? 1 : -1) && partial_map_agrees(shape.table, view, image, map_options)) return true;
    return false;
  };
  constexpr std::size_t kRegrowthWave = 4;
  const std::size_t max_extensions = static_cast<std::size_t>(std::max(0, p.symmetry_map_extensions));
  shape.progress.regrowth_limit = static_cast<long long>(std::min(max_extensions, candidates.size()));
  std::vector<GrownRegion> extended;
  std::vector<int> extended_map;  // the kept map each regrowth extends
  std::size_t next = 0;
  while (extended.size() < max_extensions && next < candidates.size()) {
    if (interrupted && interrupted->load()) return {};
    std::vector<int> wave;
    while (wave.size() < kRegrowthWave && extended.size() + wave.size() < max_extensions && next < candidates.size()) {
      const int m = candidates[next++];
      if (!explained(*kept[static_cast<std::size_t>(m)])) wave.push_back(m);
    }
    std::vector<GrownRegion> grown(wave.size());
    std::vector<double> seconds(wave.size(), 0.0);
    tbb::parallel_for(std::size_t(0), wave.size(), [&](std::size_t k) {
      const auto started = DetectClock::now();
      grown[k] = solvers.local().grow(kept[static_cast<std::size_t>(wave[k])]->seed);
      ++shape.progress.regrowths_done;
      shape.progress.regrown_samples += static_cast<long long>(grown[k].region.size());
      seconds[k] = seconds_since(started);
    });
    shape.profile[kStageSymmetryMaps].add_wave(seconds);
    for (std::size_t k = 0; k < wave.size(); ++k) {
      std::vector<int> image(static_cast<std::size_t>(shape.table.num_rows()), -1);
      for (std::size_t i = 0; i < grown[k].region.size(); ++i)
        image[static_cast<std::size_t>(grown[k].region[i])] = grown[k].image[i];
      regrown_images.emplace_back(grown[k].seed.orientation >= 0 ? 1 : -1, std::move(image));
      extended.push_back(std::move(grown[k]));
      extended_map.push_back(wave[k]);
    }
  }
  shape.symmetry_maps_regrown = static_cast<long long>(extended.size());
  shape.progress.assembling = true;

  // The regrown maps first, then every kept map; view_map: the map id (row of /discrete/maps).
  std::vector<PartialMapView> views;
  view_map = extended_map;
  for (const GrownRegion& grown : extended) views.push_back({grown.seed.orientation, &grown.region, &grown.image});
  views.insert(views.end(), kept_views.begin(), kept_views.end());
  for (std::size_t i = 0; i < kept.size(); ++i) view_map.push_back(static_cast<int>(i));
  std::vector<SymmetryMap> maps = assemble_symmetry_maps(shape.table, views, map_options);
  if (std::optional<SymmetryMap> consensus = consensus_symmetry_map(shape, kept, static_cast<int>(extended.size())))
    maps.push_back(std::move(*consensus));
  measure_symmetry_map_distortion(*shape.halfedge, shape.samples.sample_vertex, maps, map_options);
  if (p.symmetry_map_compositions > 0 && !maps.empty()) {
    // The kept maps' compositions, measured and bounded as they are, then all least distorted first.
    std::vector<SymmetryMap> composed = compose_symmetry_maps(shape.table, maps, map_options, p.symmetry_map_compositions);
    measure_symmetry_map_distortion(*shape.halfedge, shape.samples.sample_vertex, composed, map_options);
    maps.insert(maps.end(), std::make_move_iterator(composed.begin()), std::make_move_iterator(composed.end()));
    std::stable_sort(maps.begin(), maps.end(),
                     [](const SymmetryMap& a, const SymmetryMap& b) { return a.distortion < b.distortion; });
  }
  return maps;
}

// The involutions of the whole surface's spectrum (kernels/spectral_symmetry.h), up to
// spectral_maps of them, least distorted on the refinement samples first, as symmetry maps
// without members, each with its whole-surface distortion (not yet bounded). The first is
// measured on its own, as the one candidate for map 0, so the others do not reorder it.
// They are hypotheses beside the assembled maps, so a mesh whose whole-surface Laplacian cannot
// be built or solved (a degenerate face the disks never reached) keeps its results without them.
std::vector<SymmetryMap> spectral_symmetry_maps_of(const ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  std::vector<SpectralSymmetryMap> spectral;
  try {
    spectral = spectral_symmetry_maps(*shape.halfedge, shape.samples.sample_vertex, spectral_symmetry_options(p));
  } catch (const SolverException&) {
    return {};
  } catch (const InvalidInputException&) {
    return {};
  }
  std::vector<SymmetryMap> first, others;
  for (SpectralSymmetryMap& candidate : spectral) {
    SymmetryMap map;
    map.orientation = candidate.orientation;
    map.image = std::move(candidate.image);
    map.domain_size = static_cast<int>(map.image.size());
    (first.empty() ? first : others).push_back(std::move(map));
  }
  SymmetryMapOptions options = symmetry_map_options(p);
  options.max_distortion = 0;  // measured here, bounded by the caller
  measure_symmetry_map_distortion(*shape.halfedge, shape.samples.sample_vertex, first, options);
  measure_symmetry_map_distortion(*shape.halfedge, shape.samples.sample_vertex, others, options);
  first.insert(first.end(), std::make_move_iterator(others.begin()), std::make_move_iterator(others.end()));
  return first;
}

}  // namespace

// The global symmetry maps of the kept partial maps (kernels/symmetry_maps.h), taken to the
// input mesh's vertices: input vertex u -> its processed vertex -> the sample nearest it along
// edges -> that sample's image sample -> the input vertex nearest the image sample's vertex.
// Up to symmetry_map_extensions kept maps are first regrown from their seeds to their full
// extent (Section 4.1: V "is grown to the largest possible size"), without the search's cost
// bounds (growth_radius_factor, max_region), and enter the assembly first, under the id of the
// map they extend. Which ones: the kept maps are first merged among themselves, and the
// members of the merged maps that most kept maps support come first (a true symmetry is found
// from many seeds, a drift on a smooth part from one), largest member first; a candidate that
// agrees with a map regrown before (the join test of assembly, partial_map_agrees) is skipped,
// since its regrowth would repeat that map. Regrowth runs in waves of a fixed size, so the
// choice does not depend on the thread count. The consensus map (above) joins the assembled
// maps before all are measured, filtered and ordered by their whole-surface distortion. The
// regrown maps only shape the symmetry maps: the pairs of /discrete/pairs stay those of the
// search. Unless the least distorted map is near an isometry already (spectral_map_above), the
// spectral involution of the whole surface is tried and, when kept, becomes map 0, the dense
// map, ahead of the assembled ones: chained partial maps can drift on part of a posed shape
// (a limb sent to the wrong limb) while their median distortion stays that of a right map,
// and the spectrum sees the shape at once (docs/DISCRETE.md has the whole-set comparison).
// With spectral_maps N > 1 the spectral search runs on every shape and returns up to N
// distinct involutions; those not tried as map 0 join the maps under the assembled maps'
// distortion bound unless a listed map of the same orientation agrees with them.
void assemble_symmetry_maps_stage(ShapeState& shape, const std::atomic<bool>* interrupted) {
  const DetectParameters& p = shape.job.parameters;
  std::vector<const GrownMap*> kept;
  for (const auto& wave : shape.kept_maps)
    for (const GrownMap& map : *wave) kept.push_back(&map);
  shape.symmetry_maps.clear();
  std::vector<int> view_map;
  std::vector<SymmetryMap> maps;
  if (!kept.empty()) maps = assembled_symmetry_maps(shape, kept, view_map, interrupted);
  if (interrupted && interrupted->load()) return;
  const bool near_isometry = !maps.empty() && maps[0].distortion <= p.spectral_map_above * p.radius();
  if (p.spectral_map_max_distortion > 0 && (!near_isometry || p.spectral_maps > 1)) {
    std::vector<SymmetryMap> spectral = spectral_symmetry_maps_of(shape);
    std::size_t next = 0;
    if (!near_isometry && !spectral.empty()) {  // the first is tried as map 0, under its own bound
      if (spectral[0].distortion <= p.spectral_map_max_distortion * p.radius())
        maps.insert(maps.begin(), std::move(spectral[0]));
      next = 1;
    }
    // The further involutions (a shape with several symmetries) join under the assembled maps'
    // bound unless a listed map is the same symmetry, after map 0, least distorted first; a
    // shape with no other map takes the least distorted of them as map 0.
    const SymmetryMapOptions options = symmetry_map_options(p);
    const std::size_t listed = maps.size();
    for (; p.spectral_maps > 1 && next < spectral.size(); ++next) {
      SymmetryMap& candidate = spectral[next];
      if (p.symmetry_map_max_distortion > 0 && !(candidate.distortion <= p.symmetry_map_max_distortion * p.radius()))
        continue;
      if (!symmetry_map_listed(shape.table, candidate, maps, options)) maps.push_back(std::move(candidate));
    }
    if (maps.size() > listed)
      std::stable_sort(maps.begin() + (listed > 0 ? 1 : 0), maps.end(),
                       [](const SymmetryMap& a, const SymmetryMap& b) { return a.distortion < b.distortion; });
  }
  if (maps.empty()) return;
  const std::vector<int> nearest_sample = nearest_sample_of_vertex(*shape.halfedge, shape.samples.sample_vertex);
  const std::vector<int>& processed_of_input = shape.prepared.nearest_processed_vertex;
  const std::vector<int>& input_of_processed = shape.prepared.input_vertex;
  for (const SymmetryMap& map : maps) {
    SymmetryMapRecord record;
    record.orientation = map.orientation;
    record.domain_samples = map.domain_size;
    record.distortion = map.distortion;
    record.image.assign(processed_of_input.size(), -1);
    for (std::size_t u = 0; u < processed_of_input.size(); ++u) {
      const int processed = processed_of_input[u];
      const int sample = processed >= 0 ? nearest_sample[static_cast<std::size_t>(processed)] : -1;
      const int image = sample >= 0 ? map.image[static_cast<std::size_t>(sample)] : -1;
      if (image < 0) continue;
      record.image[u] = input_of_processed[static_cast<std::size_t>(shape.samples.sample_vertex[static_cast<std::size_t>(image)])];
      ++record.domain_vertices;
    }
    for (const SymmetryMapMember& member : map.members)
      record.members.push_back({view_map[static_cast<std::size_t>(member.map)], member.direction});
    shape.symmetry_maps.push_back(std::move(record));
  }
}

// Section 4.2: approximate equivalence classes from every detected pair.
void embed_symmetries_stage(ShapeState& shape) {
  const DetectParameters& p = shape.job.parameters;
  // Growth is over, and once the writer has every row block in the file nothing reads the
  // table's angles, directions or distance orders again: the embedding, the stage with the
  // largest working set of a shape, runs with the neighbours and distances alone.
  if (shape.blocks_written.load(std::memory_order_acquire) == shape.num_blocks) {
    shape.table.keep_only_distances();
    // The table's blocks are many medium-sized allocations that glibc serves from its heaps and
    // keeps after they are freed; give the pages back so the embedding's own arrays do not
    // stack on top of them.
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
  }
  // Pairs found by several maps repeat; the kernel deduplicates them (its image lists).
  const std::vector<SymmetricPair> pairs = std::move(shape.symmetric_pairs);
  const SymmetryFactoredEmbeddingOptions embedding = symmetry_factored_embedding_options(p, shape.table.num_rows());
  // Without pairs C~ is the identity: every sample is its own class and any basis is an
  // embedding, so the embedding stays S x 0 rather than an arbitrary basis, and no /sfe
  // group is written (docs/FORMAT.md).
  if (pairs.empty()) {
    shape.embedding.coordinates.resize(shape.table.num_rows(), 0);
    shape.embedding.eigenvalues.resize(0);
    return;
  }
  if (embedding.num_eigenpairs > 0) shape.embedding = compute_symmetry_factored_embedding(shape.table, pairs, embedding);
}

}  // namespace rsym

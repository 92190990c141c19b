#include "engine/eval_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/batch_results.h"
#include "engine/cli_help.h"
#include "engine/command_errors.h"
#include "engine/dataset_manifest.h"
#include "engine/detect_parameters.h"
#include "engine/eval_report.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "engine/vertex_fields.h"
#include "io/result_reader.h"
#include "io/symmetry_truth.h"
#include "kernels/errors.h"
#include "kernels/halfedge_mesh.h"

namespace rsym {
namespace {

namespace fs = std::filesystem;

// What evaluate_symmetry needs from a results file (docs/FORMAT.md).
struct LoadedResults {
  TriangleMesh mesh;
  std::vector<int> nearest_processed_vertex;  // input vertex -> processed vertex
  std::vector<int> sample_vertex;
  std::vector<int> vertex_sample;  // processed vertex -> nearest sample along edges, -1 if none
  std::vector<std::uint8_t> slippability;
  bool has_discrete = false;
  long discrete_pairs = 0;
  // G x V_input: the image input vertex of each input vertex under symmetry map g, -1 outside
  // its domain; row 0 is the dense map. Empty without maps.
  std::vector<std::vector<int>> map_images;
  double radius = 0;             // r (mesh units)
  std::vector<std::optional<double>> stage_seconds;
};

LoadedResults load_results(const ResultFileReader& file) {
  LoadedResults loaded;
  ResultsMesh results = read_results_mesh(file);
  loaded.mesh = std::move(results.mesh);
  loaded.sample_vertex = std::move(results.sample_vertex);
  loaded.vertex_sample = std::move(results.vertex_sample);
  loaded.nearest_processed_vertex = file.mesh().nearest_processed_vertex;
  loaded.slippability = file.slippage().slippability;

  loaded.has_discrete = file.has_discrete();
  if (loaded.has_discrete) {
    const ResultDiscrete& discrete = file.discrete();
    const SymmetricPairTable& pairs = discrete.pairs;
    loaded.discrete_pairs = static_cast<long>(pairs.size());
    for (const SymmetryMapRecord& map : discrete.symmetry_maps) loaded.map_images.push_back(map.image);
  }
  loaded.radius = file.header().radius;
  loaded.stage_seconds = file.stage_seconds(timing_stage_names());
  return loaded;
}

// The images x chooses from where it has several true images, as distinct places: its source
// sample's images and its images under the symmetry maps (processed vertices), grouped so that
// images within 2 r of a place's first image are that place (the rule that makes two true images
// one). Per evaluated pair whose x has several true images: the number of places and the share
// of them holding an image within `within` (mesh units) of one of x's true images (input
// vertices in truth_images[x]); 0 and NaN for the other pairs and where x has no image.
struct SeveralImagePlaces {
  std::vector<int> places;
  std::vector<double> precision;
};
SeveralImagePlaces several_image_places(const HalfedgeMesh& mesh, const LoadedResults& loaded,
                                        const std::vector<std::array<int, 2>>& input_pairs,
                                        const std::unordered_map<int, std::vector<int>>& truth_images,
                                        const std::vector<int>& source_sample,
                                        const std::vector<std::vector<int>>& sample_images,
                                        const std::vector<char>& several, double within) {
  SeveralImagePlaces out;
  out.places.assign(input_pairs.size(), 0);
  out.precision.assign(input_pairs.size(), std::numeric_limits<double>::quiet_NaN());
  std::map<int, std::vector<int>> images_of;  // x -> its distinct image vertices, increasing
  for (std::size_t i = 0; i < input_pairs.size(); ++i) {
    const int x = input_pairs[i][0];
    if (!several[i] || images_of.count(x)) continue;
    std::vector<int>& images = images_of[x];
    if (source_sample[i] >= 0)
      for (const int y : sample_images[static_cast<std::size_t>(source_sample[i])])
        images.push_back(loaded.sample_vertex[static_cast<std::size_t>(y)]);
    for (const std::vector<int>& map : loaded.map_images)
      if (map[static_cast<std::size_t>(x)] >= 0) images.push_back(loaded.nearest_processed_vertex[map[static_cast<std::size_t>(x)]]);
    std::sort(images.begin(), images.end());
    images.erase(std::unique(images.begin(), images.end()), images.end());
  }
  // Every (image, image) and (true image, image) distance needed, each solve capped.
  std::vector<std::array<int, 2>> apart, right;
  for (const auto& [x, images] : images_of) {
    for (std::size_t a = 0; a < images.size(); ++a)
      for (std::size_t b = a + 1; b < images.size(); ++b) apart.push_back({images[a], images[b]});
    for (const int t : truth_images.at(x))
      for (const int y : images) right.push_back({loaded.nearest_processed_vertex[t], y});
  }
  const double same = 2 * loaded.radius;
  const std::vector<double> apart_distance = capped_pair_distances(mesh, apart, same);
  const std::vector<double> right_distance = capped_pair_distances(mesh, right, within);
  std::map<int, std::pair<int, double>> figures;  // x -> (places, precision)
  std::size_t ka = 0, kr = 0;
  for (const auto& [x, images] : images_of) {
    const std::size_t n = images.size();
    std::vector<char> is_right(n, 0);
    for (std::size_t t = 0; t < truth_images.at(x).size(); ++t)
      for (std::size_t j = 0; j < n; ++j, ++kr)
        if (right_distance[kr] <= within) is_right[j] = 1;
    // near[a][b] for a < b, in the order `apart` listed them.
    std::vector<char> near(n * n, 0);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b, ++ka) near[a * n + b] = near[b * n + a] = apart_distance[ka] <= same;
    std::vector<std::size_t> first;  // each place's first image
    std::vector<char> place_right;
    for (std::size_t j = 0; j < n; ++j) {
      std::size_t q = 0;
      while (q < first.size() && !near[first[q] * n + j]) ++q;
      if (q == first.size()) first.push_back(j), place_right.push_back(0);
      if (is_right[j]) place_right[q] = 1;
    }
    if (n > 0)
      figures[x] = {static_cast<int>(first.size()),
                    static_cast<double>(std::count(place_right.begin(), place_right.end(), 1)) / first.size()};
  }
  for (std::size_t i = 0; i < input_pairs.size(); ++i) {
    if (!several[i] || !figures.count(input_pairs[i][0])) continue;
    out.places[i] = figures.at(input_pairs[i][0]).first;
    out.precision[i] = figures.at(input_pairs[i][0]).second;
  }
  return out;
}

// The status of each shape in RESULTS/summary.ndjson, to say why a results file is missing.
std::map<std::string, std::string> batch_statuses(const std::string& results_dir) {
  std::map<std::string, std::string> statuses;
  const std::string path = (fs::path(results_dir) / summary_file_name(0, 0)).string();
  for (const SummaryLine& line : latest_record_per_shape(read_summary_file(path)))
    statuses[line.key.key()] = line.key.status;
  return statuses;
}

ShapeEvaluation evaluate_shape(const ManifestEntry& entry, const std::string& results_path, int scale,
                               const std::string& data_root, const EvalCommand& eval,
                               const SymmetryEvaluationOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  ShapeEvaluation shape;
  shape.set = entry.set;
  shape.shape = entry.shape;
  const ResultFileReader file(results_path, scale);
  const LoadedResults loaded = load_results(file);
  std::vector<std::string> truth_files;
  for (const std::string& truth_file : entry.truth_files) truth_files.push_back(resolve_data_path(data_root, truth_file));
  const SymmetryTruth truth = read_symmetry_truth(entry.truth_format, truth_files,
                                                  static_cast<long>(loaded.nearest_processed_vertex.size()));
  // Pair k of the sampled ones is truth pair floor(k n / max_pairs): deterministic, spread
  // over the whole file.
  const std::size_t n = truth.pairs.size();
  const long max_pairs = eval.max_pairs;
  const std::size_t sampled = max_pairs > 0 ? std::min<std::size_t>(n, static_cast<std::size_t>(max_pairs)) : n;
  std::vector<std::array<int, 2>> input_pairs, pairs;
  input_pairs.reserve(sampled);
  for (std::size_t k = 0; k < sampled; ++k) input_pairs.push_back(truth.pairs[sampled == n ? k : k * n / sampled]);
  for (const std::array<int, 2>& pair : input_pairs)
    pairs.push_back({loaded.nearest_processed_vertex[pair[0]], loaded.nearest_processed_vertex[pair[1]]});

  const HalfedgeMesh mesh(loaded.mesh);

  // x has several true images when the truth pairs it with vertices farther apart than 2 r (a
  // rotational orbit such as the octopus' tentacle tips): one answer per point can hold only one
  // of them. Images within 2 r of each other are one image listed twice (TOSCA's truth maps
  // several of its lines to one vertex of the remeshed shape).
  std::unordered_map<int, std::vector<int>> truth_images;
  for (const std::array<int, 2>& pair : truth.pairs) {
    std::vector<int>& images = truth_images[pair[0]];
    if (std::find(images.begin(), images.end(), pair[1]) == images.end()) images.push_back(pair[1]);
  }
  std::unordered_set<int> has_several_images;
  {
    std::vector<int> sources;
    std::vector<std::array<int, 2>> image_pairs;
    for (const auto& [x, images] : truth_images)
      for (std::size_t j = 1; j < images.size(); ++j) {
        sources.push_back(x);
        image_pairs.push_back({loaded.nearest_processed_vertex[images.front()], loaded.nearest_processed_vertex[images[j]]});
      }
    const double apart = 2 * loaded.radius;
    const std::vector<double> distance = capped_pair_distances(mesh, image_pairs, apart);
    for (std::size_t i = 0; i < sources.size(); ++i)
      if (distance[i] > apart) has_several_images.insert(sources[i]);
  }
  // Pairs within factor * r of each other on the processed mesh are left out (EvalCommand).
  if (eval.min_pair_distance_factor > 0) {
    const double near = eval.min_pair_distance_factor * loaded.radius;
    const std::vector<double> distance = capped_pair_distances(mesh, pairs, near);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (distance[i] <= near) continue;
      input_pairs[kept] = input_pairs[i];
      pairs[kept++] = pairs[i];
    }
    shape.near_pairs = static_cast<long>(pairs.size() - kept);
    input_pairs.resize(kept);
    pairs.resize(kept);
  }

  // The images of each evaluated pair's source sample: under every mapped disk containing it.
  std::vector<std::vector<int>> sample_images(loaded.sample_vertex.size());
  if (loaded.discrete_pairs > 0) {
    std::vector<int> sources;
    for (const std::array<int, 2>& pair : pairs)
      if (loaded.vertex_sample[static_cast<std::size_t>(pair[0])] >= 0)
        sources.push_back(loaded.vertex_sample[static_cast<std::size_t>(pair[0])]);
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    std::vector<std::vector<int>> images = sample_disk_images(file, sources);
    for (std::size_t q = 0; q < sources.size(); ++q) sample_images[static_cast<std::size_t>(sources[q])] = std::move(images[q]);
  }
  const SymmetryEvaluationResult result =
      evaluate_symmetry(mesh, pairs, loaded.sample_vertex, loaded.slippability, sample_images, options);
  // The dense map's prediction for x: its image under symmetry map 0, on the processed mesh.
  std::vector<int> prediction(pairs.size(), -1);
  shape.has_dense_image.assign(pairs.size(), 0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const int image = loaded.map_images.empty() ? -1 : loaded.map_images.front()[input_pairs[i][0]];
    if (image < 0) continue;
    prediction[i] = loaded.nearest_processed_vertex[image];
    shape.has_dense_image[i] = 1;
  }
  const PredictionEvaluationResult dense = evaluate_predictions(mesh, pairs, prediction, options);
  // Best of the G symmetry maps: the nearest of x's images under all of them (for shapes whose
  // truth holds several symmetries, such as the rotations of the octopus, one map holds one).
  // Map 0's errors are the dense ones.
  shape.maps_error = dense.error;
  shape.map_image_count.assign(shape.has_dense_image.begin(), shape.has_dense_image.end());
  for (std::size_t g = 1; g < loaded.map_images.size(); ++g) {
    const std::vector<int>& images = loaded.map_images[g];
    std::vector<int> map_prediction(pairs.size(), -1);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const int image = images[input_pairs[i][0]];
      if (image < 0) continue;
      map_prediction[i] = loaded.nearest_processed_vertex[image];
      ++shape.map_image_count[i];
    }
    const PredictionEvaluationResult by_map = evaluate_predictions(mesh, pairs, map_prediction, options);
    for (std::size_t i = 0; i < pairs.size(); ++i) shape.maps_error[i] = std::min(shape.maps_error[i], by_map.error[i]);
  }
  shape.maps_recall =
      summarize_recall(shape.maps_error, std::vector<std::uint8_t>(pairs.size(), kNoSlippability), options);
  shape.image_count.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    shape.image_count[i] =
        result.source_sample[i] < 0 ? 0 : static_cast<int>(sample_images[static_cast<std::size_t>(result.source_sample[i])].size());

  shape.status = loaded.has_discrete ? "ok" : "no discrete output";
  shape.vertices = loaded.mesh.num_vertices();
  shape.samples = static_cast<long>(loaded.sample_vertex.size());
  shape.discrete_pairs = loaded.discrete_pairs;
  shape.symmetry_maps = static_cast<long>(loaded.map_images.size());
  shape.fixed_points = truth.fixed_points;
  shape.truth_pairs_total = static_cast<long>(n);
  for (std::uint8_t t : loaded.slippability) ++shape.sample_classes[t];
  shape.error = result.error;
  shape.slippability = result.slippability;
  shape.recall = result.recall;
  shape.dense_error = dense.error;
  shape.dense_recall = dense.recall;
  shape.several_images.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) shape.several_images[i] = has_several_images.count(input_pairs[i][0]) > 0;
  SeveralImagePlaces places = several_image_places(mesh, loaded, input_pairs, truth_images, result.source_sample,
                                                   sample_images, shape.several_images,
                                                   options.thresholds.back() * result.sqrt_area);
  shape.several_image_places = std::move(places.places);
  shape.several_image_precision = std::move(places.precision);
  shape.headline_recall =
      summarize_recall(shape.headline_error(), std::vector<std::uint8_t>(pairs.size(), kNoSlippability), options);
  shape.stage_seconds = loaded.stage_seconds;
  shape.eval_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return shape;
}

}  // namespace

void add_eval_command(CLI::App& app, EvalCommand& eval) {
  eval.command = app.add_subcommand(
      "eval", "Ground-truth evaluation of a batch run (Kim et al. protocol): recall tables and plots");
  eval.command->add_option("results", eval.results_dir, "RESULTS/ directory of rsym batch")->required();
  eval.command->add_option("manifest", eval.manifest_path, "dataset manifest (datasets.txt)")->required();
  eval.command->add_option("--data-root", eval.data_root,
                           "directory the manifest's paths are relative to (default: ../shared/datasets next to "
                           "the manifest)");
  eval.command->add_option("-o,--output", eval.report_dir, "report directory (default: RESULTS/eval)");
  eval.command->add_option("--only", eval.only, "evaluate only shapes whose set/shape matches this glob");
  eval.command->add_option("--max-pairs", eval.max_pairs,
                           "evaluate at most N ground-truth pairs per shape, evenly spread (0 = all)")
      ->check(CLI::Range(0L, 1000000000L))
      ->capture_default_str();
  eval.command->add_option("--min-pair-distance-factor", eval.min_pair_distance_factor,
                           "leave out truth pairs (x, T(x)) at most F r apart on the processed mesh (r: the file's "
                           "radius; 0 keeps all)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  eval.command->add_option("--threads", eval.threads, "worker threads (0 = all cores); the report does not depend on it")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  eval.command->add_option("--scale", eval.scale,
                           "results files of several scales: evaluate only scale K (0 the first radius fraction), "
                           "into the report directory itself; without it every scale, each into r<fraction>/")
      ->check(CLI::Range(0, 999));
  eval.command->add_flag("-q,--quiet", eval.quiet, "no per-shape lines");
  set_help_examples(*eval.command,
                    {{"rsym eval RES datasets.txt --data-root ../shared/datasets", "RES/eval/report.md and report.csv"},
                     {"rsym eval RES datasets.txt --only 'tosca_isometric/*' -o TOSCA", "one set, its own report"}},
                    "The headline recall is that of the dense symmetry map, one image per point (docs/EVAL.md).");
}

int run_eval_command(const EvalCommand& eval) {
  return run_reporting_errors([&] {
    const int parallelism = eval.threads > 0 ? eval.threads : tbb::info::default_concurrency();
    tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism, parallelism);
    const DatasetManifest manifest = read_dataset_manifest(eval.manifest_path);
    const std::string data_root = eval.data_root.empty() ? manifest.default_data_root : eval.data_root;
    if (!fs::is_directory(eval.results_dir))
      throw InvalidInputException(eval.results_dir + ": no such results directory");
    const std::string report_dir =
        eval.report_dir.empty() ? (fs::path(eval.results_dir) / "eval").string() : eval.report_dir;
    install_exit_on_interrupt(report_dir);
    const std::map<std::string, std::string> statuses = batch_statuses(eval.results_dir);
    EvalReportContext context{eval.results_dir, eval.manifest_path, data_root, eval.max_pairs,
                              eval.min_pair_distance_factor, SymmetryEvaluationOptions{}};

    const std::vector<const ManifestEntry*> selected = select_manifest_entries(manifest, eval.only);
    if (selected.empty()) {
      std::fprintf(stderr, "rsym: error: %s: %s selects none of its %zu shapes\n", eval.manifest_path.c_str(),
                   eval.only.empty() ? "the manifest" : ("--only '" + eval.only + "'").c_str(), manifest.entries.size());
      return static_cast<int>(kExitUsage);
    }
    for (const ManifestEntry* entry_pointer : selected) {
      const ManifestEntry& entry = *entry_pointer;
      // Checked up front, so a typo in the manifest fails before any work.
      const int file_count = symmetry_truth_file_count(entry.truth_format);
      const std::string where = eval.manifest_path + ":" + std::to_string(entry.line) + ": ";
      if (!entry.truth_format.empty() && file_count == 0)
        throw InvalidInputException(where + "unknown truth format '" + entry.truth_format +
                                    "' (tosca-sym, landmark-orbits, involution)");
      if (!entry.truth_format.empty() && entry.truth_files.size() != static_cast<std::size_t>(file_count))
        throw InvalidInputException(where + "truth format " + entry.truth_format + " takes " +
                                    std::to_string(file_count) + " file(s), got " +
                                    std::to_string(entry.truth_files.size()));
    }

    std::vector<std::string> results_paths;
    for (const ManifestEntry* entry : selected)
      results_paths.push_back((fs::path(eval.results_dir) / shape_output_relative(entry->set, entry->shape)).string());
    // The scales: those of the first results file there is (every file of a batch has the same).
    int scale_count = 1;
    std::vector<std::string> scale_names{""};
    for (const std::string& path : results_paths) {
      if (!fs::exists(path)) continue;
      const ResultFileReader file(path);
      scale_count = file.scale_count();
      scale_names.clear();
      for (int k = 0; k < scale_count; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "r%g",
                      parameters_from_json(ResultFileReader(path, k).header().parameters_json).radius_fraction);
        scale_names.push_back(name);
      }
      break;
    }
    if (eval.scale >= scale_count)
      throw InvalidInputException(eval.results_dir + ": its results have " + std::to_string(scale_count) +
                                  " scale(s), not scale " + std::to_string(eval.scale));
    std::vector<int> scales;
    for (int k = 0; k < scale_count; ++k)
      if (eval.scale < 0 || eval.scale == k) scales.push_back(k);

    for (const int scale : scales) {
      const bool own_directory = eval.scale < 0 && scale_count > 1;
      const std::string scale_report_dir =
          own_directory ? (fs::path(report_dir) / scale_names[static_cast<std::size_t>(scale)]).string() : report_dir;
      const std::string prefix = scale_count > 1 ? scale_names[static_cast<std::size_t>(scale)] + " " : "";
      std::vector<ShapeEvaluation> shapes;
      for (std::size_t i = 0; i < selected.size(); ++i) {
        const ManifestEntry& entry = *selected[i];
        const std::string& results_path = results_paths[i];
        ShapeEvaluation shape;
        if (entry.truth_format.empty()) {
          shape.status = "no ground truth";
        } else if (!fs::exists(results_path)) {
          shape.status = "missing";
          const auto it = statuses.find(entry.key());
          shape.note = it == statuses.end() ? "no results file, no batch record"
                                            : "no results file, batch status " + it->second;
        } else {
          shape = evaluate_shape(entry, results_path, scale, data_root, eval, context.options);
        }
        shape.set = entry.set;
        shape.shape = entry.shape;
        if (!eval.quiet) {
          if (shape.evaluated())
            std::printf("%s%s: %s\n", prefix.c_str(), entry.key().c_str(), shape_console_summary(shape).c_str());
          else
            std::printf("%s%s: %s\n", prefix.c_str(), entry.key().c_str(), shape.status.c_str());
          std::fflush(stdout);
        }
        shapes.push_back(std::move(shape));
      }
      write_eval_report(scale_report_dir, shapes, context);
      if (!eval.quiet)
        std::printf("rsym eval: %sreport in %s (report.md, report.csv, *.png)\n", prefix.c_str(), scale_report_dir.c_str());
    }
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym

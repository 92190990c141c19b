#include "engine/eval_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>

#include "engine/shape_state.h"
#include "io/charts.h"
#include "io/raster_image.h"
#include "io/text_file.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

namespace fs = std::filesystem;

// The shapes of one set and their pooled pairs.
struct SetSummary {
  std::string name;
  std::vector<const ShapeEvaluation*> shapes;
  long evaluated = 0, missing = 0, without_discrete = 0, without_truth = 0;
  long near_pairs = 0;
  std::array<long, 4> sample_classes{};
  SymmetryRecall recall;        // best of K, pooled
  SymmetryRecall dense_recall;  // dense map, pooled
  SymmetryRecall maps_recall;   // best of the symmetry maps, pooled
  SymmetryRecall headline_recall;  // dense, best of K where x has several true images, pooled
  long several_image_pairs = 0;    // pairs whose x has several true images
  double several_image_median_k = std::numeric_limits<double>::quiet_NaN();  // their median K
  double several_image_places = std::numeric_limits<double>::quiet_NaN();     // median of their places
  double several_image_precision = std::numeric_limits<double>::quiet_NaN();  // mean over them
  CoverageFigures coverage;
  double median_symmetry_maps = std::numeric_limits<double>::quiet_NaN();  // per evaluated shape
  std::vector<double> mean_stage_seconds;  // NaN when no shape has the stage
  double mean_total_seconds = std::numeric_limits<double>::quiet_NaN();
};

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string threshold_name(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", t);
  return text;
}

// The median of `values` (the mean of the middle two for an even count), NaN when empty.
double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t half = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + half, values.end());
  const double upper = values[half];
  if (values.size() % 2) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + half));
}

// Markdown cell: a dash for an undefined figure.
std::string cell(double value, int decimals = 3) {
  const std::string text = fixed(value, decimals);
  return text.empty() ? "–" : text;
}

// "0.812 / 0.900 / 0.950" over the thresholds.
std::string fractions_cell(const RecallSummary& summary) {
  std::string text;
  for (std::size_t k = 0; k < summary.fraction.size(); ++k) text += (k ? " / " : "") + cell(summary.fraction[k]);
  return text;
}

double shape_total_seconds(const ShapeEvaluation& shape) {
  double total = 0;
  bool any = false;
  for (const std::optional<double>& s : shape.stage_seconds)
    if (s) total += *s, any = true;
  return any ? total : std::numeric_limits<double>::quiet_NaN();
}

std::vector<SetSummary> summarize_sets(const std::vector<ShapeEvaluation>& shapes, const SymmetryEvaluationOptions& options) {
  std::vector<SetSummary> sets;
  std::map<std::string, std::size_t> index;
  for (const ShapeEvaluation& shape : shapes) {
    auto [it, inserted] = index.emplace(shape.set, sets.size());
    if (inserted) {
      sets.emplace_back();
      sets.back().name = shape.set;
    }
    sets[it->second].shapes.push_back(&shape);
  }
  const std::size_t num_stages = timing_stage_names().size();
  for (SetSummary& set : sets) {
    std::vector<double> error, dense_error, maps_error, headline_error, several_k, several_places, several_precision,
        maps;
    std::vector<std::uint8_t> slippability;
    std::vector<char> has_dense_image;
    std::vector<int> image_count;
    std::vector<double> stage_sum(num_stages, 0.0);
    std::vector<long> stage_count(num_stages, 0);
    double total_sum = 0;
    long total_count = 0;
    for (const ShapeEvaluation* shape : set.shapes) {
      if (shape->status == "missing") ++set.missing;
      if (shape->status == "no ground truth") ++set.without_truth;
      if (!shape->evaluated()) continue;
      ++set.evaluated;
      if (shape->status == "no discrete output") ++set.without_discrete;
      error.insert(error.end(), shape->error.begin(), shape->error.end());
      slippability.insert(slippability.end(), shape->slippability.begin(), shape->slippability.end());
      dense_error.insert(dense_error.end(), shape->dense_error.begin(), shape->dense_error.end());
      maps_error.insert(maps_error.end(), shape->maps_error.begin(), shape->maps_error.end());
      const std::vector<double> headline = shape->headline_error();
      headline_error.insert(headline_error.end(), headline.begin(), headline.end());
      for (std::size_t i = 0; i < shape->several_images.size(); ++i) {
        if (!shape->several_images[i]) continue;
        ++set.several_image_pairs;
        if (shape->headline_k(i) > 0) several_k.push_back(shape->headline_k(i));
        if (std::isnan(shape->several_image_precision[i])) continue;
        several_places.push_back(shape->several_image_places[i]);
        several_precision.push_back(shape->several_image_precision[i]);
      }
      has_dense_image.insert(has_dense_image.end(), shape->has_dense_image.begin(), shape->has_dense_image.end());
      image_count.insert(image_count.end(), shape->image_count.begin(), shape->image_count.end());
      maps.push_back(static_cast<double>(shape->symmetry_maps));
      set.near_pairs += shape->near_pairs;
      for (int t = 0; t < 4; ++t) set.sample_classes[t] += shape->sample_classes[t];
      for (std::size_t s = 0; s < num_stages && s < shape->stage_seconds.size(); ++s)
        if (shape->stage_seconds[s]) stage_sum[s] += *shape->stage_seconds[s], ++stage_count[s];
      const double total = shape_total_seconds(*shape);
      if (!std::isnan(total)) total_sum += total, ++total_count;
    }
    set.recall = summarize_recall(error, slippability, options);
    set.dense_recall = summarize_recall(dense_error, std::vector<std::uint8_t>(dense_error.size(), kNoSlippability), options);
    set.maps_recall = summarize_recall(maps_error, std::vector<std::uint8_t>(maps_error.size(), kNoSlippability), options);
    set.headline_recall =
        summarize_recall(headline_error, std::vector<std::uint8_t>(headline_error.size(), kNoSlippability), options);
    set.several_image_median_k = median(several_k);
    set.several_image_places = median(several_places);
    if (!several_precision.empty())
      set.several_image_precision =
          std::accumulate(several_precision.begin(), several_precision.end(), 0.0) / several_precision.size();
    set.coverage = coverage_figures(dense_error, has_dense_image, image_count, options.thresholds);
    set.median_symmetry_maps = median(maps);
    for (std::size_t s = 0; s < num_stages; ++s)
      set.mean_stage_seconds.push_back(stage_count[s] ? stage_sum[s] / stage_count[s]
                                                      : std::numeric_limits<double>::quiet_NaN());
    if (total_count) set.mean_total_seconds = total_sum / total_count;
  }
  return sets;
}

// The cells shared by the per-set and per-shape tables, from "pairs" to "symmetry maps".
std::string comparison_cells(long pairs, long near_pairs, const SymmetryRecall& dense, const CoverageFigures& coverage,
                             const SymmetryRecall& best, double symmetry_maps, const SymmetryRecall& maps) {
  std::ostringstream row;
  row << ' ' << pairs << " | " << near_pairs << " | " << fractions_cell(dense.overall) << " | "
      << cell(coverage.dense_coverage) << " | " << cell(coverage.dense_precision.back()) << " | "
      << fractions_cell(best.overall) << " | " << cell(coverage.median_k, 1) << " | " << cell(coverage.pair_coverage)
      << " | " << cell(symmetry_maps, std::floor(symmetry_maps) == symmetry_maps ? 0 : 1) << " | "
      << fractions_cell(maps.overall) << " |";
  return row.str();
}

std::string markdown_report(const std::vector<ShapeEvaluation>& shapes, const std::vector<SetSummary>& sets,
                            const EvalReportContext& context) {
  const std::vector<double>& thresholds = context.options.thresholds;
  std::string th;
  for (std::size_t k = 0; k < thresholds.size(); ++k) th += (k ? " / " : "") + threshold_name(thresholds[k]);
  std::ostringstream md;
  long evaluated = 0, missing = 0, without_discrete = 0, without_truth = 0;
  for (const SetSummary& set : sets)
    evaluated += set.evaluated, missing += set.missing, without_discrete += set.without_discrete,
        without_truth += set.without_truth;
  md << "# rsym eval: recall of ground-truth symmetric pairs\n\n"
     << "Results `" << context.results_dir << "`, manifest `" << context.manifest_path << "`, data root `"
     << context.data_root << "`.\n\n"
     << shapes.size() << " shapes selected: " << evaluated << " evaluated (" << without_discrete
     << " of them without discrete output, counted as nothing recovered), " << missing << " missing, "
     << without_truth << " without ground truth.\n\n"
     << "Error of a prediction y for a ground-truth pair (x, T(x)): the geodesic distance from T(x) to y on the "
        "processed mesh, divided by sqrt(area) (Kim et al. 2011; docs/EVAL.md). Recall at t: the fraction of pairs with "
        "error <= t, for t = " << th << ". **Dense**: y is the single image of x under symmetry map 0 (the least "
        "distorted, `/discrete/symmetry_maps`); no image counts as not recovered. **Best of K**: the nearest of the K "
        "images of x's sample under the mapped disks of `/discrete/pairs` that contain it (median K in its column). Dense coverage: pairs whose x has "
        "a dense image; dense precision: among those, the fraction within " << threshold_name(thresholds.back())
     << "; pair coverage: pairs whose sample has such an image. **Best of maps**: the nearest of x's images under all the "
        "shape's symmetry maps (their number in the column before it; for truth that holds several symmetries, such as "
        "the rotations of the octopus, one map holds one). Set figures pool the pairs of the set's shapes.\n\n";
  if (context.min_pair_distance_factor > 0)
    md << "Pairs with geodesic distance d(x, T(x)) <= " << threshold_name(context.min_pair_distance_factor)
       << " r on the processed mesh are left out (`--min-pair-distance-factor`; column \"near pairs\").\n\n";
  if (context.max_pairs > 0)
    md << "Shapes with more than " << context.max_pairs << " ground-truth pairs are evaluated on " << context.max_pairs
       << " of them, evenly spread over the truth file (`--max-pairs`; CSV column `truth_pairs_total`).\n\n";

  const std::string last = threshold_name(thresholds.back());
  const std::string comparison_header = " pairs | near pairs left out | dense recall " + th + " | dense coverage | dense precision@" +
                                        last + " | best-of-K recall " + th + " | median K | pair coverage | symmetry maps | best-of-maps recall " + th + " |";
  const std::string comparison_rule = "---:|---:|---|---:|---:|---|---:|---:|---:|---|";
  md << "## Recall per set\n\n| set | shapes |" << comparison_header << "\n|---|---:|" << comparison_rule << "\n";
  for (const SetSummary& set : sets)
    md << "| " << set.name << " | " << set.evaluated << " |"
       << comparison_cells(set.recall.overall.pairs, set.near_pairs, set.dense_recall, set.coverage, set.recall,
                           set.median_symmetry_maps, set.maps_recall)
       << "\n";
  md << "\nSymmetry maps: the median number per shape.\n";

  md << "\n## Headline recall per set\n\nOne answer per point where the truth gives x one image (the dense map's); "
        "where it gives several (a rotational orbit, such as the octopus' tentacle tips), one map can hold only one "
        "of them, and the figure takes the best of the K images rsym reports for x instead: its images under "
        "the mapped disks that contain it (`/discrete/pairs`) and the symmetry maps (median K of those pairs stated; "
        "places: the distinct places among them, images within 2 r of each other one place; precision: the share of "
        "the places with an image within " << threshold_name(thresholds.back()) << " of one of x's true images).\n\n"
     << "| set | pairs | pairs with several true images (median K) | their median places | places' precision@"
     << threshold_name(thresholds.back()) << " | headline recall " << th << " |\n"
     << "|---|---:|---:|---:|---:|---|\n";
  for (const SetSummary& set : sets)
    md << "| " << set.name << " | " << set.recall.overall.pairs << " | " << set.several_image_pairs
       << (set.several_image_pairs ? " (" + cell(set.several_image_median_k, 1) + ")" : std::string()) << " | "
       << cell(set.several_image_places, 1) << " | " << cell(set.several_image_precision, 3) << " | "
       << fractions_cell(set.headline_recall.overall) << " |\n";

  md << "\n## Best-of-K recall by slippability of the source sample (" << th << ", pairs in parentheses)\n\n"
     << "| set | 0-slippable | 1-slippable | 2-slippable | 3-slippable |\n|---|---|---|---|---|\n";
  for (const SetSummary& set : sets) {
    md << "| " << set.name;
    for (int t = 0; t < 4; ++t)
      md << " | " << fractions_cell(set.recall.by_slippability[t]) << " (" << set.recall.by_slippability[t].pairs << ")";
    md << " |\n";
  }

  md << "\n## Slippability histogram of the samples (percent per class)\n\n"
     << "| set | samples | 0 | 1 | 2 | 3 |\n|---|---:|---:|---:|---:|---:|\n";
  for (const SetSummary& set : sets) {
    const long n = set.sample_classes[0] + set.sample_classes[1] + set.sample_classes[2] + set.sample_classes[3];
    md << "| " << set.name << " | " << n;
    for (int t = 0; t < 4; ++t) md << " | " << cell(n ? 100.0 * set.sample_classes[t] / n : NAN, 1);
    md << " |\n";
  }

  md << "\n## Time per stage (mean seconds per shape, from /timing)\n\n| set |";
  for (const std::string& stage : timing_stage_names()) md << ' ' << stage << " |";
  md << " total |\n|---|";
  for (std::size_t s = 0; s <= timing_stage_names().size(); ++s) md << "---:|";
  md << '\n';
  for (const SetSummary& set : sets) {
    md << "| " << set.name << " |";
    for (double seconds : set.mean_stage_seconds) md << ' ' << cell(seconds, 2) << " |";
    md << ' ' << cell(set.mean_total_seconds, 2) << " |\n";
  }

  for (const SetSummary& set : sets) {
    md << "\n## Shapes of " << set.name << "\n\n| shape | status |" << comparison_header
       << " non-slippable pairs | non-slippable best-of-K recall " << th << " | samples 0 / 1 / 2 / 3 | time (s) |\n"
       << "|---|---|" << comparison_rule << "---:|---|---|---:|\n";
    for (const ShapeEvaluation* shape : set.shapes) {
      if (!shape->evaluated()) continue;
      const CoverageFigures coverage =
          coverage_figures(shape->dense_error, shape->has_dense_image, shape->image_count, thresholds);
      md << "| " << shape->shape << " | " << shape->status << " |"
         << comparison_cells(shape->recall.overall.pairs, shape->near_pairs, shape->dense_recall, coverage,
                             shape->recall, static_cast<double>(shape->symmetry_maps), shape->maps_recall)
         << " " << shape->recall.by_slippability[0].pairs << " | " << fractions_cell(shape->recall.by_slippability[0])
         << " | " << shape->sample_classes[0] << " / " << shape->sample_classes[1] << " / " << shape->sample_classes[2]
         << " / " << shape->sample_classes[3] << " | " << cell(shape_total_seconds(*shape), 2) << " |\n";
    }
  }

  bool any_skipped = false;
  for (const ShapeEvaluation& shape : shapes) {
    if (shape.evaluated()) continue;
    if (!any_skipped) md << "\n## Not evaluated\n\n";
    any_skipped = true;
    md << "- " << shape.set << "/" << shape.shape << ": " << shape.status << (shape.note.empty() ? "" : " (" + shape.note + ")")
       << "\n";
  }
  return md.str();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string csv_report(const std::vector<ShapeEvaluation>& shapes, const SymmetryEvaluationOptions& options) {
  std::ostringstream csv;
  csv << "set,shape,status,vertices,samples,discrete_pairs,symmetry_maps,truth_pairs,truth_pairs_total,fixed_points,"
         "near_pairs";
  for (double t : options.thresholds) csv << ",dense_recall_" << threshold_name(t);
  for (double t : options.thresholds) csv << ",dense_precision_" << threshold_name(t);
  csv << ",dense_coverage";
  for (double t : options.thresholds) csv << ",recall_" << threshold_name(t);
  csv << ",median_k,pair_coverage";
  for (double t : options.thresholds) csv << ",maps_recall_" << threshold_name(t);
  csv << ",several_image_pairs";
  for (double t : options.thresholds) csv << ",headline_recall_" << threshold_name(t);
  csv << ",several_image_places,several_image_precision";
  for (int c = 0; c < 4; ++c)
    for (double t : options.thresholds) csv << ",recall_slip" << c << "_" << threshold_name(t);
  for (int c = 0; c < 4; ++c) csv << ",pairs_slip" << c;
  for (int c = 0; c < 4; ++c) csv << ",samples_slip" << c;
  for (const std::string& stage : timing_stage_names()) csv << "," << stage << "_seconds";
  csv << ",total_seconds,eval_seconds,note\n";
  for (const ShapeEvaluation& s : shapes) {
    csv << csv_field(s.set) << ',' << csv_field(s.shape) << ',' << csv_field(s.status);
    const bool ok = s.evaluated();
    const auto number = [&](double value, int decimals) { csv << ',' << (ok ? fixed(value, decimals) : ""); };
    const auto count = [&](long value) { csv << ',' << (ok ? std::to_string(value) : ""); };
    count(s.vertices);
    count(s.samples);
    count(s.discrete_pairs);
    count(s.symmetry_maps);
    count(s.recall.overall.pairs);
    count(s.truth_pairs_total);
    count(s.fixed_points);
    count(s.near_pairs);
    const CoverageFigures coverage =
        ok ? coverage_figures(s.dense_error, s.has_dense_image, s.image_count, options.thresholds) : CoverageFigures{};
    for (std::size_t k = 0; k < options.thresholds.size(); ++k) number(ok ? s.dense_recall.overall.fraction[k] : NAN, 6);
    for (std::size_t k = 0; k < options.thresholds.size(); ++k) number(ok ? coverage.dense_precision[k] : NAN, 6);
    number(coverage.dense_coverage, 6);
    for (std::size_t k = 0; k < options.thresholds.size(); ++k)
      number(ok ? s.recall.overall.fraction[k] : NAN, 6);
    number(coverage.median_k, 1);
    number(coverage.pair_coverage, 6);
    for (std::size_t k = 0; k < options.thresholds.size(); ++k) number(ok ? s.maps_recall.overall.fraction[k] : NAN, 6);
    count(static_cast<long>(std::count(s.several_images.begin(), s.several_images.end(), 1)));
    for (std::size_t k = 0; k < options.thresholds.size(); ++k)
      number(ok ? s.headline_recall.overall.fraction[k] : NAN, 6);
    {
      std::vector<double> places, precision;
      for (std::size_t i = 0; i < s.several_image_precision.size(); ++i)
        if (!std::isnan(s.several_image_precision[i]))
          places.push_back(s.several_image_places[i]), precision.push_back(s.several_image_precision[i]);
      number(median(places), 1);
      number(precision.empty() ? NAN : std::accumulate(precision.begin(), precision.end(), 0.0) / precision.size(), 6);
    }
    for (int c = 0; c < 4; ++c)
      for (std::size_t k = 0; k < options.thresholds.size(); ++k)
        number(ok ? s.recall.by_slippability[c].fraction[k] : NAN, 6);
    for (int c = 0; c < 4; ++c) count(ok ? s.recall.by_slippability[c].pairs : 0);
    for (int c = 0; c < 4; ++c) count(s.sample_classes[c]);
    for (std::size_t k = 0; k < timing_stage_names().size(); ++k)
      number(k < s.stage_seconds.size() && s.stage_seconds[k] ? *s.stage_seconds[k] : NAN, 4);
    number(shape_total_seconds(s), 4);
    number(s.eval_seconds, 4);
    csv << ',' << csv_field(s.note) << '\n';
  }
  return csv.str();
}

void write_charts(const std::string& report_dir, const std::vector<SetSummary>& sets,
                  const SymmetryEvaluationOptions& options) {
  std::vector<ChartSeries> all, nonslippable, histogram;
  std::vector<double> x;
  for (const SetSummary& set : sets) {
    if (set.evaluated == 0) continue;
    x = set.recall.curve_thresholds;
    const std::string pairs = " (" + std::to_string(set.recall.overall.pairs) + ")";
    all.push_back({set.name + " dense" + pairs, set.dense_recall.overall.curve_fraction});
    all.push_back({set.name + " best of K" + pairs, set.recall.overall.curve_fraction});
    nonslippable.push_back({set.name + " (" + std::to_string(set.recall.by_slippability[0].pairs) + ")",
                            set.recall.by_slippability[0].curve_fraction});
    const long n = set.sample_classes[0] + set.sample_classes[1] + set.sample_classes[2] + set.sample_classes[3];
    ChartSeries bars{set.name, {}};
    for (int t = 0; t < 4; ++t) bars.values.push_back(n ? double(set.sample_classes[t]) / n : NAN);
    histogram.push_back(bars);
  }
  if (x.empty()) x = summarize_recall({}, {}, options).curve_thresholds;  // axes only
  ChartOptions chart;
  chart.x_label = "error threshold (geodesic distance / sqrt(area))";
  chart.y_label = "fraction of ground-truth pairs recovered";
  chart.x_tick_step = 0.05;
  chart.title = "Recall of ground-truth symmetric pairs: dense map and best of K, all sources";
  write_png((fs::path(report_dir) / "curves.png").string(), line_chart(x, all, chart));
  chart.title = "Best-of-K recall of ground-truth symmetric pairs, 0-slippable sources";
  write_png((fs::path(report_dir) / "curves_nonslippable.png").string(), line_chart(x, nonslippable, chart));
  ChartOptions bars;
  bars.title = "Slippability of the samples";
  bars.x_label = "slippability class";
  bars.y_label = "fraction of samples";
  write_png((fs::path(report_dir) / "slippability.png").string(),
            bar_chart({"0-slippable", "1-slippable", "2-slippable", "3-slippable"}, histogram, bars));
}

}  // namespace

CoverageFigures coverage_figures(const std::vector<double>& dense_error, const std::vector<char>& has_dense_image,
                                 const std::vector<int>& image_count, const std::vector<double>& thresholds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = dense_error.size();
  long dense = 0, with_images = 0;
  std::vector<long> within(thresholds.size(), 0);
  std::vector<double> k;
  for (std::size_t i = 0; i < n; ++i) {
    if (image_count[i] > 0) ++with_images, k.push_back(image_count[i]);
    if (!has_dense_image[i]) continue;
    ++dense;
    for (std::size_t t = 0; t < thresholds.size(); ++t)
      if (dense_error[i] <= thresholds[t]) ++within[t];
  }
  CoverageFigures figures;
  figures.dense_coverage = n ? double(dense) / n : nan;
  figures.pair_coverage = n ? double(with_images) / n : nan;
  for (long w : within) figures.dense_precision.push_back(dense ? double(w) / dense : nan);
  figures.median_k = median(std::move(k));
  return figures;
}

std::string shape_console_summary(const ShapeEvaluation& shape) {
  const CoverageFigures coverage =
      coverage_figures(shape.dense_error, shape.has_dense_image, shape.image_count, shape.recall.thresholds);
  const std::string t = threshold_name(shape.recall.thresholds.back());
  char line[512];
  std::snprintf(line, sizeof line,
                "%ld pairs (%ld near left out), dense recall@%s %s (coverage %s, %ld maps), best-of-K recall@%s %s "
                "(K %s), non-slippable %ld pairs, best-of-K recall@%s %s%s (%.2f s)",
                shape.recall.overall.pairs, shape.near_pairs, t.c_str(), cell(shape.dense_recall.overall.fraction.back()).c_str(),
                cell(coverage.dense_coverage).c_str(), shape.symmetry_maps, t.c_str(),
                cell(shape.recall.overall.fraction.back()).c_str(), cell(coverage.median_k, 1).c_str(),
                shape.recall.by_slippability[0].pairs, t.c_str(), cell(shape.recall.by_slippability[0].fraction.back()).c_str(),
                shape.status == "ok" ? "" : " [no discrete output]", shape.eval_seconds);
  return line;
}

const std::vector<std::string>& timing_stage_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (int stage = 0; stage < kNumStages; ++stage) all.push_back(stage_name(stage));
    return all;
  }();
  return names;
}

void write_eval_report(const std::string& report_dir, const std::vector<ShapeEvaluation>& shapes,
                       const EvalReportContext& context) {
  std::error_code error;
  fs::create_directories(report_dir, error);
  if (error) throw OutputException(report_dir + ": cannot create the report directory (" + error.message() + ")");
  const std::vector<SetSummary> sets = summarize_sets(shapes, context.options);
  write_text_file_atomic((fs::path(report_dir) / "report.csv").string(), csv_report(shapes, context.options));
  write_charts(report_dir, sets, context.options);
  // Last, so a report.md next to the rest means the whole report is there.
  write_text_file_atomic((fs::path(report_dir) / "report.md").string(), markdown_report(shapes, sets, context));
}

}  // namespace rsym

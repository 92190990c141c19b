#include "engine/results_commands.h"

#include <array>
#include <cstdio>

#include "engine/command_errors.h"
#include "engine/exit_codes.h"
#include "engine/vertex_fields.h"
#include "io/hdf5_file.h"
#include "io/ply_writer.h"
#include "io/result_file.h"
#include "kernels/errors.h"
#include "kernels/slippage_analysis.h"

namespace rsym {
namespace {

Eigen::MatrixXd read_eigenvalues(const Hdf5Reader& file) {
  const std::vector<std::size_t> shape = file.shape("/slippage/eigenvalues");
  const std::vector<double> values = file.read<double>("/slippage/eigenvalues");
  const Eigen::Index rows = static_cast<Eigen::Index>(shape.at(0));
  const Eigen::Index cols = shape.size() > 1 ? static_cast<Eigen::Index>(shape[1]) : 1;
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, cols);
}

void print_histogram(const std::vector<std::uint8_t>& classes, double threshold) {
  std::array<long, 4> count{};
  for (std::uint8_t t : classes) ++count[std::min<int>(t, 3)];
  std::printf("threshold %.6g: 0-slippable %ld, 1-slippable %ld, 2-slippable %ld, 3-slippable %ld (of %zu samples)\n",
              threshold, count[0], count[1], count[2], count[3], classes.size());
}

}  // namespace

int run_reclassify(const std::string& results_path, double threshold) {
  return run_reporting_errors([&] {
    std::vector<std::uint8_t> classes;
    {
      const Hdf5Reader file(results_path);
      if (!file.has("/slippage/eigenvalues"))
        throw InvalidInputException(results_path + ": no /slippage/eigenvalues (not an rsym detect result?)");
      classes = classify_slippability(read_eigenvalues(file), threshold);
    }
    Hdf5Writer edit(results_path, Hdf5Writer::Mode::Edit);
    edit.write_dataset("/slippage/slippability", classes);
    edit.write_attribute("/slippage", "threshold", threshold);
    edit.write_attribute("/slippage", "threshold_rule", "rsym reclassify --threshold");
    edit.close();
    print_histogram(classes, threshold);
    return static_cast<int>(kExitSuccess);
  });
}

int run_export(const std::string& results_path, const std::string& field, int from_vertex,
               const std::string& ply_path) {
  return run_reporting_errors([&] {
    const Hdf5Reader file(results_path);
    if (field != "slippability" && field != "sfe")
      throw InvalidInputException(results_path + ": unknown field '" + field + "' (available: slippability, sfe)");
    const ResultsMesh results = read_results_mesh(file);
    std::vector<Rgb> sample_colours;
    if (field == "slippability") {
      if (!file.has("/slippage/slippability"))
        throw InvalidInputException(results_path + ": no /slippage/slippability to export");
      sample_colours = slippability_colours(read_slippability(file, results.sample_vertex.size()));
    } else {
      // The same colour map as `rsym render --field sfe` (Fig. 5: blue small to red large).
      sample_colours = sfe_distance_colours(file, results, from_vertex, kDefaultSfeClipQuantile).sample_colours;
    }
    const std::vector<Rgb> colours = spread_to_vertices(results, sample_colours);
    const TriangleMesh& mesh = results.mesh;
    write_colored_ply(ply_path, mesh, rgb_bytes(colours));
    std::printf("wrote %s: %d vertices coloured by %s\n", ply_path.c_str(), mesh.num_vertices(), field.c_str());
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym

#include "kernels/candidate_selection.h"

#include <algorithm>
#include <cmath>

#include "kernels/errors.h"

namespace rsym {

double disk_rigidity(const Eigen::MatrixXd& eigenvalues, int sample) {
  const int third = std::min<int>(2, static_cast<int>(eigenvalues.cols()) - 1);
  const double mu3 = third >= 0 ? eigenvalues(sample, third) : 0.0;
  return std::isfinite(mu3) ? mu3 : 0.0;
}

std::vector<int> thin_samples(const GeodesicTable& table, const std::vector<int>& ordered, double spacing,
                              int cap) {
  std::vector<char> taken(table.num_rows(), 0);
  std::vector<int> kept;
  for (int s : ordered) {
    if (static_cast<int>(kept.size()) >= cap) break;
    const GeodesicTable::Row& row = table.row(s);
    bool near_taken = false;
    for (std::size_t j = 0; j < row.size() && !near_taken; ++j)
      near_taken = row.distance[j] < spacing && taken[row.neighbor[j]];
    if (near_taken) continue;
    taken[s] = 1;
    kept.push_back(s);
  }
  return kept;
}

CandidateSelection select_candidates(const GeodesicTable& table, const std::vector<std::uint8_t>& slippability,
                                     const Eigen::MatrixXd& eigenvalues, const CandidateSelectionOptions& options) {
  const int num_samples = table.num_rows();
  if (static_cast<int>(slippability.size()) != num_samples || eigenvalues.rows() != num_samples)
    throw InvalidInputException("candidate selection: classes, spectra and table differ in sample count");
  CandidateSelection result;
  for (int s = 0; s < num_samples; ++s)
    if (slippability[s] == 0) result.non_slippable.push_back(s);
  std::stable_sort(result.non_slippable.begin(), result.non_slippable.end(), [&](int a, int b) {
    return disk_rigidity(eigenvalues, a) > disk_rigidity(eigenvalues, b);
  });
  result.candidates = thin_samples(table, result.non_slippable, options.candidate_spacing, options.max_candidates);
  result.targets = thin_samples(table, result.non_slippable, options.target_spacing, num_samples);
  std::sort(result.targets.begin(), result.targets.end());
  result.source_rank.assign(num_samples, num_samples);
  int next_rank = 0;
  for (int s : result.candidates) result.source_rank[s] = next_rank++;
  if (options.rank_every_source)
    for (int s : result.non_slippable)
      if (result.source_rank[s] == num_samples) result.source_rank[s] = next_rank++;
  std::sort(result.candidates.begin(), result.candidates.end());
  return result;
}

}  // namespace rsym

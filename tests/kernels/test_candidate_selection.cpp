// Which samples enter the discrete search: rigidity order, thinning, and the source ranks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/candidate_selection.h"

using namespace rsym;

namespace {

// Samples 0..n-1 on a line, one unit apart; rows list every other sample within max_distance.
GeodesicTable line_table(int n, double max_distance) {
  std::vector<GeodesicRow> rows(n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double d = std::abs(i - k);
      if (k == i || d > max_distance) continue;
      rows[i].neighbor.push_back(k);
      rows[i].distance.push_back(static_cast<float>(d));
      rows[i].angle.push_back(k > i ? 0.0f : 3.14159265f);
    }
  return GeodesicTable::from_rows(rows, max_distance);
}

}  // namespace

TEST_CASE("thin_samples takes a sample unless a taken one lies closer than the spacing", "[candidate_selection]") {
  const GeodesicTable table = line_table(10, 5.0);
  CHECK(thin_samples(table, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 2.5, 100) == std::vector<int>{0, 3, 6, 9});
  // The walk order decides: 5 first keeps 2 and 8 (distance 3), then 0 is within 2.5 of 2.
  CHECK(thin_samples(table, {5, 2, 8, 0, 9}, 2.5, 100) == std::vector<int>{5, 2, 8});
  // Spacing 0 takes every sample; the cap stops the walk.
  CHECK(thin_samples(table, {4, 3, 2, 1}, 0.0, 100) == std::vector<int>{4, 3, 2, 1});
  CHECK(thin_samples(table, {0, 3, 6, 9}, 1.0, 2) == std::vector<int>{0, 3});
  // Samples farther apart than the table reaches never block each other.
  const GeodesicTable short_rows = line_table(10, 1.0);
  CHECK(thin_samples(short_rows, {0, 1, 2, 3}, 2.5, 100) == std::vector<int>{0, 2});
}

TEST_CASE("select_candidates ranks the 0-slippable samples by mu3 and thins sources and targets",
          "[candidate_selection]") {
  const int n = 12;
  const GeodesicTable table = line_table(n, 6.0);
  std::vector<std::uint8_t> classes(n, 0);
  classes[4] = 1;   // slippable: never a candidate, though it is the most rigid
  classes[10] = 3;
  Eigen::MatrixXd mu(n, 4);
  for (int s = 0; s < n; ++s) mu.row(s) << 0, 0, 0.01 * s, 0.5;  // mu3 grows with s
  mu(4, 2) = 1.0;
  mu(2, 2) = std::numeric_limits<double>::quiet_NaN();  // not finite: rigidity 0
  CHECK(disk_rigidity(mu, 2) == 0.0);
  CHECK(disk_rigidity(mu, 7) == Approx(0.07));

  CandidateSelectionOptions options;
  options.candidate_spacing = 3.5;
  options.max_candidates = 3;
  options.target_spacing = 1.5;
  const CandidateSelection selection = select_candidates(table, classes, mu, options);
  // Most rigid first; ties (samples 0 and 2, both rigidity 0) keep their index order.
  CHECK(selection.non_slippable == std::vector<int>{11, 9, 8, 7, 6, 5, 3, 1, 0, 2});
  // Sources: 11, then 7 (9 and 8 lie within 3.5 of 11), then 3; the cap of 3 stops there.
  CHECK(selection.candidates == std::vector<int>{3, 7, 11});
  // Targets: 11, 9, 7, 5, 3, 1 in walk order (each 2 from the last taken), sorted.
  CHECK(selection.targets == std::vector<int>{1, 3, 5, 7, 9, 11});
  // Ranks: the sources in rigidity order, then every other 0-slippable sample in that order;
  // slippable samples stay unranked (n).
  CHECK(selection.source_rank[11] == 0);
  CHECK(selection.source_rank[7] == 1);
  CHECK(selection.source_rank[3] == 2);
  CHECK(selection.source_rank[9] == 3);
  CHECK(selection.source_rank[2] == 9);
  CHECK(selection.source_rank[4] == n);
  CHECK(selection.source_rank[10] == n);

  options.rank_every_source = false;
  const CandidateSelection tied = select_candidates(table, classes, mu, options);
  CHECK(tied.candidates == selection.candidates);
  CHECK(tied.source_rank[9] == n);  // the other sources stay tied after the candidates
  CHECK(tied.source_rank[3] == 2);

  classes.pop_back();
  CHECK_THROWS(select_candidates(table, classes, mu, options));
}

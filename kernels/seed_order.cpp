#include "kernels/seed_order.h"

#include <algorithm>
#include <numeric>

namespace rsym {

std::vector<int> order_seeds(const std::vector<RegionGrowingSeed>& seeds, const std::vector<int>& source_rank,
                             int seeds_per_turn) {
  auto better_for_source = [&](int a, int b) {
    if (seeds[a].context_distance != seeds[b].context_distance)
      return seeds[a].context_distance < seeds[b].context_distance;
    if (seeds[a].descriptor_distance != seeds[b].descriptor_distance)
      return seeds[a].descriptor_distance < seeds[b].descriptor_distance;
    return seeds[a].direction_distance < seeds[b].direction_distance;
  };
  // Each source's seeds, best first: their position there gives their turn.
  std::vector<int> by_source(seeds.size());
  std::iota(by_source.begin(), by_source.end(), 0);
  std::stable_sort(by_source.begin(), by_source.end(), [&](int a, int b) {
    if (seeds[a].source != seeds[b].source) return seeds[a].source < seeds[b].source;
    return better_for_source(a, b);
  });
  std::vector<std::size_t> turn(seeds.size(), 0);
  if (seeds_per_turn > 0) {
    for (std::size_t i = 0, first = 0; i < by_source.size(); ++i) {
      if (seeds[by_source[i]].source != seeds[by_source[first]].source) first = i;
      turn[by_source[i]] = (i - first) / static_cast<std::size_t>(seeds_per_turn);
    }
  }
  std::vector<int> order = by_source;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (turn[a] != turn[b]) return turn[a] < turn[b];
    const int rank_a = source_rank[seeds[a].source], rank_b = source_rank[seeds[b].source];
    if (rank_a != rank_b) return rank_a < rank_b;
    return better_for_source(a, b);
  });
  return order;
}

}  // namespace rsym

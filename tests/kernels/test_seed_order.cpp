// The seed order of region growing (kernels/seed_order.h): sources take turns, best seeds
// first within each source, more rigid sources first within each turn.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>

#include "kernels/seed_order.h"

using namespace rsym;

namespace {

// Three sources (ranks: sample 5 most rigid, then 2, then 9) with 4, 2 and 3 seeds; the seeds
// of one source differ in descriptor distance, and two of source 2's tie on it.
std::vector<RegionGrowingSeed> example_seeds() {
  return {
      {9, 100, 0.0, 1, 0.30, 0.0}, {5, 101, 0.0, 1, 0.20, 0.0}, {2, 102, 0.0, 1, 0.05, 0.4},
      {5, 103, 0.0, -1, 0.10, 0.0}, {9, 104, 0.0, 1, 0.10, 0.0}, {2, 105, 0.0, -1, 0.05, 0.1},
      {5, 106, 0.0, 1, 0.40, 0.0}, {9, 107, 0.0, -1, 0.20, 0.0}, {5, 108, 0.0, 1, 0.30, 0.0},
  };
}

std::vector<int> example_ranks() {
  std::vector<int> rank(10, 10);
  rank[5] = 0;
  rank[2] = 1;
  rank[9] = 2;
  return rank;
}

std::vector<int> targets_in_order(const std::vector<RegionGrowingSeed>& seeds, const std::vector<int>& order) {
  std::vector<int> targets;
  for (int i : order) targets.push_back(seeds[i].target);
  return targets;
}

}  // namespace

TEST_CASE("seeds_per_turn 0: every seed of the most rigid source first", "[seed-order]") {
  const auto seeds = example_seeds();
  const auto order = order_seeds(seeds, example_ranks(), 0);
  // Source 5 by descriptor (0.1, 0.2, 0.3, 0.4), then source 2 (tie at 0.05 broken by the WKM
  // mismatch 0.1 < 0.4), then source 9 (0.1, 0.2, 0.3).
  CHECK(targets_in_order(seeds, order) == std::vector<int>{103, 101, 108, 106, 105, 102, 104, 107, 100});
}

TEST_CASE("seeds_per_turn 1: each source's best seed, in rigidity order, before any second seed", "[seed-order]") {
  const auto seeds = example_seeds();
  const auto order = order_seeds(seeds, example_ranks(), 1);
  CHECK(targets_in_order(seeds, order) == std::vector<int>{103, 105, 104, 101, 102, 107, 108, 100, 106});
}

TEST_CASE("seeds_per_turn 2: two seeds per source per turn", "[seed-order]") {
  const auto seeds = example_seeds();
  const auto order = order_seeds(seeds, example_ranks(), 2);
  CHECK(targets_in_order(seeds, order) == std::vector<int>{103, 101, 105, 102, 104, 107, 108, 106, 100});
}

TEST_CASE("the seed order is a permutation and does not depend on the seeds' input order", "[seed-order]") {
  // Random seeds with distinct descriptor distances: any input order gives the same sequence.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<RegionGrowingSeed> seeds;
  for (int i = 0; i < 500; ++i)
    seeds.push_back({static_cast<int>(random() % 40), i, 0.0, 1, uniform(random), uniform(random)});
  std::vector<int> rank(40);
  for (int s = 0; s < 40; ++s) rank[s] = (s * 17) % 40;
  for (int per_turn : {0, 1, 3}) {
    const auto order = order_seeds(seeds, rank, per_turn);
    REQUIRE(order.size() == seeds.size());
    CHECK(std::set<int>(order.begin(), order.end()).size() == seeds.size());
    auto shuffled = seeds;
    std::shuffle(shuffled.begin(), shuffled.end(), random);
    CHECK(targets_in_order(shuffled, order_seeds(shuffled, rank, per_turn)) == targets_in_order(seeds, order));
    // With one seed per turn, the seeds before the first repeated source cover every source.
    if (per_turn == 1) {
      std::set<int> sources;
      for (int i : order) {
        if (sources.count(seeds[i].source)) break;
        sources.insert(seeds[i].source);
      }
      std::set<int> all;
      for (const auto& seed : seeds) all.insert(seed.source);
      CHECK(sources.size() == all.size());
    }
  }
}

TEST_CASE("the context distance ranks a source's seeds before the descriptor distance", "[seed-order]") {
  // Source 5's four seeds: by WKS 103 (0.10) would lead, but 106 (0.40) has the closest
  // context. The other sources keep their order: their contexts tie.
  auto seeds = example_seeds();
  for (auto& seed : seeds) seed.context_distance = 0.5;
  seeds[6].context_distance = 0.1;  // target 106
  seeds[8].context_distance = 0.2;  // target 108
  CHECK(targets_in_order(seeds, order_seeds(seeds, example_ranks(), 0)) ==
        std::vector<int>{106, 108, 103, 101, 105, 102, 104, 107, 100});
  CHECK(targets_in_order(seeds, order_seeds(seeds, example_ranks(), 1)) ==
        std::vector<int>{106, 105, 104, 108, 102, 107, 103, 100, 101});
}

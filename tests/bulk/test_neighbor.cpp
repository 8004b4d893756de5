// The neighbour list against brute force: every pair closer than the cut-off (minimum image in
// x and y) is in the half list once, with the right periodic shift, for random configurations,
// and again after the particles move and the list is rebuilt (per-pair state carried over).
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <map>
#include <memory>
#include <utility>

#include "bulk/soft/neighbor.hpp"

namespace stickslip::bulk {
namespace {

// All pairs i < j within `cutoff` by brute force over the 9 images, with the image shift.
std::map<std::pair<int, int>, Vec3> brute_force(const std::vector<Vec3>& x, double L, double cutoff) {
  std::map<std::pair<int, int>, Vec3> pairs;
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(x.size()); ++j)
      for (int ox = -1; ox <= 1; ++ox)
        for (int oy = -1; oy <= 1; ++oy) {
          const Vec3 shift{L * ox, L * oy, 0.0};
          if (norm2(x[i] - x[j] + shift) < cutoff * cutoff) pairs[{i, j}] = shift;
        }
  return pairs;
}

std::map<std::pair<int, int>, Vec3> listed(const PairList& list) {
  std::map<std::pair<int, int>, Vec3> pairs;
  for (std::size_t e = 0; e < list.size(); ++e) {
    const auto key = std::make_pair(list.owner[e], list.partner[e]);
    EXPECT_EQ(pairs.count(key), 0u) << "pair listed twice";
    pairs[key] = list.shift[e];
  }
  return pairs;
}

TEST(NeighborList, FindsEveryPairWithinTheCutoffWithItsPeriodicImage) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  for (int config = 0; config < 20; ++config) {
    gsl_rng_set(rng.get(), 7 + config);
    NeighborSearch search;
    search.base_length = 3.6 + 0.4 * (config % 5);  // 3 to 4 columns: images at every side
    search.skin = 0.2;
    search.cutoff = 1.2;
    search.columns = static_cast<int>(std::floor(search.base_length / search.cutoff));
    const int n = 40 + 10 * config;
    std::vector<Vec3> x(n);
    // Dense in a thin slab, so that many pairs straddle the periodic boundaries.
    for (auto& p : x)
      p = {search.base_length * gsl_rng_uniform(rng.get()), search.base_length * gsl_rng_uniform(rng.get()),
           3.0 * gsl_rng_uniform(rng.get())};
    PairList list, none;
    search.build(x, none, list);
    auto expected = brute_force(x, search.base_length, search.cutoff);
    ASSERT_GT(expected.size(), 20u);
    auto got = listed(list);
    ASSERT_EQ(got.size(), expected.size()) << "config " << config;
    for (const auto& [key, shift] : expected) {
      ASSERT_EQ(got.count(key), 1u) << key.first << "-" << key.second;
      EXPECT_EQ(got[key].x, shift.x);
      EXPECT_EQ(got[key].y, shift.y);
    }
    // Move everything by less than skin/2, wrap, rebuild: again every pair, and the state of the
    // pairs in both lists is carried over.
    for (std::size_t e = 0; e < list.size(); ++e) {
      list.touch[e] = kTouching;
      list.history[e] = {static_cast<double>(list.owner[e]), static_cast<double>(list.partner[e]), 0.0};
    }
    for (auto& p : x) {
      p.x += 0.09 * (2 * gsl_rng_uniform(rng.get()) - 1);
      p.y += 0.09 * (2 * gsl_rng_uniform(rng.get()) - 1);
      p.z += 0.09 * (2 * gsl_rng_uniform(rng.get()) - 1);
    }
    wrap_periodic(x, search.base_length);
    for (const auto& p : x) {
      ASSERT_GE(p.x, 0.0);
      ASSERT_LT(p.x, search.base_length);
    }
    PairList rebuilt;
    search.build(x, list, rebuilt);
    expected = brute_force(x, search.base_length, search.cutoff);
    got = listed(rebuilt);
    ASSERT_EQ(got.size(), expected.size()) << "config " << config << " after the rebuild";
    for (const auto& [key, shift] : expected) ASSERT_EQ(got.count(key), 1u);
    const auto before = listed(list);
    for (std::size_t e = 0; e < rebuilt.size(); ++e) {
      const bool carried = before.count({rebuilt.owner[e], rebuilt.partner[e]}) == 1;
      EXPECT_EQ(rebuilt.touch[e], carried ? kTouching : kApart);
      if (carried) {
        EXPECT_EQ(rebuilt.history[e].x, rebuilt.owner[e]);
      }
    }
  }
}

}  // namespace
}  // namespace stickslip::bulk

// collision::shared_collision_map: one build per law and settings in a process, shared by threads.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "collision/tables/collision_map.hpp"

namespace stickslip::collision {
namespace {

using contact::ContactKind;

// A law no other test of this process asks the cache for (its own e_n), so the counts are its own.
contact::LsdParameters law_of_this_test(double mu) {
  contact::LsdParameters law;
  law.e_n = 0.8125;
  law.mu = mu;
  return law;
}

TEST(CollisionMapCache, ThreadsAskingForOneLawWaitForOneBuildAndGetTheSameMap) {
  const contact::LsdParameters law = law_of_this_test(0.5);
  const std::size_t before = shared_collision_map_builds();
  std::vector<double> beta(4, 0.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] { beta[t] = shared_collision_map(law, {}, {}).at(ContactKind::pair, 30.0).beta; });
  for (auto& t : threads) t.join();
  EXPECT_EQ(shared_collision_map_builds(), before + 1);
  const CollisionMap built = CollisionMap::build(law, IntegratorSettings{}, IntegratorSettings{});
  for (double b : beta) EXPECT_EQ(b, built.at(ContactKind::pair, 30.0).beta);  // the map build makes, bitwise
  EXPECT_EQ(shared_collision_map(law, {}, {}).provenance(), built.provenance());
  EXPECT_EQ(shared_collision_map_builds(), before + 1);  // asked again: from the cache
}

TEST(CollisionMapCache, AnotherLawOrIntegratorIsAnotherBuild) {
  const std::size_t before = shared_collision_map_builds();
  (void)shared_collision_map(law_of_this_test(1.5), {}, {});
  EXPECT_EQ(shared_collision_map_builds(), before + 1);
  IntegratorSettings verlet;
  verlet.integrator = Integrator::verlet;
  verlet.steps_per_tc = 20;
  MapGrid coarse;
  coarse.max_phase_nodes = 64;
  (void)shared_collision_map(law_of_this_test(1.5), verlet, verlet, coarse);
  EXPECT_EQ(shared_collision_map_builds(), before + 2);
  (void)shared_collision_map(law_of_this_test(1.5), {}, {});
  EXPECT_EQ(shared_collision_map_builds(), before + 2);
}

TEST(CollisionMapCache, ABuildThatThrowsIsNotKept) {
  contact::LsdParameters law = law_of_this_test(0.5);
  law.damping_input = contact::DampingInput::gamma_per_unit_mass;  // the map needs a target e_n
  const std::size_t before = shared_collision_map_builds();
  EXPECT_THROW((void)shared_collision_map(law, {}, {}), contact::ParameterError);
  EXPECT_THROW((void)shared_collision_map(law, {}, {}), contact::ParameterError);
  EXPECT_EQ(shared_collision_map_builds(), before);
}

}  // namespace
}  // namespace stickslip::collision

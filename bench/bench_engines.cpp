// The two engines of the bed side by side on the default scene (1600 spheres, k_n = 1e8):
// simulated time per wall-clock second of the event engine over the soft DEM's at dt = t_c/100
// (the paper's sampling step), and the event engine's collisions and events per second.
//
//   build/release/bench/bench_engines [REPEATS] [SOFT_SPAN] [EVENT_SPAN]     (default 5 0.25 20)
//
// Both beds are first equilibrated from the same initial state (20 time units: the soft DEM at
// t_c/10 as the default scene does, the event engine with the reference map), then REPEATS rounds
// alternate a timed span of each (sampling on: profiles and contact records are taken, as in a
// user's run). Prints every round and the medians; the ratio is of the medians.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bulk/bed/bed.hpp"
#include "bulk/event/event_engine.hpp"
#include "stickslip/version.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stickslip::bulk;
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  const double soft_span = argc > 2 ? std::atof(argv[2]) : 0.25;
  const double event_span = argc > 3 ? std::atof(argv[3]) : 20.0;
  if (repeats < 1 || !(soft_span > 0) || !(event_span > 0)) {
    std::fprintf(stderr, "usage: bench_engines [REPEATS >= 1] [SOFT_SPAN > 0] [EVENT_SPAN > 0]\n");
    return 2;
  }
  const double equilibrate = 20.0, horizon = 1e6;
  Scene soft_scene = default_scene();
  soft_scene.stages = {Stage{"equilibrate", equilibrate, 10.0, false}, Stage{"sample", horizon, 100.0, true}};
  Scene event_scene = soft_scene;
  event_scene.engine = EngineKind::event;

  std::printf("# bench_engines, code_version %s: default scene (N = %ld, k_n = %g, kappa = %g, mu = %g, e_n = %g)\n",
              stickslip::kVersion, soft_scene.particle_count(), soft_scene.law.k_n, soft_scene.law.kappa,
              soft_scene.law.mu, soft_scene.law.e_n);
  Bed soft(soft_scene), event(event_scene);
  auto t0 = std::chrono::steady_clock::now();
  soft.run({}, {}, equilibrate);
  const double soft_equilibration = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  event.run({}, {}, equilibrate);
  const double event_equilibration = seconds_since(t0);
  std::printf("# equilibration, %g time units: soft (t_c/10) %.1f s, event %.3f s\n", equilibrate, soft_equilibration,
              event_equilibration);
  std::printf("round,soft_time_units_per_s,event_time_units_per_s,ratio,event_collisions_per_s,event_events_per_s\n");
  const auto& engine = dynamic_cast<const EventEngine&>(event.engine());
  std::vector<double> soft_rate, event_rate, ratio, collision_rate, event_per_s;
  for (int r = 0; r < repeats; ++r) {
    t0 = std::chrono::steady_clock::now();
    soft.run({}, {}, soft.clock().time + soft_span);
    const double soft_s = seconds_since(t0);
    const long collisions0 = engine.collisions();
    const double events0 = engine.work();
    t0 = std::chrono::steady_clock::now();
    event.run({}, {}, event.clock().time + event_span);
    const double event_s = seconds_since(t0);
    soft_rate.push_back(soft_span / soft_s);
    event_rate.push_back(event_span / event_s);
    ratio.push_back(event_rate.back() / soft_rate.back());
    collision_rate.push_back(static_cast<double>(engine.collisions() - collisions0) / event_s);
    event_per_s.push_back((engine.work() - events0) / event_s);
    std::printf("%d,%.4g,%.4g,%.0f,%.4g,%.4g\n", r + 1, soft_rate.back(), event_rate.back(), ratio.back(),
                collision_rate.back(), event_per_s.back());
    std::fflush(stdout);
  }
  std::printf("median,%.4g,%.4g,%.0f,%.4g,%.4g\n", median(soft_rate), median(event_rate),
              median(event_rate) / median(soft_rate), median(collision_rate), median(event_per_s));
  std::printf(
      "# ratio = (simulated time per wall second, event engine) / (the same, soft DEM at t_c/100); "
      "ratio column per round, median row: ratio of the medians\n");
  return 0;
}

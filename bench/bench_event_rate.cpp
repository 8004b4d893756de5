// The event engine's core on the default scene, unsampled: collisions per wall second and what a
// collision costs in events — the figures of `stickslip bed --set engine=event --set
// stages.1.sample=false --no-plots` (summary.json `collisions_per_second`, `events`,
// `cell_crossings`), without the process around the run (the collision map is built before the clock
// starts, no output is written).
//
//   build/release/bench/bench_event_rate [REPEATS]     (default 5)
//
// Each repeat builds the bed afresh (same seed: the same events every time) and times Bed::run over
// the scene's 20 + 5 time units, as the CLI's wall_seconds does. Prints every repeat and the medians.
// The event counts are a property of the scheme (repeatable); the rates are wall time (noisy on a
// shared machine: compare medians measured side by side).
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

}  // namespace

int main(int argc, char** argv) {
  using namespace stickslip::bulk;
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  if (repeats < 1) {
    std::fprintf(stderr, "usage: bench_event_rate [REPEATS >= 1]\n");
    return 2;
  }
  Scene scene = default_scene();
  scene.engine = EngineKind::event;
  for (Stage& st : scene.stages) st.sample = false;
  std::printf("# bench_event_rate, code_version %s: default scene (N = %ld), event engine, %g time units unsampled\n",
              stickslip::kVersion, scene.particle_count(), scene.total_time());
  std::printf(
      "repeat,collisions,events,events_per_collision,crossings_per_collision,wall_s,collisions_per_s,"
      "events_per_s\n");
  std::vector<double> collision_rate, event_rate;
  for (int r = 0; r < repeats; ++r) {
    Bed bed(scene);
    const auto t0 = std::chrono::steady_clock::now();
    bed.run({}, {});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& engine = dynamic_cast<const EventEngine&>(bed.engine());
    const double collisions = static_cast<double>(engine.collisions()), events = engine.work();
    collision_rate.push_back(collisions / s);
    event_rate.push_back(events / s);
    std::printf("%d,%.0f,%.0f,%.3f,%.3f,%.4f,%.4g,%.4g\n", r + 1, collisions, events, events / collisions,
                static_cast<double>(engine.crossings()) / collisions, s, collision_rate.back(), event_rate.back());
    std::fflush(stdout);
  }
  std::printf("median,,,,,,%.4g,%.4g\n", median(collision_rate), median(event_rate));
  return 0;
}

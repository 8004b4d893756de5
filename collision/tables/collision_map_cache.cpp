// The process's collision maps, one build per law and settings (collision_map.hpp, shared_collision_map).
#include "collision/tables/collision_map.hpp"

#include <atomic>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace stickslip::collision {

namespace {

void append(std::string& key, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a,", v);  // exact: two keys are equal iff every double is
  key += buf;
}

// Every input of CollisionMap::build, in one string.
std::string cache_key(const contact::LsdParameters& law, const IntegratorSettings& pair, const IntegratorSettings& wall,
                      const MapGrid& grid) {
  std::string key;
  for (double v : {law.k_n, law.kappa, law.e_n, law.gamma_n, law.gamma_t_ratio, law.mu, law.mass, law.diameter})
    append(key, v);
  append(key, static_cast<double>(law.damping_input));
  append(key, static_cast<double>(law.end_rule));
  for (const IntegratorSettings* is : {&pair, &wall}) {
    append(key, static_cast<double>(is->integrator));
    for (double v : {is->steps_per_tc, is->phase, is->rtol, is->atol_scale}) append(key, v);
  }
  for (double v : {grid.step_deg, grid.grazing_fraction, grid.grazing_gap_deg, grid.refine_window_deg,
                   grid.refine_step_deg, static_cast<double>(grid.phase_nodes), grid.phase_tolerance,
                   grid.min_phase_width, static_cast<double>(grid.max_phase_nodes)})
    append(key, v);
  return key;
}

struct Entry {
  std::once_flag built;
  std::optional<CollisionMap> map;
};

struct Cache {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<Entry>> entries;
  std::deque<std::string> order;  // insertion order, for dropping the oldest
  std::atomic<std::size_t> builds{0};
};

Cache& cache() {
  static Cache c;
  return c;
}

// The entry of `key`, made (empty) if new; the mutex is held only for the lookup, not the build.
std::shared_ptr<Entry> entry_of(const std::string& key) {
  Cache& c = cache();
  std::lock_guard lock(c.mutex);
  auto& e = c.entries[key];
  if (!e) {
    e = std::make_shared<Entry>();
    c.order.push_back(key);
    if (c.order.size() > kCollisionMapCacheSize) {
      c.entries.erase(c.order.front());  // holders of that entry keep it alive
      c.order.pop_front();
    }
  }
  return e;
}

}  // namespace

CollisionMap shared_collision_map(const contact::LsdParameters& law, const IntegratorSettings& pair,
                                  const IntegratorSettings& wall, const MapGrid& grid) {
  const std::shared_ptr<Entry> e = entry_of(cache_key(law, pair, wall, grid));
  // A throwing build leaves the flag unset: the next caller builds (and throws) again.
  std::call_once(e->built, [&] {
    e->map.emplace(CollisionMap::build(law, pair, wall, grid));
    ++cache().builds;
  });
  return *e->map;
}

std::size_t shared_collision_map_builds() { return cache().builds.load(); }

}  // namespace stickslip::collision

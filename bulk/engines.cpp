#include "bulk/engine.hpp"
#include "bulk/event_engine.hpp"
#include "bulk/sampler.hpp"
#include "bulk/soft_engine.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace stickslip::bulk {

std::unique_ptr<Engine> make_engine(const Scene& scene, const Particles* initial) {
  if (scene.engine == EngineKind::event) return std::make_unique<EventEngine>(scene, initial);
  return std::make_unique<SoftEngine>(scene, initial);
}

void Engine::sample(Sampler& sampler, const RunClock& clock, double z_wall, double u0, double diameter) {
  const Particles& p = particles(clock);
  sampler.add(p.position, p.velocity, p.spin, z_wall, u0, diameter);
}

collision::IntegratorSettings verlet_at_scene_dt(const Scene& scene, double steps_per_tc, contact::ContactKind kind) {
  collision::IntegratorSettings is;
  is.integrator = collision::Integrator::verlet;
  const double tc_kind = contact::timescales(scene.law, kind).contact_duration(scene.law.end_rule);
  is.steps_per_tc = steps_per_tc * tc_kind / scene.contact_time();
  return is;
}

std::uint64_t estimated_memory_bytes(const Scene& scene) {
  const std::uint64_t n = static_cast<std::uint64_t>(scene.particle_count());
  // Per particle: soft — x, v, ω, f, torque, x at the last build, the initial copy (7 × 24 B), wall and
  // top histories, touch flags and records (~60 B), 8 list entries of 61 B and the search scratch;
  // event — the flight record (64 B), the synchronized x, v, ω (72 B), last collision, cell, list
  // link and crossing direction (17 B), the held-back samples (24 B), the event counter (8 B), the
  // crossing slot and tree node (56 B) and an event list (24 B) of ~8 events of 40 B; plus 4 B per cell.
  const std::uint64_t per_particle =
      scene.engine == EngineKind::soft ? 168 + 60 + 8 * 61 * 2 + 24 : 64 + 72 + 17 + 24 + 8 + 56 + 24 + 8 * 40;
  std::uint64_t cells = 0;
  if (scene.engine == EngineKind::event) {
    const EventEngine::CellGrid g = EventEngine::cells_of(scene);
    cells = 4ULL * static_cast<std::uint64_t>(g.columns) * g.columns * g.layers;
  }
  const std::uint64_t records = static_cast<std::uint64_t>(scene.max_contact_records) * sizeof(ContactRecord);
  return 2 * (n * per_particle + cells + records);
}

std::uint64_t available_memory_bytes() {
  std::uint64_t available = UINT64_MAX;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) available = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    available = std::min<std::uint64_t>(available, limit.rlim_cur);
  return available;
}

void require_memory(const Scene& scene, std::uint64_t available) {
  const std::uint64_t need = estimated_memory_bytes(scene);
  if (need <= available) return;
  char text[256];
  std::snprintf(text, sizeof text, "N = Nd^2 L^2 = %ld spheres needing about %.3g GB (engine %s), within the %.3g GB "
                "this process may use", scene.particle_count(), need / 1e9, std::string(to_string(scene.engine)).c_str(),
                available / 1e9);
  throw contact::ParameterError("number_density", scene.number_density, text);
}

}  // namespace stickslip::bulk

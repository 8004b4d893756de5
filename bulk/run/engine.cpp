#include "bulk/run/engine.hpp"

#include "bulk/sampling/sampler.hpp"

namespace stickslip::bulk {

void Engine::sample(Sampler& sampler, const RunClock& clock, double z_wall) {
  const Particles& p = particles(clock);
  sampler.add(p.position, p.velocity, p.spin, z_wall);
}

collision::IntegratorSettings verlet_at_scene_dt(const Scene& scene, double steps_per_tc, contact::ContactKind kind) {
  collision::IntegratorSettings is;
  is.integrator = collision::Integrator::verlet;
  const double tc_kind = contact::timescales(scene.law, kind).contact_duration(scene.law.end_rule);
  is.steps_per_tc = steps_per_tc * tc_kind / scene.contact_time();
  return is;
}

}  // namespace stickslip::bulk

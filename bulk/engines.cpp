#include "bulk/engine.hpp"
#include "bulk/event_engine.hpp"
#include "bulk/soft_engine.hpp"

namespace stickslip::bulk {

std::unique_ptr<Engine> make_engine(const Scene& scene, const Particles* initial) {
  if (scene.engine == EngineKind::event) return std::make_unique<EventEngine>(scene, initial);
  return std::make_unique<SoftEngine>(scene, initial);
}

collision::IntegratorSettings verlet_at_scene_dt(const Scene& scene, double steps_per_tc, contact::ContactKind kind) {
  collision::IntegratorSettings is;
  is.integrator = collision::Integrator::verlet;
  const double tc_kind = contact::timescales(scene.law, kind).contact_duration(scene.law.end_rule);
  is.steps_per_tc = steps_per_tc * tc_kind / scene.contact_time();
  return is;
}

}  // namespace stickslip::bulk

#include "bulk/engine.hpp"
#include "bulk/soft_engine.hpp"

namespace stickslip::bulk {

std::unique_ptr<Engine> make_engine(const Scene& scene, const Particles* initial) {
  if (scene.engine != EngineKind::soft)
    throw contact::ParameterError("engine", std::string(to_string(scene.engine)), "soft (the event engine is not in this build yet)");
  return std::make_unique<SoftEngine>(scene, initial);
}

}  // namespace stickslip::bulk

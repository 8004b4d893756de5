#include "bulk/engine.hpp"
#include "bulk/soft_engine.hpp"

namespace stickslip::bulk {

std::unique_ptr<Engine> make_engine(const Scene& scene, const Particles* initial) {
  return std::make_unique<SoftEngine>(scene, initial);
}

}  // namespace stickslip::bulk

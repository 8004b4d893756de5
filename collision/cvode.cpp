// SUNDIALS CVODE integrator of the impact (see integrators.hpp).
#include <stdexcept>

#include "collision/integrators.hpp"

namespace stickslip::collision {

void integrate_cvode(ImpactResult&) { throw std::runtime_error("the cvode integrator is not built yet"); }

}  // namespace stickslip::collision

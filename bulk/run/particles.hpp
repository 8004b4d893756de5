#pragma once
// The particle state shared by the bed's engines, and its seeded initial condition (one place:
// the soft DEM and the event-driven engine start from the same state for the same seed).
#include <vector>

#include "bulk/scene/scene.hpp"
#include "contact/vec3.hpp"

namespace stickslip::bulk {

// Positions, velocities and spins of N equal spheres (x, y wrapped into [0, L)).
struct Particles {
  std::vector<Vec3> position, velocity, spin;
  int size() const { return static_cast<int>(position.size()); }
};

// The initial state of `scene`: a jittered lattice above the wall's highest position, Gaussian
// velocities of zero mean and rms speed initial_speed·U_0, Gaussian spins of zero mean scaled so
// that KE_T/KE_R = initial_energy_ratio (none when μ = 0). Drawn from GSL's MT19937 seeded with
// scene.seed (gsl_rng_uniform, gsl_ran_gaussian): the same on every platform.
Particles initial_particles(const Scene& scene);

}  // namespace stickslip::bulk

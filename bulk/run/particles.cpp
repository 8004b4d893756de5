#include "bulk/run/particles.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>

namespace stickslip::bulk {

Particles initial_particles(const Scene& scene) {
  const int n = static_cast<int>(scene.particle_count());
  const double L = scene.base_length, d = scene.law.diameter, R = 0.5 * d;
  const int per_row = static_cast<int>(std::floor(L / scene.initial_spacing));
  const double spacing = L / per_row;
  // GSL's MT19937 with gsl_rng_uniform and gsl_ran_gaussian: fully specified algorithms, so the
  // same seed gives the same state with any compiler and standard library (std::*_distribution
  // are implementation-defined).
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> generator(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(generator.get(), static_cast<unsigned long>(scene.seed));
  gsl_rng* rng = generator.get();
  auto jitter = [&](gsl_rng* r) { return gsl_rng_uniform(r) - 0.5; };  // [−1/2, 1/2)
  auto gauss = [&](gsl_rng* r) { return gsl_ran_gaussian(r, 1.0); };
  Particles p;
  p.position.resize(n);
  p.velocity.assign(n, Vec3{});
  p.spin.assign(n, Vec3{});
  const double free_gap = 0.5 * (scene.initial_spacing - d);
  for (int k = 0; k < n; ++k) {
    const int layer = k / (per_row * per_row), in_layer = k % (per_row * per_row);
    const int ix = in_layer % per_row, iy = in_layer / per_row;
    p.position[k] = {(ix + 0.5) * spacing + free_gap * jitter(rng), (iy + 0.5) * spacing + free_gap * jitter(rng),
                     scene.wall_max() + R + free_gap + layer * scene.initial_spacing + free_gap * jitter(rng)};
  }
  const double u0 = scene.velocity_unit();
  Vec3 mean_v, mean_w;
  for (int k = 0; k < n; ++k) {
    p.velocity[k] = {gauss(rng), gauss(rng), gauss(rng)};
    p.spin[k] = {gauss(rng), gauss(rng), gauss(rng)};
    mean_v += p.velocity[k];
    mean_w += p.spin[k];
  }
  mean_v = mean_v / n;
  mean_w = mean_w / n;
  double ke_t = 0, ke_r = 0;
  const double m = scene.law.mass, inertia = contact::kInertiaFactor * m * R * R;
  for (int k = 0; k < n; ++k) {
    if (n > 1) {
      p.velocity[k] -= mean_v;
      p.spin[k] -= mean_w;
    }
    ke_t += 0.5 * m * norm2(p.velocity[k]);
    ke_r += 0.5 * inertia * norm2(p.spin[k]);
  }
  const double target_t = 0.5 * m * n * std::pow(scene.initial_speed * u0, 2);
  const double sv = ke_t > 0 ? std::sqrt(target_t / ke_t) : 0.0;
  const bool rotation = scene.law.mu > 0.0;
  const double sw = rotation && ke_r > 0 ? std::sqrt(target_t / scene.initial_energy_ratio / ke_r) : 0.0;
  for (int k = 0; k < n; ++k) {
    p.velocity[k] *= sv;
    p.spin[k] *= sw;
  }
  return p;
}

}  // namespace stickslip::bulk

// Fixed-step velocity Verlet as DEM codes run it (LAMMPS fix nve/sphere + pair gran/hooke/history):
// half-kick, drift, force with the history update (velocities at the half step), half-kick.
// The first touch falls at fraction `phase` of a step; the contact normal is frozen (impact.hpp).
#include <algorithm>
#include <cmath>

#include "collision/integrators.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::collision {

using contact::ContactKind;

double verlet_min_steps_per_tc(const ImpactSetup& s) {
  const auto ts = contact::timescales(s.law, s.contact);
  const double omega_max = ts.omega_0 * std::max(1.0, s.law.mu > 0 ? ts.omega_t_over_omega_0 : 0.0);
  return ts.contact_duration(s.law.end_rule) * omega_max / 2.0;
}

void validate_verlet_stability(const ImpactSetup& s, const IntegratorSettings& settings) {
  if (settings.integrator != Integrator::verlet) return;
  const double n_min = verlet_min_steps_per_tc(s);
  if (settings.steps_per_tc <= n_min)
    throw contact::ParameterError("steps_per_tc", settings.steps_per_tc,
                                  "> " + std::to_string(n_min) +
                                      " (explicit stability limit of velocity Verlet, omega_max dt < 2)");
}

void integrate_verlet(ImpactResult& r) {
  const ImpactSetup& s = r.setup;
  validate_verlet_stability(s, r.settings);
  const auto c = contact::coefficients(s.law, s.contact);
  const bool pair = s.contact == ContactKind::pair;
  const double m = s.law.mass, R = 0.5 * s.law.diameter;
  const double inv_m = 1.0 / m, inv_I = 1.0 / (contact::kInertiaFactor * m * R * R);
  const double dt = r.nominal_tc / r.settings.steps_per_tc;
  const Vec3 n{1, 0, 0}, k{0, 1, 0};

  contact::with_lsd_law(s.law, [&](auto law) {
    using Law = decltype(law);
    BodyState b = r.pre;
    Vec3 history;
    contact::ContactForce f;  // zero before touch
    double overlap = -r.settings.phase * dt * dot(b.v_i - b.v_j, n);
    double t = -r.settings.phase * dt;
    bool started = false;
    const long max_steps = static_cast<long>(std::ceil(50.0 * r.settings.steps_per_tc)) + 10;
    auto half_kick = [&] {
      b.v_i += (0.5 * dt * inv_m) * f.force_on_i;
      b.omega_i += (0.5 * dt * inv_I) * f.torque_on_i;
      if (pair) {
        b.v_j -= (0.5 * dt * inv_m) * f.force_on_i;
        b.omega_j += (0.5 * dt * inv_I) * f.torque_on_j;
      }
    };
    for (long step = 0; step < max_steps; ++step) {
      half_kick();
      const double overlap_before = overlap;
      overlap += dt * dot(b.v_i - b.v_j, n);
      t += dt;
      ++r.steps;
      contact::ContactState cs{n, overlap, b.v_i - b.v_j, b.omega_i, b.omega_j};
      if (overlap > 0.0 && !(started && Law::contact_ended(c, cs))) {
        started = true;
        f = Law::evaluate(c, cs, history, dt);
        ++r.rhs_evaluations;
        log_phase(r.phases, std::max(0.0, t - dt), t, f.sliding);
        if (f.normal_force < 0.0 && r.repulsive_end == 0.0) r.repulsive_end = t - dt;
        const double slip = dot(contact::contact_kinematics(c, cs).slip_velocity, k);
        if (slip < 0.0 && !r.slip_reversed) {
          r.slip_reversed = true;
          r.slip_reversal_time = t;
        }
      } else if (started) {
        // Contact over: locate the zero of δ (overlap rule) within the step for the duration.
        const double frac = overlap <= 0.0 && overlap_before > 0.0 ? overlap_before / (overlap_before - overlap) : 0.0;
        r.contact_duration = t - dt + frac * dt;
        if (!r.phases.empty()) r.phases.back().t_end = r.contact_duration;
        if (r.repulsive_end == 0.0) r.repulsive_end = r.contact_duration;
        f = {};
        half_kick();
        r.post = b;
        return;
      } else {
        f = {};
      }
      half_kick();
    }
    throw std::runtime_error("verlet impact did not end within 50 contact times");
  });
}

}  // namespace stickslip::collision

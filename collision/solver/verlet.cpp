// Fixed-step velocity Verlet as DEM codes run it (LAMMPS fix nve/sphere + pair gran/hooke/history):
// half-kick, drift, force with the history update (velocities at the half step), half-kick.
// The first touch falls at fraction `phase` of a step; the contact normal is frozen (impact.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "collision/solver/integrators.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::collision {

using contact::ContactKind;

double verlet_max_stable_omega_dt(double damping_ratio) {
  const double z = damping_ratio;
  return 2.0 / (std::sqrt(1.0 + z * z) + z);  // = 2(√(1+ζ²) − ζ), without the cancellation at large ζ
}

double verlet_max_stable_dt(const contact::ContactCoefficients& c) {
  const double omega_n = std::sqrt(c.k_n / c.effective_mass);
  double dt = verlet_max_stable_omega_dt(c.gamma_n / (2.0 * omega_n)) / omega_n;
  if (c.mu > 0.0 && c.k_t > 0.0) {
    const double mobility = (1.0 + contact::kInertiaFactor) / contact::kInertiaFactor;  // m_eff/m_t
    const double omega_t = std::sqrt(c.k_t / c.effective_mass * mobility);
    dt = std::min(dt, verlet_max_stable_omega_dt(c.gamma_t * mobility / (2.0 * omega_t)) / omega_t);
  }
  return dt;
}

double verlet_max_oscillating_omega_dt(double damping_ratio) { return 2.0 * (1.0 - damping_ratio); }

double verlet_normal_steps(const contact::ContactCoefficients& c, double dt) {
  const double h = std::sqrt(c.k_n / c.effective_mass) * dt, g = c.gamma_n * dt;
  const double a = 0.5 * h * h + 0.5 * g;  // 1 − trace/2
  const double b2 = h * h - a * a;         // det − trace²/4
  if (!(b2 > 0.0)) return std::numeric_limits<double>::infinity();
  return std::numbers::pi / std::atan2(std::sqrt(b2), 1.0 - a);
}

double verlet_max_dt(const contact::ContactCoefficients& c) {
  const double omega_n = std::sqrt(c.k_n / c.effective_mass);
  return std::min(verlet_max_stable_dt(c), verlet_max_oscillating_omega_dt(c.gamma_n / (2.0 * omega_n)) / omega_n);
}

double verlet_min_steps_per_tc(const ImpactSetup& s) {
  const auto ts = contact::timescales(s.law, s.contact);
  return ts.contact_duration(s.law.end_rule) / verlet_max_dt(contact::coefficients(s.law, s.contact));
}

void validate_verlet_stability(const ImpactSetup& s, const IntegratorSettings& settings) {
  if (settings.integrator != Integrator::verlet) return;
  const double n_min = verlet_min_steps_per_tc(s);
  if (settings.steps_per_tc <= n_min) {
    const double zeta = contact::timescales(s.law, s.contact).damping_ratio;
    throw contact::ParameterError(
        "steps_per_tc", settings.steps_per_tc,
        "> " + std::to_string(n_min) +
            " (explicit stability limit of velocity Verlet, omega dt < 2(sqrt(1 + zeta^2) - zeta) for the normal and "
            "tangential modes, and the normal mode ends only for omega_0 dt < 2(1 - zeta); e_n = " +
            contact::ParameterError::format(s.law.e_n) + " gives zeta = " + contact::ParameterError::format(zeta) +
            ")");
  }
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
    // The overlap returns to zero after verlet_normal_steps (finite: validated above); sliding
    // does not change the normal mode (frozen normal), so twice that is never reached.
    const double normal_steps = verlet_normal_steps(c, dt);
    const long max_steps =
        static_cast<long>(std::ceil(std::max(50.0 * r.settings.steps_per_tc, 2.0 * normal_steps))) + 10;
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
    throw std::runtime_error("verlet impact did not end within twice its discrete normal duration (" +
                             std::to_string(normal_steps) + " steps)");
  });
}

}  // namespace stickslip::collision

#include "collision/solver/impact.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "collision/solver/integrators.hpp"
#include "collision/solver/outcome.hpp"

namespace stickslip::collision {

using contact::ContactKind;
using contact::ParameterError;

std::string_view to_string(Integrator i) {
  switch (i) {
    case Integrator::reference:
      return "reference";
    case Integrator::cvode_adams:
      return "cvode-adams";
    case Integrator::cvode_bdf:
      return "cvode-bdf";
    case Integrator::verlet:
      return "verlet";
  }
  return "?";
}

Integrator integrator_from_string(std::string_view s) {
  if (s == "reference") return Integrator::reference;
  if (s == "cvode" || s == "cvode-bdf") return Integrator::cvode_bdf;
  if (s == "cvode-adams") return Integrator::cvode_adams;
  if (s == "verlet") return Integrator::verlet;
  throw ParameterError("integrator", std::string(s), "reference | cvode | cvode-bdf | cvode-adams | verlet");
}

std::string_view to_string(Regime r) {
  switch (r) {
    case Regime::gross_sliding:
      return "gross_sliding";
    case Regime::stick_slip:
      return "stick_slip";
    case Regime::sticking:
      return "sticking";
  }
  return "?";
}

Regime regime_from_string(std::string_view s) {
  for (Regime r : {Regime::gross_sliding, Regime::stick_slip, Regime::sticking})
    if (s == to_string(r)) return r;
  throw ParameterError("regime", std::string(s), "gross_sliding | stick_slip | sticking");
}

void validate(const ImpactSetup& s) {
  contact::validate(s.law);
  if (!std::isfinite(s.angle_deg) || s.angle_deg < 0 || s.angle_deg >= 90)
    throw ParameterError("angle", s.angle_deg, "[0, 90) degrees");
  if (!std::isfinite(s.speed) || s.speed <= 0) throw ParameterError("speed", s.speed, "finite, > 0");
  for (const Vec3* w : {&s.spin_i, &s.spin_j})
    if (!isfinite(*w) || !isfinite((1.0 / s.speed) * *w))
      throw ParameterError("spin", "non-finite", "finite components, and finite relative to --speed");
  // The reference solver (also behind every table's regime map and the head-on limit) resolves the
  // fastest of the normal and tangential motions; beyond this it would run for minutes or forever.
  const double samples = reference_samples_per_contact(s);
  if (!(samples <= kMaxReferenceSamples)) {
    const bool damping = s.law.gamma_t_ratio > 0 && reference_samples_per_contact([&] {
                                                      auto u = s;
                                                      u.law.gamma_t_ratio = 0;
                                                      return u;
                                                    }()) <= kMaxReferenceSamples;
    const std::string why = "at most 1e7 reference samples per contact (here " + ParameterError::format(samples) +
                            "): the tangential " + (damping ? "damping" : "stiffness") +
                            " is too large against the normal frequency";
    if (damping) throw ParameterError("gamma_t_ratio", s.law.gamma_t_ratio, why);
    throw ParameterError("kappa", s.law.kappa, why);
  }
}

void validate(const IntegratorSettings& s) {
  if (s.integrator == Integrator::verlet) {
    if (!std::isfinite(s.steps_per_tc) || s.steps_per_tc < 1 || s.steps_per_tc > 1e7)
      throw ParameterError("steps_per_tc", s.steps_per_tc, "[1, 1e7]");
    if (!std::isfinite(s.phase) || s.phase < 0 || s.phase >= 1) throw ParameterError("phase", s.phase, "[0, 1)");
  }
  if (s.integrator == Integrator::cvode_adams || s.integrator == Integrator::cvode_bdf) {
    if (!std::isfinite(s.rtol) || s.rtol < 1e-14 || s.rtol > 1e-1) throw ParameterError("rtol", s.rtol, "[1e-14, 0.1]");
    if (!std::isfinite(s.atol_scale) || s.atol_scale <= 0 || s.atol_scale > 1e-1)
      throw ParameterError("atol_scale", s.atol_scale, "(0, 0.1]");
  }
}

BodyState initial_state(const ImpactSetup& s) {
  const double gamma = s.angle_deg * std::numbers::pi / 180.0;
  const Vec3 n{1, 0, 0}, k{0, 1, 0};
  const double R = 0.5 * s.law.diameter;
  const bool pair = s.contact == ContactKind::pair;
  const Vec3 spin_j = pair ? s.spin_j : Vec3{};
  // Desired contact-point relative velocity G = v_n n̂ + v_s k̂; the translational tangential part
  // makes up what the spins do not: v_t = v_s − (R ω_i + R ω_j) × n̂ (tangential part of it).
  const Vec3 G = s.speed * (std::cos(gamma) * n + std::sin(gamma) * k);
  Vec3 spin_slip = cross(R * s.spin_i + (pair ? R : 0.0) * spin_j, n);
  const Vec3 v_rel = G - spin_slip;
  BodyState b;
  b.omega_i = s.spin_i;
  b.omega_j = spin_j;
  if (pair) {
    b.v_i = 0.5 * v_rel;  // centre-of-mass frame
    b.v_j = -0.5 * v_rel;
  } else {
    b.v_i = v_rel;  // wall at rest
  }
  return b;
}

double walton_beta(double mu, double e_n, double angle_deg) {
  const double gamma = angle_deg * std::numbers::pi / 180.0;
  return -1.0 + 3.5 * mu * (1.0 + e_n) / std::tan(gamma);
}

double sticking_beta(double kappa, double e_n) {
  const double l = std::log(e_n);
  return -std::cos(std::sqrt(3.5 * kappa * (std::numbers::pi * std::numbers::pi + l * l)));
}

void log_phase(std::vector<ContactPhase>& phases, double t0, double t1, bool sliding) {
  if (t1 <= t0 && !phases.empty()) return;  // zero-length: nothing to log
  if (!phases.empty() && phases.back().sliding == sliding) {
    phases.back().t_end = t1;
    return;
  }
  phases.push_back({t0, t1, sliding});
}

Regime classify_regime(const ImpactResult& r) {
  int slides = 0;
  const ContactPhase* slide = nullptr;
  const ContactPhase* last = nullptr;
  for (const auto& p : r.phases) {
    if (p.t_start >= r.repulsive_end && last) break;
    last = &p;
    if (p.sliding) {
      ++slides;
      slide = &p;
    }
  }
  if (slides == 0) return Regime::sticking;
  const bool terminal = last->sliding;
  if (slides == 1 && terminal) {
    const bool after_reversal = r.slip_reversed && slide->t_start >= r.slip_reversal_time;
    if (after_reversal || slide->t_start >= r.max_compression_time) return Regime::sticking;
    if (slide->t_start <= 0.1 * r.repulsive_end) return Regime::gross_sliding;
  }
  return Regime::stick_slip;
}

void measure_outcome(ImpactResult& r) {
  // The solver's frame: n̂ = +x.
  const Outcome o = measure(r.pre, r.post, Vec3{1, 0, 0}, r.setup.contact, r.setup.law.mass, r.setup.law.diameter);
  r.e_n = o.e_n;
  r.beta = o.beta;
  r.energy = o.energy;
}

namespace {
ImpactResult solve_at_reference_scale(const ImpactSetup& setup, const IntegratorSettings& settings);
}

// In the small-overlap limit the impact is scale-free: with times in units of t_c ∝ 1/√k_n and
// velocities in units of |G|, the outcome depends only on κ, μ, ζ, γ_t/γ_n, the end rule and the
// spins d ω/|G|. Every impact is therefore solved at k_n = 1e8, |G| = 1 (the tables' own scale, far
// from overflow and underflow) and its times and velocities are scaled back, so that
// --speed 1e-170 or --kn 1e308 give the β of the defaults instead of −1 or NaN.
ImpactResult solve_impact(const ImpactSetup& setup, const IntegratorSettings& settings) {
  validate(setup);
  validate(settings);
  constexpr double kReferenceKn = 1e8;
  const double time_scale = std::sqrt(kReferenceKn) / std::sqrt(setup.law.k_n);  // t = time_scale · t_ref
  const double v_scale = setup.speed;
  ImpactSetup ref = setup;
  ref.law.k_n = kReferenceKn;
  ref.speed = 1.0;
  ref.spin_i = (1.0 / v_scale) * setup.spin_i;
  ref.spin_j = (1.0 / v_scale) * setup.spin_j;
  ref.law.gamma_n = setup.law.gamma_n * time_scale;  // ζ = γ_n/(2ω_0) unchanged
  if (time_scale == 1.0 && v_scale == 1.0) ref = setup;
  ImpactResult r = solve_at_reference_scale(ref, settings);
  r.setup = setup;
  for (BodyState* b : {&r.pre, &r.post}) {
    b->v_i = v_scale * b->v_i;
    b->v_j = v_scale * b->v_j;
    b->omega_i = v_scale * b->omega_i;
    b->omega_j = v_scale * b->omega_j;
  }
  for (auto& p : r.phases) {
    p.t_start *= time_scale;
    p.t_end *= time_scale;
  }
  for (double* t :
       {&r.contact_duration, &r.nominal_tc, &r.repulsive_end, &r.max_compression_time, &r.slip_reversal_time})
    *t *= time_scale;
  if (!std::isfinite(r.e_n) || !std::isfinite(r.beta))
    throw std::runtime_error("the impact gave a non-finite e_n or beta (a solver failure, please report the command)");
  return r;
}

namespace {
ImpactResult solve_at_reference_scale(const ImpactSetup& setup, const IntegratorSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  ImpactResult r;
  r.setup = setup;
  r.settings = settings;
  r.pre = initial_state(setup);
  const auto ts = contact::timescales(setup.law, setup.contact);
  r.nominal_tc = ts.contact_duration(setup.law.end_rule);
  r.max_compression_time = std::atan2(ts.omega_d, ts.damping_ratio * ts.omega_0) / ts.omega_d;
  switch (settings.integrator) {
    case Integrator::verlet:
      integrate_verlet(r);
      break;
    case Integrator::reference:
      integrate_reference(r);
      break;
    case Integrator::cvode_adams:
    case Integrator::cvode_bdf:
      integrate_cvode(r);
      break;
  }
  r.contact_duration_over_tc = r.contact_duration / r.nominal_tc;
  double sliding = 0;
  for (const auto& p : r.phases)
    if (p.sliding) sliding += p.t_end - p.t_start;
  r.sliding_fraction = r.contact_duration > 0 ? sliding / r.contact_duration : 0.0;
  r.regime = classify_regime(r);
  measure_outcome(r);
  if (setup.angle_deg < kSmallestResolvedAngleDeg && setup.law.mu > 0.0) {
    // Head-on β is 0/0, and below 1e-7° the slide around t* is too short to locate (1e-12° gave
    // 0.99964, 1e-300° gave −1): report the closed-form limit γ → 0+, in which the contact sticks
    // but for an instant at t*. |β(γ) − β₀| = O(tan γ/μ), below 1e-8 for μ ≥ 0.01 here.
    r.beta = beta_small_angle_limit(setup);
    r.beta_limit_angle_deg = kSmallestResolvedAngleDeg;
    r.regime = Regime::sticking;
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}
}  // namespace

}  // namespace stickslip::collision

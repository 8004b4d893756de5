// The one LSD contact evaluator (contact/lsd_law.hpp), tested on its own: integrated with small
// local integrators against the closed forms of docs/model.md, and probed with random states for the
// Coulomb cap, the balance laws and the symmetries every contact law must have.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <type_traits>
#include <vector>

#include "contact/lsd_law.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::contact;
using std::numbers::pi;

using Frictionless = LsdLaw<false, false, EndRule::overlap>;
template <EndRule R>
using Sticky = LsdLaw<true, false, R>;
template <EndRule R>
using Damped = LsdLaw<true, true, R>;

double max_abs(const Vec3& a) { return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}); }

#define EXPECT_VEC_NEAR(a, b, tol)                        \
  do {                                                    \
    const Vec3 va_ = (a), vb_ = (b);                      \
    EXPECT_LE(max_abs(va_ - vb_), (tol)) << #a " vs " #b; \
  } while (0)

#define EXPECT_VEC_EQ(a, b)                  \
  do {                                       \
    const Vec3 va_ = (a), vb_ = (b);         \
    EXPECT_EQ(va_.x, vb_.x) << #a " vs " #b; \
    EXPECT_EQ(va_.y, vb_.y) << #a " vs " #b; \
    EXPECT_EQ(va_.z, vb_.z) << #a " vs " #b; \
  } while (0)

LsdParameters law_parameters(double kappa, double mu, double e_n, EndRule rule, double gamma_t_ratio = 0.0) {
  LsdParameters p;
  p.k_n = 2.0e5;
  p.mass = 1.7;  // not 1, so that a wrong effective mass shows
  p.diameter = 0.9;
  p.kappa = kappa;
  p.mu = mu;
  p.e_n = e_n;
  p.end_rule = rule;
  p.gamma_t_ratio = gamma_t_ratio;
  validate(p);
  return p;
}

// ---- a small integrator of one contact with a frozen normal ----------------------------------
//
// Two spheres (or a sphere and a wall moving at constant velocity), translational and angular
// velocities, the overlap and the tangential history as one state. The evaluator gives the force
// at the state (dt = 0: the history is a state variable whose rate is the slip velocity, valid
// while the Coulomb cap is inactive); classical RK4 integrates it and the end of the contact is
// located by bisection on the length of the last RK4 step.
struct Motion {
  double overlap = 0.0;
  Vec3 v_i, v_j, omega_i, omega_j, history;
};

Motion advanced(const Motion& y, const Motion& rate, double h) {
  return {y.overlap + h * rate.overlap, y.v_i + h * rate.v_i,         y.v_j + h * rate.v_j,
          y.omega_i + h * rate.omega_i, y.omega_j + h * rate.omega_j, y.history + h * rate.history};
}

template <class Law>
struct ContactOde {
  ContactCoefficients c;
  Vec3 normal{1, 0, 0};
  double mass = 1.0, inertia = 1.0;
  bool wall = false;          // j is a wall: infinite mass, does not spin, moves at constant v_j
  bool hold_overlap = false;  // freeze the normal motion (the normal force is balanced externally)

  ContactState state(const Motion& y) const { return {normal, y.overlap, y.v_i - y.v_j, y.omega_i, y.omega_j}; }

  Motion rate(const Motion& y) const {
    const ContactState s = state(y);
    Vec3 history = y.history;
    const ContactForce f = Law::evaluate(c, s, history, 0.0);
    Vec3 force = f.force_on_i;
    if (hold_overlap) force -= dot(force, normal) * normal;
    Motion d;
    d.overlap = hold_overlap ? 0.0 : dot(s.relative_velocity, normal);
    d.v_i = force / mass;
    d.omega_i = f.torque_on_i / inertia;
    if (!wall) {
      d.v_j = -force / mass;
      d.omega_j = f.torque_on_j / inertia;
    }
    d.history = contact_kinematics(c, s).slip_velocity;
    return d;
  }

  Motion step(const Motion& y, double h) const {
    const Motion k1 = rate(y);
    const Motion k2 = rate(advanced(y, k1, 0.5 * h));
    const Motion k3 = rate(advanced(y, k2, 0.5 * h));
    const Motion k4 = rate(advanced(y, k3, h));
    Motion out = y;
    out = advanced(out, k1, h / 6);
    out = advanced(out, k2, h / 3);
    out = advanced(out, k3, h / 3);
    out = advanced(out, k4, h / 6);
    return out;
  }

  // Integrates from y until event(y) turns ≤ 0 (it must be > 0 after the first step); returns the
  // state at the event and its time.
  template <class Event>
  std::pair<Motion, double> until(Motion y, double dt, Event event, long max_steps) const {
    double t = 0.0;
    for (long n = 0; n < max_steps; ++n) {
      const Motion next = step(y, dt);
      if (n > 0 && event(next) <= 0.0) {
        double lo = 0.0, hi = dt;
        for (int i = 0; i < 80 && hi - lo > 0.0; ++i) {
          const double mid = 0.5 * (lo + hi);
          (event(step(y, mid)) > 0.0 ? lo : hi) = mid;
        }
        return {step(y, hi), t + hi};
      }
      y = next;
      t += dt;
    }
    ADD_FAILURE() << "no event within " << max_steps << " steps";
    return {y, t};
  }
};

template <class Law>
ContactOde<Law> make_ode(const LsdParameters& p, ContactKind kind) {
  ContactOde<Law> ode;
  ode.c = coefficients(p, kind);
  ode.mass = p.mass;
  ode.inertia = kInertiaFactor * p.mass * 0.25 * p.diameter * p.diameter;  // I = Î m R²
  ode.wall = kind == ContactKind::wall;
  return ode;
}

// End of contact: δ = 0 (overlap rule) or the unclamped normal force = 0 (force rule).
template <class Law>
auto contact_end_event(const ContactOde<Law>& ode) {
  return [&ode](const Motion& y) {
    if constexpr (Law::end_rule == EndRule::overlap) return y.overlap;
    const double v_n = dot(y.v_i - y.v_j, ode.normal);
    return normal_force<EndRule::overlap>(ode.c, y.overlap, v_n);
  };
}

struct ImpactOutcome {
  double restitution, duration, beta;
};

// One impact at approach speed v_n0 and contact-point slip v_s0 along +y, first touch at t = 0.
// A wall moves at `wall_velocity`; for a pair the motion is in the centre-of-mass frame.
template <class Law>
ImpactOutcome integrate_impact(const LsdParameters& p, ContactKind kind, double steps_per_tc, double v_n0, double v_s0,
                               Vec3 wall_velocity = {}) {
  const ContactOde<Law> ode = make_ode<Law>(p, kind);
  const double t_c = timescales(p, kind).contact_duration(Law::end_rule);
  Motion y;
  const Vec3 relative = v_n0 * ode.normal + Vec3{0, v_s0, 0};
  if (ode.wall) {
    y.v_j = wall_velocity;
    y.v_i = wall_velocity + relative;
  } else {
    y.v_i = 0.5 * relative;
    y.v_j = -0.5 * relative;
  }
  const auto [end, t_end] = ode.until(y, t_c / steps_per_tc, contact_end_event(ode), long(4 * steps_per_tc));
  const ContactState s = ode.state(end);
  const ContactKinematics k = contact_kinematics(ode.c, s);
  return {-k.normal_velocity / v_n0, t_end, v_s0 != 0.0 ? -k.slip_velocity.y / v_s0 : 0.0};
}

// ---- frictionless normal impact ---------------------------------------------------------------

template <EndRule Rule>
void check_frictionless_impact(ContactKind kind, double e_n, Vec3 wall_velocity) {
  using Law = LsdLaw<false, false, Rule>;
  const LsdParameters p = law_parameters(0.75, 0.0, e_n, Rule);
  const ContactTimescales ts = timescales(p, kind);
  const double e_expected = ts.restitution(Rule), t_expected = ts.contact_duration(Rule);
  // dt = t_c/20000: the RK4 truncation error (ω_0 dt)⁴ ~ 1e-15 is below the rounding of the 2·10⁴ steps.
  const ImpactOutcome fine = integrate_impact<Law>(p, kind, 20000, 1.3, 0.4, wall_velocity);
  EXPECT_NEAR(fine.restitution, e_expected, 2e-12);
  EXPECT_NEAR(fine.duration / t_expected, 1.0, 2e-12);
  // Convergence: the error of coarse steps falls as dt⁴ towards the closed form.
  double previous = 0.0;
  for (double n : {20.0, 40.0, 80.0}) {
    const ImpactOutcome r = integrate_impact<Law>(p, kind, n, 1.3, 0.4, wall_velocity);
    const double error = std::abs(r.restitution - e_expected) + std::abs(r.duration / t_expected - 1.0);
    SCOPED_TRACE(testing::Message() << "steps per t_c " << n << " error " << error);
    EXPECT_LT(error, 1e-4);
    if (previous > 0.0) {
      EXPECT_GT(previous / error, 16.0 / 1.6);
      EXPECT_LT(previous / error, 16.0 * 1.6);
    }
    previous = error;
  }
}

TEST(FrictionlessImpact, OverlapRuleGivesTargetRestitutionAndDuration) {
  for (double e : {0.3, 0.85, 0.95, 1.0}) {
    SCOPED_TRACE(testing::Message() << "e_n " << e);
    check_frictionless_impact<EndRule::overlap>(ContactKind::pair, e, {});
    check_frictionless_impact<EndRule::overlap>(ContactKind::wall, e, {0.3, -0.7, 0.2});
  }
}

TEST(FrictionlessImpact, ForceRuleGivesShiftedRestitutionAndEarlierEnd) {
  for (double e : {0.3, 0.85, 0.95}) {
    SCOPED_TRACE(testing::Message() << "e_n " << e);
    check_frictionless_impact<EndRule::force>(ContactKind::pair, e, {});
    check_frictionless_impact<EndRule::force>(ContactKind::wall, e, {-0.5, 0.0, 1.1});
  }
  // docs/model.md#contact-end-rules: nominal 0.85 → 0.854558 (worked example).
  const LsdParameters p = law_parameters(0.75, 0.0, 0.85, EndRule::force);
  const auto r = integrate_impact<LsdLaw<false, false, EndRule::force>>(p, ContactKind::pair, 20000, 1.0, 0.0);
  EXPECT_NEAR(r.restitution, 0.854558, 5e-7);
}

TEST(FrictionlessImpact, SmoothSphereKeepsItsSlip) {
  const LsdParameters p = law_parameters(0.75, 0.0, 0.85, EndRule::overlap);
  const auto r = integrate_impact<Frictionless>(p, ContactKind::pair, 2000, 1.0, 0.7);
  EXPECT_EQ(r.beta, -1.0);  // no tangential force at all: the slip is unchanged
}

// ---- tangential dynamics in full stick ---------------------------------------------------------

// The slip oscillates at ω_t = √(7κ/2) ω_0 (tangential effective mass m_eff Î/(1+Î)).
// Normal overlap held fixed, e_n = 1, μ so large the cap never acts; the period is measured from
// successive downward zero crossings of the slip, located to RK4 accuracy.
TEST(FullStick, SlipOscillatesAtTangentialFrequency) {
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    for (double kappa : {2.0 / 7.0, 0.5, 0.75, 1.2}) {
      SCOPED_TRACE(testing::Message() << to_string(kind) << " kappa " << kappa);
      const LsdParameters p = law_parameters(kappa, 1e12, 1.0, EndRule::overlap);
      ContactOde<Sticky<EndRule::overlap>> ode = make_ode<Sticky<EndRule::overlap>>(p, kind);
      ode.hold_overlap = true;
      const double m_eff = kind == ContactKind::pair ? 0.5 * p.mass : p.mass;
      const double omega_t = std::sqrt(3.5 * kappa * p.k_n / m_eff);
      const double period = 2 * pi / omega_t;
      Motion y;
      y.overlap = 1e-4 * p.diameter;
      y.v_i = {0, 0.8, -0.3};  // slip along y and z; a wall is at rest
      if (!ode.wall) y.v_j = {0, -0.2, 0.1};
      y.omega_i = {0.4, 0.0, 0.0};  // spin about the normal does not enter the slip
      const Vec3 slip_0 = contact_kinematics(ode.c, ode.state(y)).slip_velocity;
      auto slip_y = [&](const Motion& m) { return contact_kinematics(ode.c, ode.state(m)).slip_velocity.y; };
      // v_s(t) = v_s0 cos ω_t t: first downward crossing at T/4, then one every period.
      const double dt = period / 2000;
      double t = 0.0;
      std::vector<double> crossings;
      for (int n = 0; n < 5; ++n) {
        auto [at, dt_event] = ode.until(y, dt, slip_y, 4000);
        t += dt_event;
        crossings.push_back(t);
        y = at;
        // On to the next maximum, three quarters of a period later (past the upward crossing).
        for (int k = 0; k < 1500; ++k) y = ode.step(y, dt);
        t += 1500 * dt;
      }
      EXPECT_NEAR(crossings[0] / period, 0.25, 1e-11);
      for (size_t n = 1; n < crossings.size(); ++n) EXPECT_NEAR((crossings[n] - crossings[n - 1]) / period, 1.0, 1e-11);
      // The direction of the slip is kept and, with e_n = 1 and γ_t = 0, its amplitude:
      // v_s = v_s0 cos(ω_t t) throughout.
      const Vec3 slip_end = contact_kinematics(ode.c, ode.state(y)).slip_velocity;
      const double phase = omega_t * t;
      EXPECT_VEC_NEAR(slip_end, std::cos(phase) * slip_0, 1e-9);
      EXPECT_NEAR(dot(slip_end, ode.normal), 0.0, 1e-15);
    }
  }
}

// The same oscillation with the history advanced by the evaluator itself (dt > 0), in the
// velocity-Verlet arrangement DEM codes use (collision/solver/verlet.cpp): half kick, history += v_s dt,
// force, half kick. For a harmonic oscillator that scheme is Störmer–Verlet, whose frequency is
// exactly (2/dt) asin(ω_t dt/2); the measured period must match that, not just ω_t to O(dt²).
TEST(FullStick, EvaluatorHistoryUpdateIsStormerVerlet) {
  const double kappa = 0.75;
  const LsdParameters p = law_parameters(kappa, 1e12, 1.0, EndRule::overlap);
  const ContactCoefficients c = coefficients(p, ContactKind::wall);
  const double inertia = kInertiaFactor * p.mass * 0.25 * p.diameter * p.diameter;
  const double omega_t = std::sqrt(3.5 * kappa) * timescales(p, ContactKind::wall).omega_0;
  const double dt = (2 * pi / omega_t) / 60;
  const double discrete_period = 2 * pi / ((2 / dt) * std::asin(omega_t * dt / 2));
  const Vec3 n{0, 0, -1};  // wall below
  Vec3 v{0.6, 0, 0}, omega, history;
  ContactForce f;
  auto state = [&] { return ContactState{n, 1e-4, v, omega, {}}; };
  auto half_kick = [&] {
    Vec3 tangential = f.force_on_i - dot(f.force_on_i, n) * n;  // normal motion held fixed
    v += (0.5 * dt / p.mass) * tangential;
    omega += (0.5 * dt / inertia) * f.torque_on_i;
  };
  // Zero crossings of the history along x: the Störmer–Verlet samples lie exactly on ξ ∝ sin Ωt,
  // and a linear fit between samples misplaces a zero by O((Ω dt)³/24)/Ω, so the period over
  // five periods is good to ~3e-6 at 60 steps per period.
  std::vector<double> crossings;
  double previous = 0.0;
  for (int step = 1; step <= 60 * 6; ++step) {
    half_kick();
    f = Sticky<EndRule::overlap>::evaluate(c, state(), history, dt);
    half_kick();
    if (step > 1 && (previous > 0) != (history.x > 0))
      crossings.push_back((step - 1 + previous / (previous - history.x)) * dt);
    previous = history.x;
  }
  ASSERT_GE(crossings.size(), 10u);
  const double measured = 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  EXPECT_NEAR(measured / discrete_period, 1.0, 5e-6);
  EXPECT_GT(std::abs(measured / (2 * pi / omega_t) - 1.0), 1e-4);  // O(dt²) shift is resolved
}

// The uncapped spring: β = −cos(ω_t t_c) = −cos(√((7κ/2)(π² + ln² e_n))) (overlap rule). At μ = 1e12 no
// step falls where the cap binds around t*, so the history is never reset (docs/model.md#full-sticking).
TEST(FullStick, ImpactRestitutionBetaClosedForm) {
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    for (auto [kappa, e] : {std::pair{2.0 / 7.0, 0.95}, {0.75, 0.95}, {0.75, 0.6}, {1.0, 1.0}}) {
      SCOPED_TRACE(testing::Message() << to_string(kind) << " kappa " << kappa << " e_n " << e);
      const LsdParameters p = law_parameters(kappa, 1e12, e, EndRule::overlap);
      const auto r = integrate_impact<Sticky<EndRule::overlap>>(p, kind, 20000, 1.0, 0.5);
      const double l = std::log(e);
      EXPECT_NEAR(r.restitution, e, 2e-12);
      EXPECT_NEAR(r.beta, -std::cos(std::sqrt(3.5 * kappa * (pi * pi + l * l))), 2e-11);
    }
  }
  // The textbook values of docs/model.md#full-sticking.
  const auto beta = [](double kappa) {
    const LsdParameters p = law_parameters(kappa, 1e12, 0.95, EndRule::overlap);
    return integrate_impact<Sticky<EndRule::overlap>>(p, ContactKind::pair, 20000, 1.0, 0.5).beta;
  };
  EXPECT_GT(beta(2.0 / 7.0), 0.99);
  EXPECT_NEAR(beta(0.75), -0.37, 0.005);
}

// ---- random states ----------------------------------------------------------------------------

struct RandomContact {
  ContactState state;
  Vec3 history;
  double dt;
};

Vec3 gaussian_vector(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return {g(rng), g(rng), g(rng)};
}

// Overlaps 1e-5..1e-3 d, normal velocities O(1) approaching and separating (F_n < 0 under the
// overlap rule), tangential and angular velocities 1e-3..1 (slow contacts stick), histories from
// zero to twice the cap (a mix of stick and slide), not quite in the current tangent plane (the
// normal turned since the last step).
RandomContact random_contact(std::mt19937_64& rng, const LsdParameters& p, const ContactCoefficients& c) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomContact r;
  Vec3 n = gaussian_vector(rng, 1.0);
  r.state.normal = n / norm(n);
  r.state.overlap = p.diameter * std::pow(10.0, -5.0 + 2.0 * u(rng));
  const double tangential_speed = std::pow(10.0, -3.0 + 3.0 * u(rng));
  r.state.relative_velocity = gaussian_vector(rng, tangential_speed);
  r.state.relative_velocity += std::normal_distribution<double>(0.0, 1.0)(rng) * r.state.normal;
  r.state.omega_i = gaussian_vector(rng, 2.0 * tangential_speed / p.diameter);
  r.state.omega_j = c.radius_j > 0.0 ? gaussian_vector(rng, 2.0 * tangential_speed / p.diameter) : Vec3{};
  Vec3 tangent = gaussian_vector(rng, 1.0);
  tangent -= dot(tangent, r.state.normal) * r.state.normal;
  tangent += 0.05 * gaussian_vector(rng, 1.0);
  const double spring_at_cap = c.mu * c.k_n * r.state.overlap / c.k_t;
  r.history = (2.0 * u(rng) * spring_at_cap / norm(tangent)) * tangent;
  r.dt = timescales(p, ContactKind::pair).contact_duration_overlap / (20 + 200 * u(rng));
  return r;
}

// Size of the terms summed into the slip velocity and into the force: rounding errors are a few
// ulps of these, not of the (possibly much smaller) results.
double slip_terms(const ContactCoefficients& c, const ContactState& s) {
  return norm(s.relative_velocity) + c.radius_i * norm(s.omega_i) + c.radius_j * norm(s.omega_j);
}
double force_terms(const ContactCoefficients& c, const RandomContact& rc) {
  const double slip = slip_terms(c, rc.state);
  return c.k_n * rc.state.overlap + c.effective_mass * c.gamma_n * norm(rc.state.relative_velocity) +
         c.k_t * (norm(rc.history) + rc.dt * slip) + c.effective_mass * c.gamma_t * slip;
}

// The slip velocity written out independently of contact_kinematics.
Vec3 slip_of(const ContactCoefficients& c, const ContactState& s) {
  const Vec3& n = s.normal;
  return s.relative_velocity - dot(s.relative_velocity, n) * n + c.radius_i * cross(s.omega_i, n) +
         c.radius_j * cross(s.omega_j, n);
}

// The advanced history and the trial (uncapped) force, written out independently of the law.
template <class Law>
std::pair<Vec3, Vec3> independent_trial(const ContactCoefficients& c, const RandomContact& rc) {
  const ContactState& s = rc.state;
  const Vec3 slip = slip_of(c, s);
  Vec3 advanced = rc.history + rc.dt * slip;
  advanced -= dot(advanced, s.normal) * s.normal;
  const Vec3 damper = Law::tangential_damping ? (c.effective_mass * c.gamma_t) * slip : Vec3{};
  return {advanced, -c.k_t * advanced - damper};
}

struct CapCounts {
  int sliding = 0, sticking = 0, attractive = 0;
};

template <class Law>
CapCounts check_coulomb_cap(ContactKind kind, std::uint64_t seed) {
  const LsdParameters p = law_parameters(0.75, 0.4, 0.7, Law::end_rule, Law::tangential_damping ? 0.8 : 0.0);
  const ContactCoefficients c = coefficients(p, kind);
  std::mt19937_64 rng(seed);
  CapCounts counts;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int sample = 0; sample < 20000; ++sample) {
    const RandomContact rc = random_contact(rng, p, c);
    const ContactState& s = rc.state;
    const Vec3 slip = slip_of(c, s);
    const double v_n = dot(s.relative_velocity, s.normal);
    Vec3 history = rc.history;
    const ContactForce f = Law::evaluate(c, s, history, rc.dt);

    // Normal force: the signed spring + dashpot; the force rule clamps it at zero.
    const double f_n = c.k_n * s.overlap + c.effective_mass * c.gamma_n * v_n;
    const double f_n_expected = Law::end_rule == EndRule::force ? std::max(f_n, 0.0) : f_n;
    EXPECT_NEAR(f.normal_force, f_n_expected, 8 * eps * (c.k_n * s.overlap + std::abs(f_n - c.k_n * s.overlap)));
    if (f.normal_force < 0.0) ++counts.attractive;

    const auto [advanced, trial] = independent_trial<Law>(c, rc);
    const Vec3 damper = Law::tangential_damping ? (c.effective_mass * c.gamma_t) * slip : Vec3{};
    const double cap = c.mu * std::abs(f.normal_force);
    // Magnitude of the terms that round: a few ulps of it is the honest tolerance.
    const double scale = force_terms(c, rc);

    EXPECT_LE(norm(f.tangential_force), cap * (1.0 + 1e-12));
    // Whatever the branch, the stored history reproduces the force: −k_t ξ − m_eff γ_t v_s = F_t,
    // and it lies in the current tangent plane.
    EXPECT_LE(norm(-c.k_t * history - damper - f.tangential_force), 16 * eps * scale);
    EXPECT_LE(std::abs(dot(history, s.normal)), 16 * eps * scale / c.k_t);
    EXPECT_LE(std::abs(dot(f.tangential_force, s.normal)), 16 * eps * scale);
    EXPECT_VEC_NEAR(f.force_on_i, -f.normal_force * s.normal + f.tangential_force, 8 * eps * (std::abs(f_n) + scale));
    if (norm(trial) > cap * (1.0 + 1e-12)) {
      ++counts.sliding;
      EXPECT_TRUE(f.sliding);
      EXPECT_NEAR(norm(f.tangential_force), cap, 1e-14 * cap);
      // On the cap, along the trial force.
      if (cap > 0.0) EXPECT_VEC_NEAR(f.tangential_force, (cap / norm(trial)) * trial, 16 * eps * scale);
    } else if (norm(trial) < cap * (1.0 - 1e-12)) {
      ++counts.sticking;
      EXPECT_FALSE(f.sliding);
      EXPECT_VEC_NEAR(history, advanced, 8 * eps * (norm(rc.history) + rc.dt * slip_terms(c, s)));
      EXPECT_VEC_NEAR(f.tangential_force, trial, 16 * eps * scale);
    }
  }
  return counts;
}

TEST(CoulombCap, NeverExceededAndHistoryReproducesCappedForce) {
  const auto expect_mix = [](CapCounts n, bool attractive) {
    EXPECT_GT(n.sliding, 2000);
    EXPECT_GT(n.sticking, 2000);
    if (attractive)
      EXPECT_GT(n.attractive, 1000);  // the overlap rule's F_n < 0 states are probed
    else
      EXPECT_EQ(n.attractive, 0);
  };
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    SCOPED_TRACE(to_string(kind));
    expect_mix(check_coulomb_cap<Sticky<EndRule::overlap>>(kind, 11), true);
    expect_mix(check_coulomb_cap<Sticky<EndRule::force>>(kind, 12), false);
    expect_mix(check_coulomb_cap<Damped<EndRule::overlap>>(kind, 13), true);
    expect_mix(check_coulomb_cap<Damped<EndRule::force>>(kind, 14), false);
  }
}

// Overlap rule near the end of a contact: F_n < 0, and LAMMPS still caps friction with |F_n|.
TEST(CoulombCap, OverlapRuleUsesMagnitudeOfAttractiveNormalForce) {
  const LsdParameters p = law_parameters(0.75, 0.4, 0.7, EndRule::overlap);
  const ContactCoefficients c = coefficients(p, ContactKind::pair);
  const double overlap = 1e-5;
  const double v_n = -3.0 * c.k_n * overlap / (c.effective_mass * c.gamma_n);  // separating fast
  const ContactState s{{1, 0, 0}, overlap, {v_n, 0.0, 0.0}, {}, {}};
  const Vec3 start{0, 0.0, 1e-3};  // a loaded spring, far beyond the cap
  Vec3 history = start;
  const ContactForce f = Sticky<EndRule::overlap>::evaluate(c, s, history, 0.0);
  ASSERT_LT(f.normal_force, 0.0);
  EXPECT_NEAR(f.normal_force, -2.0 * c.k_n * overlap, 1e-12 * c.k_n * overlap);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(norm(f.tangential_force), -c.mu * f.normal_force, 1e-14 * c.k_n * overlap);
  EXPECT_LT(f.tangential_force.z, 0.0);  // still opposing the spring's stretch
  EXPECT_NEAR(history.z, c.mu * 2.0 * c.k_n * overlap / c.k_t, 1e-15);
  // The force rule clamps F_n at zero, so there is no friction and the history is wiped (γ_t = 0).
  const ContactCoefficients cf = coefficients(law_parameters(0.75, 0.4, 0.7, EndRule::force), ContactKind::pair);
  history = start;
  const ContactForce g = Sticky<EndRule::force>::evaluate(cf, s, history, 0.0);
  EXPECT_EQ(g.normal_force, 0.0);
  EXPECT_TRUE(g.sliding);
  EXPECT_VEC_EQ(g.tangential_force, Vec3{});
  EXPECT_VEC_EQ(g.force_on_i, Vec3{});
  EXPECT_VEC_EQ(history, Vec3{});
  EXPECT_TRUE(Sticky<EndRule::force>::contact_ended(cf, s));
  EXPECT_FALSE(Sticky<EndRule::overlap>::contact_ended(c, s));
}

// ---- balance laws and symmetries ---------------------------------------------------------------

// Force on j is −force_on_i, applied at the contact point between the centres; total angular
// momentum is conserved: r_i×F_i + r_j×F_j + τ_i + τ_j = 0 about any origin.
template <class Law>
void check_angular_momentum(const ContactCoefficients& c, const LsdParameters& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomContact rc = random_contact(rng, p, c);
    Vec3 history = rc.history;
    const ContactForce f = Law::evaluate(c, rc.state, history, rc.dt);
    const Vec3 contact_point = gaussian_vector(rng, 3.0);
    const Vec3 r_i = contact_point - c.radius_i * rc.state.normal;
    const Vec3 r_j = contact_point + c.radius_j * rc.state.normal;
    const Vec3 force_on_j = -f.force_on_i;
    const Vec3 total = cross(r_i, f.force_on_i) + cross(r_j, force_on_j) + f.torque_on_i + f.torque_on_j;
    const double scale = (norm(contact_point) + c.radius_i + c.radius_j) * force_terms(c, rc);
    EXPECT_LE(norm(total), 32 * eps * scale);
    // Each torque is the lever arm of its own sphere: τ_i = (R_i n̂) × F_t, τ_j = (−R_j n̂) × (−F_t).
    EXPECT_VEC_NEAR(f.torque_on_i, cross(c.radius_i * rc.state.normal, f.tangential_force), 4 * eps * scale);
    EXPECT_VEC_NEAR(f.torque_on_j, cross(-c.radius_j * rc.state.normal, -f.tangential_force), 4 * eps * scale);
  }
}

TEST(BalanceLaws, AngularMomentumAboutAnyOriginIsConserved) {
  const LsdParameters p = law_parameters(0.75, 0.4, 0.7, EndRule::overlap, 0.5);
  check_angular_momentum<Damped<EndRule::overlap>>(coefficients(p, ContactKind::pair), p, 21);
  check_angular_momentum<Damped<EndRule::overlap>>(coefficients(p, ContactKind::wall), p, 22);
  check_angular_momentum<Sticky<EndRule::force>>(coefficients(p, ContactKind::pair), p, 23);
  ContactCoefficients unequal = coefficients(p, ContactKind::pair);  // the law takes any radii
  unequal.radius_i = 0.3;
  unequal.radius_j = 0.75;
  check_angular_momentum<Damped<EndRule::overlap>>(unequal, p, 24);
  // Equal spheres: the same torque on both (docs/model.md#torques).
  Vec3 history{0, 1e-6, 0};
  const ContactState s{{1, 0, 0}, 1e-4, {0.1, 0.2, -0.3}, {0.5, 0, 1}, {0, -2, 0}};
  const ContactForce f = Damped<EndRule::overlap>::evaluate(coefficients(p, ContactKind::pair), s, history, 1e-5);
  EXPECT_VEC_EQ(f.torque_on_i, f.torque_on_j);
  EXPECT_GT(norm(f.torque_on_i), 0.0);
}

// A uniform velocity added to both bodies changes nothing: the law sees only v_ij. The velocities
// are multiples of 2⁻³⁰ below 2⁵, so the sums are exact and the forces must agree bit for bit.
TEST(Symmetry, GalileanInvariance) {
  const LsdParameters p = law_parameters(0.75, 0.4, 0.7, EndRule::overlap, 0.5);
  const ContactCoefficients c = coefficients(p, ContactKind::pair);
  std::mt19937_64 rng(31);
  auto dyadic = [&](double scale) {
    const Vec3 g = gaussian_vector(rng, scale);
    const double q = std::ldexp(1.0, 30);
    return Vec3{std::round(g.x * q) / q, std::round(g.y * q) / q, std::round(g.z * q) / q};
  };
  for (int trial = 0; trial < 500; ++trial) {
    const RandomContact rc = random_contact(rng, p, c);
    const Vec3 v_i = dyadic(1.0), v_j = dyadic(1.0), boost = dyadic(5.0);
    ContactState a = rc.state, b = rc.state;
    a.relative_velocity = v_i - v_j;
    b.relative_velocity = (v_i + boost) - (v_j + boost);
    Vec3 ha = rc.history, hb = rc.history;
    const ContactForce fa = Damped<EndRule::overlap>::evaluate(c, a, ha, rc.dt);
    const ContactForce fb = Damped<EndRule::overlap>::evaluate(c, b, hb, rc.dt);
    EXPECT_VEC_EQ(fa.force_on_i, fb.force_on_i);
    EXPECT_VEC_EQ(fa.torque_on_i, fb.torque_on_i);
    EXPECT_VEC_EQ(ha, hb);
  }
}

struct Rotation {
  double m[3][3];
  Vec3 operator()(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
};

Rotation random_rotation(std::mt19937_64& rng) {  // Rodrigues' formula about a random axis
  Vec3 a = gaussian_vector(rng, 1.0);
  a = a / norm(a);
  const double t = std::uniform_real_distribution<double>(0.0, 2 * pi)(rng);
  const double c = std::cos(t), s = std::sin(t), C = 1 - c;
  return {{{c + a.x * a.x * C, a.x * a.y * C - a.z * s, a.x * a.z * C + a.y * s},
           {a.y * a.x * C + a.z * s, c + a.y * a.y * C, a.y * a.z * C - a.x * s},
           {a.z * a.x * C - a.y * s, a.z * a.y * C + a.x * s, c + a.z * a.z * C}}};
}

template <class Law>
void check_rotation(ContactKind kind, std::uint64_t seed) {
  const LsdParameters p = law_parameters(0.75, 0.4, 0.7, Law::end_rule, Law::tangential_damping ? 0.5 : 0.0);
  const ContactCoefficients c = coefficients(p, kind);
  std::mt19937_64 rng(seed);
  constexpr double tol = 1e-13;  // relative: a rotation costs a few roundings per component
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomContact rc = random_contact(rng, p, c);
    const Rotation q = random_rotation(rng);
    ContactState turned{q(rc.state.normal), rc.state.overlap, q(rc.state.relative_velocity), q(rc.state.omega_i),
                        q(rc.state.omega_j)};
    Vec3 h = rc.history, h_turned = q(rc.history);
    const ContactForce f = Law::evaluate(c, rc.state, h, rc.dt);
    const ContactForce g = Law::evaluate(c, turned, h_turned, rc.dt);
    // Skip states within rounding of the stick/slide boundary, where the branch may differ.
    const double cap = c.mu * std::abs(f.normal_force);
    if (Law::friction && std::abs(norm(independent_trial<Law>(c, rc).second) - cap) < 1e-9 * cap) continue;
    ++checked;
    const double scale = force_terms(c, rc);
    EXPECT_EQ(f.sliding, g.sliding);
    EXPECT_NEAR(g.normal_force, f.normal_force, tol * scale);
    EXPECT_VEC_NEAR(g.force_on_i, q(f.force_on_i), tol * scale);
    EXPECT_VEC_NEAR(g.torque_on_i, q(f.torque_on_i), tol * scale * c.radius_i);
    EXPECT_VEC_NEAR(g.torque_on_j, q(f.torque_on_j), tol * scale * c.radius_i);
    EXPECT_VEC_NEAR(h_turned, q(h), tol * scale / c.k_t);
  }
  EXPECT_GT(checked, 1900);
}

TEST(Symmetry, RotatingTheConfigurationRotatesTheForce) {
  check_rotation<Damped<EndRule::overlap>>(ContactKind::pair, 41);
  check_rotation<Sticky<EndRule::force>>(ContactKind::pair, 42);
  check_rotation<Damped<EndRule::force>>(ContactKind::wall, 43);
  check_rotation<Frictionless>(ContactKind::pair, 44);
}

// Swapping the labels i ↔ j: n̂ → −n̂, v_ij → −v_ij, ω_i ↔ ω_j (and R_i ↔ R_j), ξ → −ξ. The
// evaluator must mirror its result exactly: negation and the commutation of a sum are exact in
// IEEE arithmetic, so any difference at all is a convention error.
template <class Law>
void check_swap(ContactCoefficients c, const LsdParameters& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ContactCoefficients swapped = c;
  std::swap(swapped.radius_i, swapped.radius_j);
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomContact rc = random_contact(rng, p, c);
    const ContactState& s = rc.state;
    const ContactState mirror{-s.normal, s.overlap, -s.relative_velocity, s.omega_j, s.omega_i};
    Vec3 h = rc.history, h_mirror = -rc.history;
    const ContactForce f = Law::evaluate(c, s, h, rc.dt);
    const ContactForce g = Law::evaluate(swapped, mirror, h_mirror, rc.dt);
    EXPECT_EQ(g.normal_force, f.normal_force);
    EXPECT_EQ(g.sliding, f.sliding);
    EXPECT_VEC_EQ(g.force_on_i, -f.force_on_i);  // the force on the new i is the force on the old j
    EXPECT_VEC_EQ(g.tangential_force, -f.tangential_force);
    EXPECT_VEC_EQ(g.torque_on_i, f.torque_on_j);
    EXPECT_VEC_EQ(g.torque_on_j, f.torque_on_i);
    EXPECT_VEC_EQ(h_mirror, -h);
  }
}

TEST(Symmetry, SwappingTheBodiesMirrorsTheResult) {
  const LsdParameters p = law_parameters(0.75, 0.4, 0.7, EndRule::overlap, 0.5);
  const ContactCoefficients pair = coefficients(p, ContactKind::pair);
  check_swap<Damped<EndRule::overlap>>(pair, p, 51);
  check_swap<Sticky<EndRule::overlap>>(pair, p, 52);
  check_swap<Damped<EndRule::force>>(pair, p, 53);
  ContactCoefficients unequal = pair;
  unequal.radius_i = 0.3;
  unequal.radius_j = 0.75;
  check_swap<Damped<EndRule::overlap>>(unequal, p, 54);
}

// ---- energy ------------------------------------------------------------------------------------

// e_n = 1, μ = 0: the contact is a linear spring, so the kinetic energy after a whole impact must
// equal the one before. Fixed-step velocity Verlet (as in collision/solver/verlet.cpp) does not conserve
// the energy E = KE + ½k_nδ² during the contact but, for a linear spring, exactly conserves the
// modified energy E_h = KE + ½k_nδ²(1 − (ω_0 dt/2)²); E and E_h differ by at most (ω_0 dt)²/4 of
// E, and coincide at δ = 0. So the only error left after the impact comes from the two steps that
// straddle the kink of the force at δ = 0 (continuous force, jump in stiffness): O((ω_0 dt)³),
// measured ≈ 0.1 (ω_0 dt)³ at the worst touch phase (zero at phase ½). Tolerances:
//   final |ΔKE|/KE ≤ 0.2 (ω_0 dt)³;  |E/E_0 − 1| ≤ (ω_0 dt)²/4 (1 + ω_0 dt) in contact;
//   E_h constant to 1e-13 between the entry and exit steps (rounding only).
struct VerletEnergy {
  double final_error = 0.0, worst_in_contact = 0.0, modified_drift = 0.0;
};

VerletEnergy verlet_energy(const LsdParameters& p, ContactKind kind, double steps_per_tc, double phase) {
  const ContactCoefficients c = coefficients(p, kind);
  const bool wall = kind == ContactKind::wall;
  const double w_dt = timescales(p, kind).omega_0 * timescales(p, kind).contact_duration_overlap / steps_per_tc;
  const double dt = timescales(p, kind).contact_duration_overlap / steps_per_tc;
  const Vec3 n = Vec3{1, 2, 2} / 3.0;
  Vec3 v_i = 0.9 * n + Vec3{0.4, -0.2, 0}, v_j = wall ? Vec3{} : -0.6 * n + Vec3{0, 0.3, 0.1};
  const auto kinetic = [&] { return 0.5 * p.mass * (norm2(v_i) + (wall ? 0.0 : norm2(v_j))); };
  const double before = kinetic();
  double overlap = -phase * dt * dot(v_i - v_j, n);
  Vec3 force;
  Vec3 history;
  bool touched = false;
  double modified_start = 0.0;
  VerletEnergy out;
  for (long step = 0; step < long(10 * steps_per_tc); ++step) {
    const bool in_contact_before = overlap > 0.0;
    v_i += (0.5 * dt / p.mass) * force;
    if (!wall) v_j -= (0.5 * dt / p.mass) * force;
    overlap += dt * dot(v_i - v_j, n);
    force = {};
    if (overlap > 0.0) {
      touched = true;
      force = Frictionless::evaluate(c, {n, overlap, v_i - v_j, {}, {}}, history, dt).force_on_i;
    }
    v_i += (0.5 * dt / p.mass) * force;
    if (!wall) v_j -= (0.5 * dt / p.mass) * force;
    const double potential = overlap > 0.0 ? 0.5 * c.k_n * overlap * overlap : 0.0;
    out.worst_in_contact = std::max(out.worst_in_contact, std::abs((kinetic() + potential) / before - 1.0));
    if (in_contact_before && overlap > 0.0) {  // a step entirely inside the contact
      const double modified = kinetic() + potential * (1.0 - 0.25 * w_dt * w_dt);
      if (modified_start == 0.0) modified_start = modified;
      out.modified_drift = std::max(out.modified_drift, std::abs(modified / modified_start - 1.0));
    }
    if (touched && overlap < 0.0) break;
  }
  EXPECT_TRUE(touched && overlap < 0.0);
  EXPECT_GT(modified_start, 0.0);
  EXPECT_VEC_EQ(history, Vec3{});
  out.final_error = std::abs(kinetic() / before - 1.0);
  return out;
}

TEST(Energy, ElasticFrictionlessImpactConservesEnergyWithVelocityVerlet) {
  const LsdParameters p = law_parameters(0.75, 0.0, 1.0, EndRule::overlap);
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    for (double steps : {50.0, 1000.0}) {
      const double w_dt = pi / steps;  // ω_0 dt, t_c = π/ω_0 without damping
      double worst = 0.0;
      for (double phase : {0.0, 0.1, 0.37, 0.5, 0.81, 0.99}) {
        const VerletEnergy e = verlet_energy(p, kind, steps, phase);
        SCOPED_TRACE(testing::Message() << to_string(kind) << " steps " << steps << " phase " << phase);
        EXPECT_LT(e.final_error, 0.2 * w_dt * w_dt * w_dt);
        EXPECT_LT(e.worst_in_contact, 0.25 * w_dt * w_dt * (1 + w_dt));
        EXPECT_LT(e.modified_drift, 1e-13);
        worst = std::max(worst, e.final_error);
      }
      EXPECT_GT(worst, 0.02 * w_dt * w_dt * w_dt);  // the test resolves the scheme's error
    }
  }
}

// ---- compile-time composition ------------------------------------------------------------------

template <class Law>
constexpr int law_code() {
  return (Law::friction ? 4 : 0) + (Law::tangential_damping ? 2 : 0) + (Law::end_rule == EndRule::force ? 1 : 0);
}

TEST(Composition, WithLsdLawPicksTheSmallestLaw) {
  const auto picked = [](double mu, double gamma_t_ratio, EndRule rule, double e_n = 0.9) {
    LsdParameters p = law_parameters(0.75, mu, e_n, rule, gamma_t_ratio);
    return with_lsd_law(p, [](auto law) {
      using Law = decltype(law);
      static_assert(std::is_same_v<Law, LsdLaw<Law::friction, Law::tangential_damping, Law::end_rule>>);
      return law_code<Law>();
    });
  };
  for (EndRule rule : {EndRule::overlap, EndRule::force}) {
    const int r = rule == EndRule::force ? 1 : 0;
    SCOPED_TRACE(to_string(rule));
    constexpr int frictionless = law_code<LsdLaw<false, false, EndRule::overlap>>();
    constexpr int sticky = law_code<LsdLaw<true, false, EndRule::overlap>>();
    constexpr int damped = law_code<LsdLaw<true, true, EndRule::overlap>>();
    EXPECT_EQ(picked(0.0, 0.0, rule), frictionless + r);
    EXPECT_EQ(picked(0.0, 0.7, rule), frictionless + r);  // no friction: no tangential damper either
    EXPECT_EQ(picked(0.5, 0.0, rule), sticky + r);
    EXPECT_EQ(picked(0.5, 0.7, rule), damped + r);
  }
  // The law is a type, and the dispatcher forwards what the callable returns.
  LsdParameters p = law_parameters(0.75, 0.5, 0.9, EndRule::force, 0.0);
  const bool is_sticky_force =
      with_lsd_law(p, [](auto law) { return std::is_same_v<decltype(law), LsdLaw<true, false, EndRule::force>>; });
  EXPECT_TRUE(is_sticky_force);
}

TEST(Composition, FrictionlessLawHasNoTorqueAndKeepsTheHistory) {
  const LsdParameters p = law_parameters(0.75, 0.0, 0.9, EndRule::overlap);
  const ContactCoefficients c = coefficients(p, ContactKind::pair);
  std::mt19937_64 rng(61);
  for (int trial = 0; trial < 200; ++trial) {
    const RandomContact rc = random_contact(rng, p, c);
    Vec3 history = rc.history + Vec3{1e-7, 0, 0};
    const Vec3 before = history;
    const ContactForce f = Frictionless::evaluate(c, rc.state, history, rc.dt);
    EXPECT_VEC_EQ(history, before);
    EXPECT_VEC_EQ(f.torque_on_i, Vec3{});
    EXPECT_VEC_EQ(f.torque_on_j, Vec3{});
    EXPECT_VEC_EQ(f.tangential_force, Vec3{});
    EXPECT_FALSE(f.sliding);
    EXPECT_VEC_EQ(f.force_on_i, -f.normal_force * rc.state.normal);
  }
}

// ---- wall contact and the sign of the slip -----------------------------------------------------

// docs/model.md#sign-conventions: a sphere rolling without slip on a wall has v_s = 0. Wall below the sphere
// (n̂ = −ẑ, from the particle to the wall), moving; the wall's velocity enters through v_ij.
TEST(Wall, RollingWithoutSlipOnMovingWallHasNoSlip) {
  const LsdParameters p = law_parameters(0.75, 0.5, 0.9, EndRule::overlap, 0.5);
  const ContactCoefficients c = coefficients(p, ContactKind::wall);
  ASSERT_EQ(c.radius_j, 0.0);
  ASSERT_EQ(c.effective_mass, p.mass);
  const double R = 0.5 * p.diameter;
  const Vec3 n{0, 0, -1};
  const Vec3 wall_velocity{1.25, -0.5, 0.0};
  // Sphere rolling at (u_x, u_y) relative to the wall: ω = (−u_y, u_x, 0)/R, so the bottom point
  // moves with the wall: v + ω × (R n̂) = v_wall. (A ball rolling towards +x spins about +y.)
  const double u_x = 2.0, u_y = 0.75;
  const Vec3 v_sphere = wall_velocity + Vec3{u_x, u_y, 0.0};
  const Vec3 omega{-u_y / R, u_x / R, 3.0};  // spin about the normal does not slip
  ASSERT_NEAR(max_abs(v_sphere + cross(omega, R * n) - wall_velocity), 0.0, 1e-15);
  const ContactState s{n, 1e-5, v_sphere - wall_velocity, omega, {}};
  EXPECT_VEC_NEAR(contact_kinematics(c, s).slip_velocity, Vec3{}, 1e-15);
  Vec3 history;
  const ContactForce f = Damped<EndRule::overlap>::evaluate(c, s, history, 1e-4);
  EXPECT_VEC_NEAR(f.tangential_force, Vec3{}, 1e-12);
  EXPECT_VEC_NEAR(f.torque_on_i, Vec3{}, 1e-12);
  EXPECT_VEC_EQ(f.torque_on_j, Vec3{});
  EXPECT_NEAR(f.normal_force, c.k_n * 1e-5, 1e-15 * c.k_n);
  // Spinning the wrong way slips at twice the rolling speed, and friction opposes it.
  const ContactState skid{n, 1e-5, v_sphere - wall_velocity, -omega, {}};
  const Vec3 slip = contact_kinematics(c, skid).slip_velocity;
  EXPECT_VEC_NEAR(slip, (Vec3{2 * u_x, 2 * u_y, 0}), 1e-14);
  history = {};
  const ContactForce g = Damped<EndRule::overlap>::evaluate(c, skid, history, 1e-6);
  EXPECT_LT(dot(g.tangential_force, slip), 0.0);
  // ... and its torque turns the spin (−ω) back towards the rolling spin ω.
  EXPECT_GT(dot(g.torque_on_i, Vec3{omega.x, omega.y, 0}), 0.0);
}

// Two equal spheres rolling on each other like meshing gears (ω_i = −ω_j, centres at rest) do not
// slip; spinning the same way they slip at 2R|ω|.
TEST(Pair, CounterRotatingSpheresDoNotSlip) {
  const LsdParameters p = law_parameters(0.75, 0.5, 0.9, EndRule::overlap);
  const ContactCoefficients c = coefficients(p, ContactKind::pair);
  const Vec3 n{0, 1, 0}, omega{0.3, -1.1, 2.0};
  EXPECT_VEC_NEAR(contact_kinematics(c, {n, 1e-5, {}, omega, -omega}).slip_velocity, Vec3{}, 1e-16);
  const Vec3 slip = contact_kinematics(c, {n, 1e-5, {}, omega, omega}).slip_velocity;
  EXPECT_VEC_NEAR(slip, p.diameter * cross(omega, n), 1e-15);
  EXPECT_NEAR(dot(slip, n), 0.0, 1e-16);
}

}  // namespace

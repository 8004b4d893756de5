// The reference impact solver: event-located, closed-form pieces (γ_t ≥ 0, frozen normal).
//
// Normal motion (exact): δ̈ + 2ζω_0 δ̇ + ω_0² δ = 0, δ(0) = 0, δ̇(0) = v_n0; signed normal force
// F_n = m_eff(ω_0² δ + 2ζω_0 δ̇), which turns attractive at t* (force_rule_phase/ω_d). Under the
// overlap rule the contact runs on to δ = 0 at π/ω_d with |F_n| capping friction; under the force
// rule it ends at t*. The slip is one-dimensional along k̂ (the pre-collision slip direction), with
// tangential mass m_t = m_eff Î/(1+Î) (docs/model.md#tangential-effective-mass-and-frequency): m_t ṡ = F_t.
//   stick: ξ̇ = s, F_t = −k_t ξ − c_t s       (damped oscillator at ω_t = √(k_t/m_t), closed form)
//   slide: F_t = σ μ|F_n(t)|                   (s from the normal impulse: ∫F_n = m_eff Δv_n)
// Events, found by sampling each smooth piece and bisecting to machine precision:
//   stick → slide: |F_trial| = μ|F_n|;   slide → stick: σ dF_trial/dt < μ d|F_n|/dt;
//   the sign change of F_n at t* (the cap vanishes there and the history resets to it).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "collision/solver/integrators.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::collision {

namespace {

// x'' + 2a x' + w² x = 0 from (x0, v0): position and velocity after τ (any damping).
struct Oscillator {
  double a = 0.0, w2 = 0.0, wd = 0.0;
  int kind = 0;  // +1 under-, −1 over-, 0 critically damped
  Oscillator(double damping, double omega) : a(damping), w2(omega * omega) {
    const double disc = w2 - a * a;
    const double tol = 1e-14 * w2;
    kind = disc > tol ? 1 : (disc < -tol ? -1 : 0);
    wd = std::sqrt(std::abs(disc));
  }
  void basis(double tau, double& c, double& s) const {  // c = cos wd τ, s = sin(wd τ)/wd (and analogues)
    if (kind > 0) {
      c = std::cos(wd * tau);
      s = std::sin(wd * tau) / wd;
    } else if (kind < 0) {
      c = std::cosh(wd * tau);
      s = std::sinh(wd * tau) / wd;
    } else {
      c = 1.0;
      s = tau;
    }
  }
  void advance(double x0, double v0, double tau, double& x, double& v) const {
    double c, s;
    if (kind < 0) {
      // Overdamped: e^{−aτ}cosh(w_d τ) and e^{−aτ}sinh(w_d τ)/w_d from the two decay rates
      // a ∓ w_d (a − w_d = w²/(a + w_d) without cancellation), so that neither e^{−aτ} underflows
      // nor cosh overflows when aτ ≫ 1 (γ_t/γ_n = 5e3 made β NaN).
      const double slow = std::exp(-(w2 / (a + wd)) * tau), fast = std::exp(-(a + wd) * tau);
      c = 0.5 * (slow + fast);
      s = wd > 0 ? 0.5 * (slow - fast) / wd : tau * slow;
      x = x0 * c + (v0 + a * x0) * s;
      v = v0 * c - (w2 * x0 + a * v0) * s;
      return;
    }
    basis(tau, c, s);
    const double e = std::exp(-a * tau);
    x = e * (x0 * c + (v0 + a * x0) * s);
    v = e * (v0 * c - (w2 * x0 + a * v0) * s);
  }
};

struct NormalMotion {
  Oscillator osc;
  double v0, m_eff, zeta_w0, w0sq;
  NormalMotion(double a, double w0, double v, double m) : osc(a, w0), v0(v), m_eff(m), zeta_w0(a), w0sq(w0 * w0) {}
  void state(double t, double& delta, double& vn) const { osc.advance(0.0, v0, t, delta, vn); }
  double force(double t) const {  // signed F_n
    double d, v;
    state(t, d, v);
    return m_eff * (w0sq * d + 2.0 * zeta_w0 * v);
  }
  double force_rate(double t) const {  // dF_n/dt
    double d, v;
    state(t, d, v);
    const double acc = -(w0sq * d + 2.0 * zeta_w0 * v);
    return m_eff * (w0sq * v + 2.0 * zeta_w0 * acc);
  }
  double velocity(double t) const {
    double d, v;
    state(t, d, v);
    return v;
  }
};

struct Tangential {
  double k_t, c_t, m_t, mu;
};

struct TState {
  double s = 0.0, xi = 0.0;
};

// First t in (t0, t1] where f turns positive (f(t0) is taken as ≤ 0); t1 + 1 if none.
// Sampled at `h`, then bisected to adjacent doubles.
template <class F>
double first_crossing(F&& f, double t0, double t1, double h, long& evals) {
  double lo = t0;
  for (double t = t0; t < t1;) {
    const double hi = std::min(t1, t + h);
    ++evals;
    if (f(hi) > 0.0) {
      double a = lo, b = hi;
      for (int it = 0; it < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() * std::abs(b); ++it) {
        const double mid = 0.5 * (a + b);
        ++evals;
        (f(mid) > 0.0 ? b : a) = mid;
      }
      return b;
    }
    lo = t = hi;
  }
  return t1 + 1.0;
}

}  // namespace

double beta_small_angle_limit(const ImpactSetup& su) {
  // As γ → 0+ the tangential force, O(γ), stays below the O(1) cap μ|F_n| except where the cap
  // vanishes, at t*: the slide there lasts O(γ) and only puts the history onto the (zero) cap,
  // ξ = −c_t s/k_t. So s is the free damped tangential oscillation from (ξ, s) = (0, s₀) over
  // [0, t*], the reset, and (overlap rule) again over [t*, t_c]; β₀ = −s(t_end)/s₀. For γ_t = 0:
  // β₀ = −cos(ω_t t*) cos(ω_t (t_c − t*)) (overlap rule), −cos(ω_t t*) (force rule).
  const auto c = contact::coefficients(su.law, su.contact);
  const auto ts = contact::timescales(su.law, su.contact);
  const double m_t = c.effective_mass * contact::kInertiaFactor / (1.0 + contact::kInertiaFactor);
  const double c_t = c.effective_mass * c.gamma_t;
  const Oscillator stick(c_t / (2.0 * m_t), std::sqrt(c.k_t / m_t));
  const double t_star = contact::force_rule_phase(ts.damping_ratio) / ts.omega_d;
  const double t_c = std::numbers::pi / ts.omega_d;
  double xi = 0.0, s = 1.0;
  stick.advance(0.0, 1.0, t_star, xi, s);
  if (su.law.end_rule == contact::EndRule::overlap && t_star < t_c) {
    xi = -c_t * s / c.k_t;
    stick.advance(xi, s, t_c - t_star, xi, s);
  }
  return -s;
}

double reference_samples_per_contact(const ImpactSetup& su) {
  // integrate_reference samples each smooth piece at 1/96 of the shorter of the normal and the
  // tangential period (or decay time). In units of ω_0, so that no k_n overflows.
  const double I_hat = contact::kInertiaFactor;
  const double m_eff = su.contact == contact::ContactKind::pair ? 0.5 * su.law.mass : su.law.mass;
  const double zeta = su.law.damping_input == contact::DampingInput::restitution
                          ? contact::damping_ratio_for_restitution(su.law.e_n)
                          : su.law.gamma_n * std::sqrt(m_eff) / (2.0 * std::sqrt(su.law.k_n));
  const double wd = std::sqrt(1.0 - zeta * zeta);                                        // ω_d/ω_0
  const double a_t = su.law.gamma_t_ratio * 2.0 * zeta * (1.0 + I_hat) / (2.0 * I_hat);  // c_t/(2 m_t ω_0)
  const double w_t2 = su.law.kappa * (1.0 + I_hat) / I_hat;                              // (ω_t/ω_0)²
  const double w_fast = std::sqrt(std::abs(w_t2 - a_t * a_t));
  return 96.0 / (2.0 * std::numbers::pi) * (std::numbers::pi / wd) * std::max(wd, w_fast);
}

namespace {

// A segment of constant sign q of F_n: [0, t*] repulsive, then (overlap rule) [t*, t_end] attractive.
struct Segment {
  double t0, t1, q;
};

// The tangential motion of one contact, piece by piece: sticks (the damped oscillator) and slides
// (the slip from the normal impulse), each ended at the first switch found by first_crossing.
struct TangentialMotion {
  Tangential tg;
  NormalMotion nm;
  Oscillator stick_osc;
  double effective_mass = 0.0;
  double h = 0.0;          // first_crossing's sampling step
  double s_initial = 0.0;  // the pre-collision slip along k̂
  long evals = 0;
  bool reversed = false;
  double reversal_time = 0.0;

  double cap(const Segment& seg, double t) const { return tg.mu * seg.q * nm.force(t); }  // μ|F_n| on seg
  double cap_rate(const Segment& seg, double t) const { return tg.mu * seg.q * nm.force_rate(t); }
  TState stick_at(const TState& s0, double t0, double t) const {
    TState out;
    stick_osc.advance(s0.xi, s0.s, t - t0, out.xi, out.s);
    return out;
  }
  double trial(const TState& s) const { return -tg.k_t * s.xi - tg.c_t * s.s; }

  // The first reversal of the slip's sign in (t0, t1], if none was found before.
  template <class F>
  void note_reversal(F&& slip_of_t, double t0, double t1) {
    if (reversed || s_initial == 0.0) return;
    const double sgn = s_initial > 0 ? 1.0 : -1.0;
    const double tr = first_crossing([&](double t) { return -sgn * slip_of_t(t); }, t0, t1, h, evals);
    if (tr <= t1) {
      reversed = true;
      reversal_time = tr;
    }
  }

  // Decide the phase at t from the state (LAMMPS cap semantics in continuous time: docs/model.md):
  // true to slide, in direction sigma. May reset the history onto the cap.
  bool decide(const Segment& seg, TState& s, double t, double& sigma) const {
    const double ft = trial(s), cp = cap(seg, t);
    const double scale = std::max({std::abs(ft), std::abs(cp), 1e-300});
    if (std::abs(ft) < cp - 1e-12 * scale) return false;
    sigma = ft != 0.0 ? (ft > 0 ? 1.0 : -1.0) : (-tg.k_t * s.s > 0 ? 1.0 : -1.0);
    if (std::abs(ft) > cp + 1e-12 * scale) {
      // Above the cap (at t* of the overlap rule the cap is zero): reset the history onto it,
      // then the state sits on the cap and the rate test below decides, as for equality.
      s.xi = (-sigma * cp - tg.c_t * s.s) / tg.k_t;
    }
    const double on_cap_force = sigma * cp;
    const double free_rate = -tg.k_t * s.s - tg.c_t * on_cap_force / tg.m_t;
    return sigma * free_rate > cap_rate(seg, t);
  }

  // A stick from (st, t0) to the first time |F_trial| reaches the cap, or the segment's end; st moves there.
  double stick_until_switch(const Segment& seg, TState& st, double t0) {
    const TState s0 = st;
    auto f_plus = [&](double tt) { return trial(stick_at(s0, t0, tt)) - cap(seg, tt); };
    auto f_minus = [&](double tt) { return -trial(stick_at(s0, t0, tt)) - cap(seg, tt); };
    const double ta = first_crossing(f_plus, t0, seg.t1, h, evals);
    const double tb = first_crossing(f_minus, t0, std::min(ta, seg.t1), h, evals);
    const double t_next = std::min({ta, tb, seg.t1});
    note_reversal([&](double tt) { return stick_at(s0, t0, tt).s; }, t0, t_next);
    st = stick_at(s0, t0, t_next);
    return t_next;
  }

  // A slide in direction sg from (st, t0) to the slide → stick root, or the segment's end; st moves
  // there (the history on the cap).
  double slide_until_switch(const Segment& seg, TState& st, double t0, double sg) {
    const TState s0 = st;
    const double vn_start = nm.velocity(t0);
    auto slip_at = [&](double tt) {  // m_t Δs = σ μ q m_eff (v_n(t0) − v_n(t))
      return s0.s + sg * tg.mu * seg.q * effective_mass * (vn_start - nm.velocity(tt)) / tg.m_t;
    };
    auto h2 = [&](double tt) {  // > 0 when the slide must stop
      const double ft = sg * cap(seg, tt);
      return cap_rate(seg, tt) - sg * (-tg.k_t * slip_at(tt) - tg.c_t * ft / tg.m_t);
    };
    const double ta = first_crossing(h2, t0, seg.t1, h, evals);
    const double t_next = std::min(ta, seg.t1);
    note_reversal(slip_at, t0, t_next);
    st.s = slip_at(t_next);
    st.xi = (-sg * cap(seg, t_next) - tg.c_t * st.s) / tg.k_t;
    return t_next;
  }

  // The pieces of one segment from state st at seg.t0 (st at seg.t1 after), logged in r.phases.
  void integrate_segment(const Segment& seg, TState& st, ImpactResult& r) {
    double t = seg.t0;
    double sigma = 1.0;
    bool sliding = decide(seg, st, t, sigma);
    while (t < seg.t1) {
      ++r.steps;
      const double t0 = t;
      const double t_next = sliding ? slide_until_switch(seg, st, t0, sigma) : stick_until_switch(seg, st, t0);
      log_phase(r.phases, t0, t_next, sliding);
      t = t_next;
      if (t < seg.t1) {
        if (sliding) {
          sliding = false;  // the slide→stick root: the spring takes over below the cap
        } else {
          sliding = true;
          const double ft = trial(st);
          sigma = ft > 0 ? 1.0 : -1.0;
          st.xi = (-sigma * cap(seg, t) - tg.c_t * st.s) / tg.k_t;
        }
      }
    }
  }
};

// The post-collision state from the impulses: normal m_eff Δv_n, tangential m_t Δs (on i; −J on j).
void apply_impulses(ImpactResult& r, double impulse_n, double impulse_t) {
  const ImpactSetup& su = r.setup;
  const Vec3 n{1, 0, 0}, k{0, 1, 0};
  const double R = 0.5 * su.law.diameter, m = su.law.mass;
  const double inertia = contact::kInertiaFactor * m * R * R;
  const Vec3 J = -impulse_n * n + impulse_t * k;  // impulse on i
  const Vec3 dw = (R / inertia) * cross(n, J);
  r.post = r.pre;
  r.post.v_i += J / m;
  r.post.omega_i += dw;
  if (su.contact == contact::ContactKind::pair) {
    r.post.v_j -= J / m;
    r.post.omega_j += dw;
  }
}

}  // namespace

void integrate_reference(ImpactResult& r) {
  const ImpactSetup& su = r.setup;
  const auto c = contact::coefficients(su.law, su.contact);
  const auto ts = contact::timescales(su.law, su.contact);
  const bool overlap_rule = su.law.end_rule == contact::EndRule::overlap;
  const Vec3 n{1, 0, 0}, k{0, 1, 0};
  const double R = 0.5 * su.law.diameter;
  const double I_hat = contact::kInertiaFactor;
  const double m_t = c.effective_mass * I_hat / (1.0 + I_hat);
  const Tangential tg{c.k_t, c.effective_mass * c.gamma_t, m_t, c.mu};

  const double vn0 = dot(r.pre.v_i - r.pre.v_j, n);
  const NormalMotion nm(0.5 * c.gamma_n, ts.omega_0, vn0, c.effective_mass);
  const double t_star = contact::force_rule_phase(ts.damping_ratio) / ts.omega_d;
  const double t_end = overlap_rule ? std::numbers::pi / ts.omega_d : t_star;

  // Pre-collision slip along k̂.
  const Vec3 vs0v = (r.pre.v_i - r.pre.v_j) - vn0 * n +
                    cross(R * r.pre.omega_i + (su.contact == contact::ContactKind::pair ? R : 0.0) * r.pre.omega_j, n);
  TState st{dot(vs0v, k), 0.0};
  const double s_initial = st.s;

  const bool friction = c.mu > 0.0 && st.s != 0.0;
  const Oscillator stick_osc(tg.c_t / (2.0 * m_t), std::sqrt(tg.k_t / m_t));
  const double period = 2.0 * std::numbers::pi / std::max(ts.omega_d, stick_osc.wd > 0 ? stick_osc.wd : 0.0);
  TangentialMotion motion{tg, nm, stick_osc, c.effective_mass, period / 96.0, s_initial};

  if (!friction) {
    r.phases.push_back({0.0, t_end, false});
  } else {
    std::vector<Segment> segments{{0.0, std::min(t_star, t_end), 1.0}};
    if (overlap_rule && t_star < t_end) segments.push_back({t_star, t_end, -1.0});
    for (const Segment& seg : segments) motion.integrate_segment(seg, st, r);
  }
  r.rhs_evaluations = motion.evals;
  r.slip_reversed = motion.reversed;
  r.slip_reversal_time = motion.reversal_time;
  r.contact_duration = t_end;
  r.repulsive_end = std::min(t_star, t_end);
  const double impulse_n = c.effective_mass * (vn0 - nm.velocity(t_end));  // on i along −n̂
  apply_impulses(r, impulse_n, friction ? m_t * (st.s - s_initial) : 0.0);
}

}  // namespace stickslip::collision

#pragma once
// The impact integrators. Each takes r.setup, r.settings and r.pre and fills r.post, r.phases,
// r.slip_reversed, r.slip_reversal_time, r.contact_duration, r.steps and r.rhs_evaluations.
#include "collision/solver/impact.hpp"

namespace stickslip::collision {

void integrate_verlet(ImpactResult& r);     // verlet.cpp: fixed-step DEM velocity Verlet
void integrate_reference(ImpactResult& r);  // reference.cpp: event-located closed-form pieces
void integrate_cvode(ImpactResult& r);      // cvode.cpp: SUNDIALS CVODE with root finding

// β in the limit γ → 0+ (closed form of the reference solver's dynamics; reference.cpp).
double beta_small_angle_limit(const ImpactSetup& s);
// How many samples the reference solver takes over one contact (its cost; reference.cpp).
double reference_samples_per_contact(const ImpactSetup& s);
inline constexpr double kMaxReferenceSamples = 1e7;  // ≈ 1 s per impact
// Below this angle the event location of the reference solver loses digits (the slide around t*
// is ∝ tan γ of t_c wide); β is then reported as its closed-form limit γ → 0+.
inline constexpr double kSmallestResolvedAngleDeg = 1e-7;

// Velocity Verlet with the damping force at the half-step velocity (the order of the bed and of
// LAMMPS) on one mode x'' + γx' + ω²x = 0: u' = (1 − γdt)u − ω²dt x, x' = x + dt u' has
// det = 1 − γdt and trace = 2 − γdt − ω²dt²; it is stable iff (ω dt)² + 2γ dt < 4, i.e.
// ω dt < 2(√(1 + ζ²) − ζ) with ζ = γ/(2ω) (= 2 undamped). Returns that bound on ω dt.
double verlet_max_stable_omega_dt(double damping_ratio);
// Largest stable dt on a contact with coefficients c: the normal mode (ω_0 = √(k_n/m_eff), rate
// γ_n) and, when μ > 0, the tangential one (mass m_eff Î/(1+Î): ω_t = ω_0 √(κ(1+Î)/Î), rate
// γ_t (1+Î)/Î). One contact: a particle pressed by several at once has faster modes.
double verlet_max_stable_dt(const contact::ContactCoefficients& c);
// The same scheme's normal mode oscillates, so that a contact ends (the overlap returns to zero),
// only while its eigenvalues are complex: trace² < 4 det ⇔ (ω²dt²/2 + γdt)² < ω²dt² ⇔
// ω dt < 2(1 − ζ). Beyond it the discrete overlap decays without changing sign, however long the
// run, although the contact it stands for (ζ < 1 for every e_n > 0) ends at t_c = π/(ω √(1 − ζ²)).
// The bound is below the stability one at every ζ > 0 and matters as ζ → 1: at e_n = 1e-6
// (ζ = 0.975) it asks for N > ω t_c/(2(1 − ζ)) = 284.6 steps per t_c (≈ |ln e_n|³/π² as e_n → 0).
double verlet_max_oscillating_omega_dt(double damping_ratio);
// Discrete duration of the normal mode below that bound: the overlap ∝ √det^n sin(nθ) with
// cos θ = (1 − ω²dt²/2 − γdt)/√(1 − γdt), back to zero after π/θ steps (→ ∞ at the bound).
double verlet_normal_steps(const contact::ContactCoefficients& c, double dt);
// Largest dt at which velocity Verlet is stable on the contact and its normal mode still ends.
double verlet_max_dt(const contact::ContactCoefficients& c);
// Smallest steps_per_tc for which velocity Verlet is stable on this contact and the contact ends
// (t_c / verlet_max_dt).
double verlet_min_steps_per_tc(const ImpactSetup& s);
// Throws ParameterError (steps_per_tc) when settings ask velocity Verlet for a step above that bound.
void validate_verlet_stability(const ImpactSetup& s, const IntegratorSettings& settings);

}  // namespace stickslip::collision

#pragma once
// The impact integrators. Each takes r.setup, r.settings and r.pre and fills r.post, r.phases,
// r.slip_reversed, r.slip_reversal_time, r.contact_duration, r.steps and r.rhs_evaluations.
#include "collision/impact.hpp"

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

// Smallest steps_per_tc for which velocity Verlet is stable on this contact (ω_max dt < 2).
double verlet_min_steps_per_tc(const ImpactSetup& s);
// Throws ParameterError (steps_per_tc) when settings ask velocity Verlet for an unstable step.
void validate_verlet_stability(const ImpactSetup& s, const IntegratorSettings& settings);

}  // namespace stickslip::collision

#pragma once
// The impact integrators. Each takes r.setup, r.settings and r.pre and fills r.post, r.phases,
// r.slip_reversed, r.slip_reversal_time, r.contact_duration, r.steps and r.rhs_evaluations.
#include "collision/impact.hpp"

namespace stickslip::collision {

void integrate_verlet(ImpactResult& r);     // verlet.cpp: fixed-step DEM velocity Verlet
void integrate_reference(ImpactResult& r);  // reference.cpp: event-located closed-form pieces
void integrate_cvode(ImpactResult& r);      // cvode.cpp: SUNDIALS CVODE with root finding

// Smallest steps_per_tc for which velocity Verlet is stable on this contact (ω_max dt < 2).
double verlet_min_steps_per_tc(const ImpactSetup& s);
// Throws ParameterError (steps_per_tc) when settings ask velocity Verlet for an unstable step.
void validate_verlet_stability(const ImpactSetup& s, const IntegratorSettings& settings);

}  // namespace stickslip::collision

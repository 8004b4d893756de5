#pragma once
// One binary collision (particle–particle or particle–wall) from first touch to separation.
//
// The impact is solved in the small-overlap limit: the contact normal n̂ is frozen at first
// touch (exact as δ/d → 0, i.e. k_n → ∞), so the outcome does not depend on k_n or impact speed.
// Frame: n̂ = +x (from i towards j or the wall), the pre-collision slip along k̂ = +y.
#include <string>
#include <vector>

#include "collision/solver/body_state.hpp"
#include "contact/lsd_parameters.hpp"
#include "contact/vec3.hpp"

namespace stickslip::collision {

enum class Integrator { reference, cvode_adams, cvode_bdf, verlet };
std::string_view to_string(Integrator i);
Integrator integrator_from_string(std::string_view s);  // throws contact::ParameterError

struct ImpactSetup {
  contact::LsdParameters law;
  contact::ContactKind contact = contact::ContactKind::pair;
  double angle_deg = 30.0;  // impact angle γ: tan γ = |v_s|/v_n of the contact point, 0 = head-on
  double speed = 1.0;       // |G|, magnitude of the pre-collision contact-point relative velocity
  Vec3 spin_i;              // initial spins; translational tangential velocity adjusts so that
  Vec3 spin_j;              //   the contact-point slip still has angle γ (ignored for a wall's j)
};

void validate(const ImpactSetup& s);  // throws contact::ParameterError

struct IntegratorSettings {
  Integrator integrator = Integrator::reference;
  double steps_per_tc = 100.0;  // verlet: dt = t_c / steps_per_tc
  double phase = 0.0;           // verlet: first touch at fraction `phase` of a step, in [0, 1)
  double rtol = 1e-10;          // cvode
  double atol_scale = 1e-12;    // cvode: absolute tolerance relative to the state's scale
};

void validate(const IntegratorSettings& s);  // throws contact::ParameterError

// One stretch of contact time in which the Coulomb cap is active (sliding) or not (sticking).
struct ContactPhase {
  double t_start = 0.0, t_end = 0.0;
  bool sliding = false;
};

struct ImpactResult {
  ImpactSetup setup;
  IntegratorSettings settings;
  double e_n = 0.0;
  double beta = 0.0;                  // below beta_limit_angle_deg: the closed-form limit γ → 0+
  double beta_limit_angle_deg = 0.0;  // > 0: γ was below this angle and β is its limit γ → 0+
  Regime regime = Regime::gross_sliding;
  double sliding_fraction = 0.0;  // fraction of contact time with the Coulomb cap active
  double contact_duration = 0.0;
  double contact_duration_over_tc = 0.0;  // t_c of the end rule's frictionless closed form
  double nominal_tc = 0.0;
  BodyState pre, post;
  std::vector<ContactPhase> phases;   // in time order, covering the contact
  double repulsive_end = 0.0;         // time F_n turns attractive (overlap rule) or the contact ends
  double max_compression_time = 0.0;  // closed form atan2(ω_d, ζω_0)/ω_d
  bool slip_reversed = false;         // v_s·k̂ < 0 at some time in contact
  double slip_reversal_time = 0.0;    // first such time
  EnergyTerms energy;
  long steps = 0;            // integrator steps (verlet) or internal steps (cvode) or phases (reference)
  long rhs_evaluations = 0;  // contact-law evaluations
  double wall_seconds = 0.0;
};

// Pre-collision state of the impact in the contact frame.
BodyState initial_state(const ImpactSetup& s);

ImpactResult solve_impact(const ImpactSetup& setup, const IntegratorSettings& settings);

// Closed forms of docs/model.md#closed-forms, for tests and for the tables' annotations.
double walton_beta(double mu, double e_n, double angle_deg);  // −1 + (7/2) μ (1 + e_n) cot γ
double sticking_beta(double kappa, double e_n);               // −cos(ω_t t_c): e_n = 1 only (no reset at t*)

// Regime from the phase log over the repulsive part of the contact (README "Regimes"):
//   gross_sliding: after the initial loading of the tangential spring (at most 10% of the
//     repulsive part), one slide, begun before the slip reversed, to the end of the repulsive part
//     — the collision is then on the Walton line up to that loading impulse;
//   sticking: no slide, or one terminal slide begun after the slip reversed or after the maximum
//     compression (the unloading spring meeting the vanishing cap);
//   stick_slip: everything else. The attractive tail of the overlap rule
// (after F_n changes sign the cap restarts from zero and the history resets) does not count.
Regime classify_regime(const ImpactResult& r);

// Appends [t0, t1] with the given state to the phase log, merging with the last phase if equal.
void log_phase(std::vector<ContactPhase>& phases, double t0, double t1, bool sliding);

// Fills the energy terms and β / e_n from pre and post states (shared by all integrators): the
// lab-frame collision::measure (outcome.hpp) at n̂ = +x, energies in units of m|G|² of r.pre.
void measure_outcome(ImpactResult& r);

}  // namespace stickslip::collision

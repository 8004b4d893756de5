#pragma once
// Per-contact records of the bed (bulk/README.md "contacts.csv"): pre-collision state at the
// contact's first step, post-collision state after its last, and the outcome measured with
// collision::measure_outcome — the same β, e_n and eqs. (1)–(3) terms as the impact solver.
//
// Frame: n̂ = contact normal at the first step (from i to j; for a wall from the particle to the
// wall), k̂ = direction of the pre-collision slip velocity. For a wall contact the velocities are
// relative to the wall at the start and at the end respectively (the wall moves).
#include <string>
#include <vector>

#include "bulk/scene/scene.hpp"
#include "collision/solver/impact.hpp"

namespace stickslip::bulk {

inline constexpr int kBottomWall = -1;
inline constexpr int kTopWall = -2;

struct ContactRecord {
  int i = 0, j = 0;  // j = kBottomWall / kTopWall for a wall contact
  double t_start = 0.0, t_end = 0.0;
  Vec3 normal;               // n̂ at the first step
  collision::BodyState pre;  // lab frame (wall contacts: relative to the wall)
  collision::BodyState post;
  bool binary = true;  // no other contact of i or j overlapped it in time
  collision::Regime regime = collision::Regime::gross_sliding;
  double sliding_fraction = 0.0;
  // Outcome (measure_outcome). Energies in the paper's units m U_0² (velocities v/U_0).
  double impact_angle_deg = 0.0;  // tan γ = |v_s|/|v_n|
  double e_n = 0.0, beta = 0.0;
  double delta_E = 0.0;             // ΔE, post − pre kinetic energy (≤ 0)
  double exchange = 0.0;            // E_exch = η₂ |Ω_ij · (n̂ × G)|
  double theta = 0.0;               // Θ = E_exch/|ΔE|
  double delta_E_tangential = 0.0;  // the paper's Fig. 5a ΔE: (Î/(1+Î))(1 − β²)/4 |r̂ × G|² (pair), ≥ 0
  double delta_translational = 0.0, delta_rotational = 0.0;
  double speed = 0.0;  // |G| of the pre-collision contact point [√(gd)]
};

// A contact in progress.
struct ActiveContact {
  ContactRecord rec;
  Vec3 slip_direction;  // k̂ of the pre-collision slip
  std::vector<collision::ContactPhase> phases;
  double repulsive_end = 0.0;  // time into the contact at which F_n turned attractive
  bool slip_reversed = false;
  double slip_reversal_time = 0.0;
  long steps = 0;
  bool in_use = false;
};

// A contact at its first step: i, j, t_start, n̂ (frozen for the whole contact), the pre-collision
// state and k̂ = slip/|slip| (zero when head-on). The soft DEM and the LAMMPS read-back
// (bulk/io/lammps.hpp) open their contacts with it.
ActiveContact begin_contact(int i, int j, const Vec3& normal, const collision::BodyState& pre, const Vec3& slip,
                            double t_start);

// One step of dt of a contact in progress: its phase (sliding or sticking), the end of the
// repulsive part (first step with an attractive normal force, F_n < 0) and the first reversal of
// the slip against k̂; `slip()` gives the current slip velocity (called only until it reverses).
template <class SlipVelocity>
inline void log_contact_step(ActiveContact& a, double dt, bool sliding, double normal_force, SlipVelocity&& slip) {
  ++a.steps;
  const double t1 = static_cast<double>(a.steps) * dt;
  collision::log_phase(a.phases, t1 - dt, t1, sliding);
  if (normal_force < 0.0 && a.repulsive_end == 0.0) a.repulsive_end = t1 - dt;
  if (!a.slip_reversed && dot(slip(), a.slip_direction) < 0.0) {
    a.slip_reversed = true;
    a.slip_reversal_time = t1;
  }
}

// Fills the outcome fields of `a.rec` (e_n, β, regime, ΔE, E_exch, Θ) from its pre/post states.
void finish_contact(ActiveContact& a, const Scene& scene);

// Stores the energy terms of a collision (in units of m|G|², |G| = `speed`, as collision::measure
// gives them) in the paper's unit m U_0² (m g d when U_0 = 0: Scene::velocity_unit).
void set_energies(ContactRecord& rec, const collision::EnergyTerms& e, double speed, const Scene& scene);

// Column order of contacts.csv and one row of it.
const char* contact_csv_header();
void append_contact_row(std::string& out, const ContactRecord& r);  // the row and its newline

}  // namespace stickslip::bulk

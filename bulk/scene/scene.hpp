#pragma once
// The vibrated-bed scene as plain data (bulk/README.md "Scene"): everything a run needs, read
// from a JSON file (bulk/scene/scenes/default.json is the reference paper's scene), overridden by
// `--set key=value`, validated before anything is written.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "contact/lsd_parameters.hpp"

namespace stickslip::bulk {

// The engine of the dynamics: the soft-sphere DEM or the event-driven hard-sphere engine that
// applies each collision through the collision map of the scene's law.
enum class EngineKind { soft, event };
// Which impact solver makes the event engine's collision map.
enum class EventMap { reference, verlet };

// Motion of the bottom wall: z_w(t) = A sin 2πft (paper) or LAMMPS's wiggle A(1 − cos 2πft).
enum class WallMotion { sine, wiggle };

// z_w(t) and z_w'(t): the one definition of the wall's motion, for both engines (the event
// engine's collision times and the soft DEM's wall contacts see bitwise the same wall).
inline double wall_position(WallMotion m, double amplitude, double frequency, double t) {
  const double phase = 2.0 * std::numbers::pi * frequency * t;
  return m == WallMotion::sine ? amplitude * std::sin(phase) : amplitude * (1.0 - std::cos(phase));
}
inline double wall_velocity(WallMotion m, double amplitude, double frequency, double t) {
  const double omega = 2.0 * std::numbers::pi * frequency;
  const double phase = omega * t;
  return m == WallMotion::sine ? amplitude * omega * std::cos(phase) : amplitude * omega * std::sin(phase);
}

// One stage of the stage plan: run `duration` at dt = t_c/steps_per_tc, sampling or not.
struct Stage {
  std::string name = "sample";
  double duration = 1.0;        // simulated time [√(d/g)]
  double steps_per_tc = 100.0;  // dt = t_c / steps_per_tc
  bool sample = true;           // accumulate profiles and record contacts in this stage
};

struct Scene {
  // Geometry and driving.
  double number_density = 4.0;  // Nd², particles per unit base area (d = 1); N = round(Nd² L²)
  double base_length = 20.0;    // L: periodic base L × L
  double amplitude = 0.5;       // A [d]
  double frequency = 2.26;      // f [√(g/d)]
  WallMotion wall_motion = WallMotion::sine;
  double top_wall_height = 1000.0;  // H [d]; in the force loop only while a particle can reach it
  double gravity = 1.0;             // g

  // Contact law (the same LsdParameters the impact solver takes).
  contact::LsdParameters law;
  double gamma_n_wall = -1.0;  // gamma_per_unit_mass only: the wall's γ_n (< 0: the pair's)
  contact::ContactKind tc_contact = contact::ContactKind::pair;  // whose t_c sets dt

  // Engine.
  EngineKind engine = EngineKind::soft;
  EventMap event_map = EventMap::reference;  // event engine: exact map, or phase-averaged verlet ...
  double event_map_steps_per_tc = 100.0;     // ... at dt = t_c/N (t_c of tc_contact: the DEM's own step)
  std::string event_table;                   // a table CSV to read the map from; empty: built at start

  std::vector<Stage> stages;  // the stage plan; default: equilibrate at t_c/10, sample at t_c/100

  // Sampling.
  double sample_interval = 0.01;     // simulated time between samples
  double bin_width = 0.5;            // profile bin [d], z from the vibrating base
  int blocks = 10;                   // blocks for the block-averaged standard errors
  double bed_height = 0.0;           // h of KE_T, KE_R; 0: the height below which 99% of samples lie
  double fit_min_fraction = 0.3;     // T_o fit starts where φ falls below this fraction of its peak
  long fit_min_count = 50;           // ... and stops at the last bin with this many samples
  long max_contact_records = 50000;  // contacts stored for contacts.csv (all are counted)

  // Initial state.
  std::uint64_t seed = 1;
  double initial_spacing = 1.5;       // lattice spacing of the initial placement [d]
  double initial_speed = 1.0;         // rms speed of the initial velocities [U_0]
  double initial_energy_ratio = 1.0;  // K_o = KE_T/KE_R at t = 0 (ignored when μ = 0: no rotation)

  // Neighbour search.
  double skin = 0.2;  // Verlet skin [d]; rebuilt when a particle has moved more than skin/2

  // Long runs.
  double checkpoint_interval = 0.0;  // simulated time between checkpoints; 0: only at the end

  long particle_count() const;
  double base_velocity() const;     // U_0 = 2πAf
  double dt(const Stage& s) const;  // t_c/steps_per_tc of tc_contact
  double contact_time() const;      // t_c of tc_contact and the end rule
  // The law's coefficients of one contact kind; the wall's take gamma_n_wall when it is given.
  contact::ContactCoefficients coefficients(contact::ContactKind kind) const;
  // The velocity unit of the outputs: U_0, or √(g d) = 1 for a still wall (U_0 = 0).
  double velocity_unit() const;
  double wall_position(double t) const;
  double wall_velocity(double t) const;
  double wall_min() const;  // lowest and highest wall positions over a period
  double wall_max() const;
  double total_time() const;
};

Scene default_scene();

std::string_view to_string(WallMotion m);
std::string_view to_string(EngineKind e);
std::string_view to_string(EventMap m);

nlohmann::json to_json(const Scene& s);
// Strict: an unknown key or a wrong type is a ParameterError naming it.
Scene scene_from_json(const nlohmann::json& j);

// Reads a scene file (JSON) on top of the defaults.
Scene load_scene(const std::string& path);

// Applies `key=value` (key: dotted path into the scene JSON, e.g. law.mu or stages.1.duration;
// value parsed as JSON, else taken as a string). Throws ParameterError for an unknown key.
void apply_setting(nlohmann::json& scene_json, const std::string& assignment);

// A run stops as blown up when the mean kinetic energy per particle exceeds this many
// m(U²/2 + g H) (bulk::check_blow_up); the scene's initial energy is validated against it.
inline constexpr double kBlowUpEnergyFactor = 100.0;

// Throws contact::ParameterError naming the first bad parameter and its allowed range. The soft
// engine's step limits bind the stages from `first_stepped_stage` on (a restart that switches to it
// runs only the stages after the current one).
void validate(const Scene& s, std::size_t first_stepped_stage = 0);

// Scales every stage's duration so that the plan lasts `total` (`--time T`).
void set_total_time(Scene& s, double total);

}  // namespace stickslip::bulk

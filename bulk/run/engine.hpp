#pragma once
// The seam between the bed's run and its dynamics. A run (bulk::Bed) owns the scene, the clock of
// the stage plan, the sampler and the contact log; an Engine owns the dynamics and moves the
// particles from one instant of the plan to the next. Two engines: the soft-sphere DEM
// (bulk/soft/) and the event-driven hard-sphere engine fed by the collision map
// (bulk/event/); the run and the engine factory are above both, in bulk/bed/.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "bulk/run/checkpoint_io.hpp"
#include "bulk/sampling/contact_log.hpp"
#include "bulk/run/particles.hpp"
#include "bulk/scene/scene.hpp"
#include "collision/solver/impact.hpp"

namespace stickslip::bulk {

class Sampler;  // bulk/sampling/sampler.hpp

// The dynamics has blown up (a non-finite state, unbounded energy, an impossible overlap): the
// message names the time, the particle and the likely cause. The run stops; nothing of the
// blown-up state is written.
class BlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the run is in its stage plan. Within a stage, time advances in whole quanta of the
// engine's grid (StageGrid), so that sampling and checkpoint instants fall on the same times in an
// uninterrupted and in a restarted run.
struct RunClock {
  int stage = 0;
  long step_in_stage = 0;  // quanta done in this stage
  double stage_start_time = 0.0;
  double time = 0.0;             // stage_start_time + step_in_stage · quantum
  long total_steps = 0;          // quanta done in the whole run
  double next_checkpoint = 0.0;  // simulated time of the next checkpoint (∞ when none)
};

// The time grid of one stage: it lasts `quanta` quanta of `quantum`, samples every
// `sample_every` quanta, and is advanced at most `max_chunk` quanta per call. The state is checked
// for a blow-up after every `check_every` quanta (and at the stage's end, checkpoints and stops).
struct StageGrid {
  double quantum = 0.0;
  long quanta = 0;
  long sample_every = 1;
  long max_chunk = 1;
  long check_every = 1;
};

class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string_view name() const = 0;       // the scene's `engine` value
  virtual std::string integrator() const = 0;      // how the dynamics is integrated, for every output
  virtual std::string time_step_text() const = 0;  // the time step of every stage, for every output
  // The impact solver whose binary collisions of `kind` this engine's contacts reproduce
  // (beta_table.csv): velocity Verlet at the sampling stage's dt for the soft DEM, the collision
  // map's for the event engine.
  virtual collision::IntegratorSettings map_integrator(contact::ContactKind kind) const = 0;
  virtual StageGrid grid(int stage) const = 0;
  // Advances `quanta` quanta of stage clock.stage (clock.time, step_in_stage, total_steps move on);
  // in a sampling stage the contacts that end go to `log`.
  virtual void advance(long quanta, RunClock& clock, ContactLog& log, bool sampling) = 0;
  // The stage is over: contacts in progress are not recorded across a change of stage.
  virtual void end_stage() = 0;
  // The state at clock.time.
  virtual const Particles& particles(const RunClock& clock) const = 0;
  // Adds the state at clock.time to `sampler` as one sample (z from the wall at z_wall, velocities
  // in the sampler's units, those of the scene): by default Sampler::add of particles(clock). An
  // engine may hold back part of the sums (add_pending) as long as what it holds is part of its
  // checkpointed state.
  virtual void sample(Sampler& sampler, const RunClock& clock, double z_wall);
  // Adds to `sampler` what sample() has held back; nothing by default.
  virtual void add_pending(Sampler& /*sampler*/) const {}
  // Kinetic + rotational + gravitational (+ elastic, for soft contacts) energy at clock.time.
  virtual double total_energy(const RunClock& clock) const = 0;
  // The engine's own state, for checkpoints (the run writes the clock, log and sampler).
  virtual void write_state(checkpoint_io::Writer& w) const = 0;
  virtual void read_state(checkpoint_io::Reader& r) = 0;
  // Engine-specific keys of summary.json (counts of steps, events, ...).
  virtual void summarize(nlohmann::json& summary, double wall_seconds) const = 0;
  // Work done in this process (particle-steps, events), for the rate printed at the end.
  virtual double work() const = 0;
  virtual std::string_view work_unit() const = 0;
};

// Velocity Verlet at dt = t_c/steps_per_tc with t_c of the scene's tc_contact, as the impact
// solver takes it for a contact of `kind`: steps per that contact's own t_c.
collision::IntegratorSettings verlet_at_scene_dt(const Scene& scene, double steps_per_tc, contact::ContactKind kind);

}  // namespace stickslip::bulk

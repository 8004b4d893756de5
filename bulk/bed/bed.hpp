#pragma once
// A run of the vibrated bed (bulk/README.md): N equal spheres, periodic in x and y, gravity −z, a
// vibrating bottom wall and a top wall at H. The run owns what does not depend on the dynamics —
// the scene, the seeded initial state, the stage plan and its clock, the sampler, the contact log,
// checkpoints — and drives an Engine (bulk/run/engine.hpp) from one instant of the plan to the next:
// `engine = soft` (the DEM, the default) or `engine = event` (event-driven, the collision map).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bulk/sampling/contact_log.hpp"
#include "bulk/run/engine.hpp"
#include "bulk/sampling/sampler.hpp"
#include "bulk/scene/scene.hpp"

namespace stickslip::bulk {

struct Progress {
  double time = 0.0, total_time = 0.0;
  int stage = 0;
  long steps = 0;          // quanta done, in the whole run
  long planned_steps = 0;  // of the whole stage plan
  long steps_this_process = 0;
  double wall_seconds = 0.0;  // in this process
};

// The engine-neutral blow-up checks of Bed::run on the state `p` at `clock`: throws BlowUp naming
// the time, the particle and the likely cause.
void check_blow_up(const Scene& scene, const Particles& p, const RunClock& clock);

class Bed {
 public:
  // The initial state (lattice, random velocities and spins from scene.seed) and the scene's engine.
  explicit Bed(const Scene& scene);
  // An empty bed to be filled by deserialize.
  Bed() = default;
  Bed(Bed&&) noexcept = default;
  Bed& operator=(Bed&&) noexcept = default;

  const Scene& scene() const { return scene_; }
  const RunClock& clock() const { return clock_; }
  const Engine& engine() const { return *engine_; }
  bool finished() const { return clock_.stage >= static_cast<int>(scene_.stages.size()); }

  // Runs until the stage plan is done. `on_checkpoint` is called at every checkpoint time
  // (scene.checkpoint_interval) and `on_progress` about once per wall-clock second.
  // Stops early (returns false) if `stop_at_time` > 0 and the clock reaches it.
  // Throws BlowUp (bulk/run/engine.hpp) when, after a chunk, the state is not finite or the mean kinetic
  // energy per particle exceeds kBlowUpEnergyFactor · m(U²/2 + g H) (U the velocity unit, H the
  // top wall's height above the wall's lowest point): no driving of the bed holds that much.
  bool run(const std::function<void(const Bed&)>& on_checkpoint,
           const std::function<void(const Progress&)>& on_progress, double stop_at_time = 0.0);

  // Continues the run with another engine from the current positions, velocities and spins
  // (contact histories start afresh). Only at the end of a stage (the next starts on the new
  // engine's grid); throws ParameterError naming --set engine otherwise.
  void continue_with(EngineKind engine);

  // Checkpoint: the complete state, validated on load (magic, format version, size, checksum).
  std::string serialize() const;
  static Bed deserialize(const std::string& bytes);  // throws std::runtime_error if invalid

  // State access (tests, outputs).
  const std::vector<Vec3>& position() const { return engine_->particles(clock_).position; }
  const std::vector<Vec3>& velocity() const { return engine_->particles(clock_).velocity; }
  const std::vector<Vec3>& omega() const { return engine_->particles(clock_).spin; }
  double wall_z() const { return scene_.wall_position(clock_.time); }
  double total_energy() const { return engine_->total_energy(clock_); }
  Vec3 momentum() const;

  // The samples so far, with what the engine holds back (Engine::add_pending): a copy, so that a
  // later call or a continued run does not change what an earlier caller holds.
  Sampler sampler() const;
  const ContactLog& contact_log() const { return log_; }
  const std::vector<ContactRecord>& contact_records() const { return log_.records; }
  long contacts_ended() const { return log_.ended; }
  double work() const { return engine_->work(); }  // accumulated over this process
  double median_pair_beta() const { return log_.median_pair_beta(); }
  long planned_steps() const;  // quanta of the whole stage plan

 private:
  long planned_samples() const;
  void check_state() const;  // throws BlowUp
  void next_stage(const StageGrid& g);

  Scene scene_;
  std::unique_ptr<Engine> engine_;
  RunClock clock_;
  Sampler sampler_;
  ContactLog log_;
};

}  // namespace stickslip::bulk

#pragma once
// The vibrated-bed DEM (bulk/README.md): N equal spheres, periodic in x and y, gravity −z, a
// vibrating bottom wall and a top wall at H, LSD pair and wall contacts through the one
// evaluator contact::LsdLaw::evaluate, fixed-step velocity Verlet with rotation in the order of
// LAMMPS fix nve/sphere + pair gran/hooke/history (half-kick, drift, forces with the history
// update at the half-step velocities, half-kick).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bulk/contacts.hpp"
#include "bulk/neighbor.hpp"
#include "bulk/sampler.hpp"
#include "bulk/scene.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::bulk {

// Where the run is in its stage plan.
struct RunClock {
  int stage = 0;
  long step_in_stage = 0;
  double stage_start_time = 0.0;
  double time = 0.0;
  long total_steps = 0;
  double next_checkpoint = 0.0;  // simulated time of the next checkpoint (∞ when none)
};

struct Progress {
  double time = 0.0, total_time = 0.0;
  int stage = 0;
  long steps = 0;           // done, in the whole run
  long planned_steps = 0;   // of the whole stage plan
  long steps_this_process = 0;
  double wall_seconds = 0.0;  // in this process
};

class Bed {
 public:
  // The initial state (lattice, random velocities and spins from scene.seed).
  explicit Bed(const Scene& scene);
  // An empty bed to be filled by load_checkpoint.
  Bed() = default;

  const Scene& scene() const { return scene_; }
  const RunClock& clock() const { return clock_; }
  bool finished() const { return clock_.stage >= static_cast<int>(scene_.stages.size()); }

  // Runs until the stage plan is done. `on_checkpoint` is called at every checkpoint time
  // (scene.checkpoint_interval) and `on_progress` about once per wall-clock second.
  // Stops early (returns false) if `stop_at_time` > 0 and the clock reaches it.
  bool run(const std::function<void(const Bed&)>& on_checkpoint, const std::function<void(const Progress&)>& on_progress,
           double stop_at_time = 0.0);

  // Checkpoint: the complete state, validated on load (magic, format version, size, checksum).
  std::string serialize() const;
  static Bed deserialize(const std::string& bytes);  // throws std::runtime_error if invalid

  // State access (tests, outputs).
  const std::vector<Vec3>& position() const { return x_; }
  const std::vector<Vec3>& velocity() const { return v_; }
  const std::vector<Vec3>& omega() const { return w_; }
  double wall_z() const { return scene_.wall_position(clock_.time); }
  // Total energy: kinetic + rotational + gravitational + elastic normal springs (pairs, walls).
  double total_energy() const;
  Vec3 momentum() const;

  const Sampler& sampler() const { return sampler_; }
  const std::vector<ContactRecord>& contact_records() const { return records_; }
  long contacts_ended() const { return contacts_ended_; }
  long neighbor_builds() const { return builds_; }
  double particle_steps() const { return particle_steps_; }  // accumulated over this process
  double median_pair_beta() const;

 private:
  template <class Law, bool Sampling>
  void advance(long steps);
  template <class Law>
  bool run_with(const std::function<void(const Bed&)>& on_checkpoint,
                const std::function<void(const Progress&)>& on_progress, double stop_at_time);
  void rebuild_neighbors();
  void init_coefficients();
  long stage_steps(int stage) const;
 public:
  long planned_steps() const;  // of the whole stage plan
 private:
  long planned_samples() const;
  long sample_every(int stage) const;
  int open_contact(int i, int j, const Vec3& normal, const collision::BodyState& pre, const Vec3& slip);
  void close_contact(int id, const collision::BodyState& post);

  Scene scene_;
  contact::ContactCoefficients pair_c_, wall_c_;
  RunClock clock_;
  int n_ = 0;
  std::vector<Vec3> x_, v_, w_, f_, torque_;
  std::vector<Vec3> x_build_;
  NeighborSearch search_;
  PairList pairs_, scratch_;
  std::vector<int> wall_candidates_;
  bool top_wall_active_ = false;
  std::vector<Vec3> wall_history_, top_history_;
  std::vector<std::uint8_t> wall_touch_, top_touch_;
  std::vector<int> wall_record_, top_record_;
  std::vector<ActiveContact> active_;
  std::vector<int> free_active_;
  std::vector<int> active_list_;  // indices in use
  std::vector<int> opened_;       // contacts begun in the current step; empty between steps
  void mark_overlapping_contacts();
  std::vector<ContactRecord> records_;
  long contacts_ended_ = 0;
  long builds_ = 0;
  Sampler sampler_;
  double particle_steps_ = 0.0;
};

}  // namespace stickslip::bulk

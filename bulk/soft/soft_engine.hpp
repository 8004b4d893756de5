#pragma once
// The soft-sphere DEM of the bed (bulk/README.md): LSD pair and wall contacts through the one
// evaluator contact::LsdLaw::evaluate, fixed-step velocity Verlet with rotation in the order of
// LAMMPS fix nve/sphere + pair gran/hooke/history (half-kick, drift, forces with the history
// update at the half-step velocities, half-kick).
#include <cstdint>
#include <vector>

#include "bulk/sampling/contact_record.hpp"
#include "bulk/run/engine.hpp"
#include "bulk/soft/neighbor.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::bulk {

// An overlap deeper than this fraction of d, found at a neighbour build or a chunk's end, stops
// the run (BlowUp): centres closer than d/2 are
// outside what a linear spring-dashpot contact describes — a step too large for k_n, or k_n too
// small for the impact speeds (overlap ≈ v_n/ω_0).
inline constexpr double kMaxOverlapFraction = 0.5;

class SoftEngine final : public Engine {
 public:
  // Starts from `initial`; with nullptr, an empty engine to be filled by read_state.
  SoftEngine(const Scene& scene, const Particles* initial);
  SoftEngine(const SoftEngine&) = delete;  // x_, v_, w_ refer into state_
  SoftEngine& operator=(const SoftEngine&) = delete;
  // The bytes of a run's engine state for the scene (bulk/bed/engines.hpp's memory estimate).
  static double estimated_state_bytes(const Scene& scene);

  std::string_view name() const override { return "soft"; }
  std::string integrator() const override;
  std::string time_step_text() const override;
  collision::IntegratorSettings map_integrator(contact::ContactKind kind) const override;
  StageGrid grid(int stage) const override;
  void advance(long quanta, RunClock& clock, ContactLog& log, bool sampling) override;
  void end_stage() override;
  const Particles& particles(const RunClock&) const override { return state_; }
  double total_energy(const RunClock& clock) const override;
  void write_state(checkpoint_io::Writer& w) const override;
  void read_state(checkpoint_io::Reader& r) override;
  void summarize(nlohmann::json& summary, double wall_seconds) const override;
  double work() const override { return particle_steps_; }
  std::string_view work_unit() const override { return "particle-steps"; }

 private:
  template <class Law, bool Sampling>
  void advance_steps(long steps, RunClock& clock, ContactLog& log);
  // The steps of one chunk: kick-drift, the pair forces, the forces of each wall, the contacts
  // that ended (soft_engine.cpp).
  template <class Law, bool Sampling>
  class Stepper;
  void rebuild_neighbors();
  int open_contact(int i, int j, const Vec3& normal, const collision::BodyState& pre, const Vec3& slip, double t_start);
  void close_contact(int id, const collision::BodyState& post, double t_end, ContactLog& log);
  void mark_overlapping_contacts();
  // Blow-up checks, outside the force loops (a test there cost 5% of the bed's speed): overlaps
  // (pair, bottom wall) at every neighbour build and at the end of every chunk (<= max_chunk
  // steps), the top wall's in its rare loop; positions before every neighbour build (a
  // non-finite or escaped particle would index outside the grid).
  void note_overlap(int i, int j, double overlap, double t) {
    if (deep_overlap_i_ < 0) {
      deep_overlap_i_ = i;
      deep_overlap_j_ = j;
      deep_overlap_ = overlap;
      deep_overlap_t_ = t;
    }
  }
  [[noreturn, gnu::cold, gnu::noinline]] void report_deep_overlap() const;
  [[gnu::noinline]] void check_positions(double t) const;
  [[gnu::noinline]] void check_overlaps(double t);

  Scene scene_;
  contact::ContactCoefficients pair_c_, wall_c_;
  int n_ = 0;
  Particles state_;
  std::vector<Vec3>& x_ = state_.position;
  std::vector<Vec3>& v_ = state_.velocity;
  std::vector<Vec3>& w_ = state_.spin;
  std::vector<Vec3> f_, torque_;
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
  int deep_overlap_i_ = -1, deep_overlap_j_ = -1;
  double deep_overlap_ = 0.0, deep_overlap_t_ = 0.0;
  long builds_ = 0;
  double particle_steps_ = 0.0;
};

}  // namespace stickslip::bulk

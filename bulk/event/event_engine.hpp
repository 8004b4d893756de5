#pragma once
// The event-driven engine of the bed (bulk/README.md "Event-driven engine"): hard spheres on exact
// parabolic flights under gravity, each collision applied instantly through the scene's collision
// map — e_n(γ), β(γ) of the LSD law from the impact solver (collision/tables/collision_map.hpp) — which
// is exactly what a binary LSD collision does in the limit k_n → ∞ (frozen normal), where the
// soft DEM spends almost all of its steps on free flight.
//
// Events: pair collisions (relative motion is linear: gravity cancels), collisions with the
// vibrating bottom wall and the top wall (bulk/event/prediction.hpp), and crossings of the cells
// that hold the particles: x–y columns ≥ d wide cut into layers ≥ d high up to a height that holds
// the bed (the lowest layer open below, the highest open above), so a particle's collision partners
// are in its own and the 26 neighbouring cells. Crossings of a column side are linear in time, of a
// layer floor or ceiling a root of the parabola z(t) (gravity). Every event predicted for
// a particle is on a calendar (bulk/event/calendar.hpp) stamped with the particle's event counter;
// a collision bumps the counters of its particles, which makes all their other events stale.
// Free flight is lazy: a particle's state is brought forward only when it takes part in an event.
//
// Inelastic collapse (the TC model of Luding & McNamara): a collision of a particle within t_c
// (the contact's own duration) of that particle's previous collision is elastic and smooth
// (e_n = 1, β = −1: no energy is lost, no tangential impulse). Two collisions of one particle
// within t_c overlap in time in the soft DEM: the binary-collision map does not hold there, and
// without dissipation the sequence cannot accumulate an infinite number of collisions in finite
// time. Such collisions are counted (`tc_model_events`) and recorded as not binary.
#include <cstdint>
#include <vector>

#include "bulk/run/engine.hpp"
#include "bulk/event/calendar.hpp"
#include "bulk/event/prediction.hpp"
#include "collision/tables/collision_map.hpp"

namespace stickslip::bulk {

class EventEngine final : public Engine {
 public:
  // Starts from `initial`; with nullptr, an empty engine to be filled by read_state. Builds the
  // collision map of the scene's law (or reads scene.event_table).
  EventEngine(const Scene& scene, const Particles* initial);

  std::string_view name() const override { return "event"; }
  std::string integrator() const override;
  std::string time_step_text() const override;
  StageGrid grid(int stage) const override;
  void advance(long quanta, RunClock& clock, ContactLog& log, bool sampling) override;
  void end_stage() override {}
  const Particles& particles(const RunClock& clock) const override;
  void sample(Sampler& sampler, const RunClock& clock, double z_wall) override;
  void add_pending(Sampler& sampler) const override;
  double total_energy(const RunClock& clock) const override;
  collision::IntegratorSettings map_integrator(contact::ContactKind kind) const override;
  void write_state(checkpoint_io::Writer& w) const override;
  void read_state(checkpoint_io::Reader& r) override;
  void summarize(nlohmann::json& summary, double wall_seconds) const override;
  double work() const override { return static_cast<double>(events_this_process_); }
  std::string_view work_unit() const override { return "events"; }

  // The cells of the scene (below): columns per side and layers per column.
  struct CellGrid {
    int columns = 1;
    int layers = 1;
  };
  static CellGrid cells_of(const Scene& scene);
  // The bytes of a run's engine state for the scene (bulk/bed/engines.hpp's memory estimate).
  static double estimated_state_bytes(const Scene& scene);

  long collisions() const { return pair_collisions_ + wall_collisions_; }
  long tc_model_events() const { return tc_model_events_; }
  long crossings() const { return crossings_; }
  const collision::CollisionMap& map() const { return map_; }

 private:
  enum Crossing : std::int32_t { kPlusX = 0, kMinusX = 1, kPlusY = 2, kMinusY = 3, kPlusZ = 4, kMinusZ = 5 };

  void start(const Particles& initial);
  void bring_to(int i, double t);
  int cell_of(double x, double y, double z) const;
  void insert_into_cell(int i, int cell);
  void remove_from_cell(int i);
  // Schedules the events of particle i from time `now`: pairs with the particles of its 3 × 3 × 3
  // cells, the walls and the next crossing; after a crossing (`crossing` = its direction) only
  // pairs with the plane of cells that entered the neighbourhood, and the next crossing.
  void predict(int i, double now, int crossing = -1);
  void schedule_next_crossing(int i, int cx, int cy, int layer);
  void predict_pair_with(int i, int cell, double shift_x, double shift_y, double now, const Vec3& ri, const Vec3& vi);
  std::size_t cell_count() const { return static_cast<std::size_t>(columns_) * columns_ * stride_; }
  void collide_pair(int i, int j, double now, bool sampling, ContactLog& log);
  void collide_wall(int i, int wall, double now, bool sampling, ContactLog& log);
  void cross(int i, double now);
  bool collapse_guard(int i, double now, double window) const;
  // Adds particle i's held-back run of samples to the bin sums `a` (bins × kBinFields) and totals `tot`.
  void add_run(int i, double* a, double* tot) const;
  void add_run(int i, Sampler& s) const;  // ... to the Sampler's block run_block_
  void end_run(int i);                    // before i's velocity or spin changes: its run goes to the spill
  void record(int i, int j, const Vec3& normal, const collision::BodyState& pre, const collision::BodyState& post,
              contact::ContactKind kind, collision::Regime regime, bool binary, double now, ContactLog& log) const;

  Scene scene_;
  collision::CollisionMap map_;
  event::VibratingWall wall_;
  double radius_ = 0.5, tc_pair_ = 0.0, tc_wall_ = 0.0;
  double phase_step_ = 0.0;  // verlet map: the DEM's dt, whose grid gives each collision its first-touch phase
  double first_touch_phase(double now) const;
  // Bottom-wall collisions are looked for up to here (beyond the stage plan's end): at a tiny g a
  // particle's return lies ~v/g ahead, and a search to it would cut ~4f v/g pieces (a hang at g = 1e-20).
  double horizon_ = 0.0;
  int columns_ = 0;          // per side
  double column_width_ = 0;  // L / columns_ ≥ d
  int layers_ = 1;           // per column; layer k holds k h ≤ z < (k + 1) h (the first and last open-ended)
  // Cell c = column · stride_ + layer + 1: each column has an empty ghost cell below its first
  // layer and above its last (stride_ = layers_ + 2), so a 3-layer scan needs no clipping.
  int stride_ = 3;
  int cell_at(int column, int layer) const { return column * stride_ + layer + 1; }
  int column_of(int cell) const { return cell / stride_; }
  int layer_of(int cell) const { return cell % stride_ - 1; }
  double layer_height_ = 0;  // h ≥ d

  // Per particle: the state at its own time t (lazy free flight), spin, cell, last collision.
  // Spins do not change in flight: they are kept in the synchronized state itself (no copy per sample).
  int n_ = 0;
  // What a candidate partner's test reads, in one cache line: the flight (position and velocity at
  // the particle's own time t) and the next particle of its cell's list (−1 at the end).
  struct alignas(64) Flight {
    Vec3 r;
    double t = 0.0;
    Vec3 v;
    std::int32_t next = -1;
  };
  std::vector<Flight> flight_;
  std::vector<Vec3>& spins() const { return synchronized_.spin; }
  std::vector<double> last_collision_;
  std::vector<std::int32_t> cell_;
  // The direction (Crossing) of the scheduled next crossing: a function of the stored state, kept
  // so that the crossing is not solved twice (recomputed by read_state).
  std::vector<std::uint8_t> crossing_direction_;  // 0..5: +x -x +y -y +z -z
  // The particles of each cell as a doubly linked list (most cells hold 0 or 1): head_ per cell,
  // Flight::next/previous_ per particle, −1 at the ends. Their order does not matter (calendar order).
  std::vector<std::int32_t> head_, previous_;
  // One bit per cell, set while the cell holds a particle (head_ ≥ 0), and 8 bytes of padding so that
  // any 3 adjacent bits are read with one unaligned 8-byte load: a scan visits the occupied cells of
  // its neighbourhood only (most cells are empty), without a branch per cell.
  std::vector<std::uint8_t> occupied_;
  void reset_cells();
  std::uint32_t occupied3(int cell) const;  // bits 0, 1, 2: cells cell − 1, cell, cell + 1
  event::EventCalendar calendar_;

  long pair_collisions_ = 0, wall_collisions_ = 0, crossings_ = 0, tc_model_events_ = 0;
  long events_ = 0;  // processed (not stale), in the whole run
  long events_this_process_ = 0, collisions_this_process_ = 0;

  // Sampling (sample()): between two changes of its velocity a particle's v_x, v_y and ω are
  // constant, so its consecutive samples in one profile bin are held back as a run — the bin, the
  // count and Σv_z, Σv_z² (v in U_0) — and added to the bin's sums once, when the particle changes
  // bin, collides (into spill_) or the sampling block ends (into the Sampler). The same samples
  // and bins as Sampler::add; sums grouped by run. All of it is checkpointed state.
  std::vector<std::int32_t> run_bin_, run_count_;
  std::vector<double> run_vz_, run_vz2_;
  std::vector<double> spill_;  // [bin][field] of the block run_block_
  double spill_totals_[3] = {0, 0, 0};
  int run_block_ = -1;                      // the sampling block of the runs and spill (−1: none)
  double inv_u0_ = 0.0, spin_scale_ = 0.0;  // sample_units(scene_), as the Sampler's

  mutable Particles synchronized_;  // the state at the clock's time, for samples and outputs
  // synchronized_ holds the state of `synchronized_version_` at `synchronized_time_` (a chunk asks
  // for it twice: the blow-up check and the sample). state_version_ changes with every change of
  // the stored flights (advance, start, read_state).
  long state_version_ = 0;
  mutable long synchronized_version_ = -1;
  mutable double synchronized_time_ = 0.0;
};

}  // namespace stickslip::bulk

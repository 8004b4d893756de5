#include "bulk/bed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace stickslip::bulk {

Bed::Bed(const Scene& scene) : scene_(scene) {
  validate(scene_);
  const Particles initial = initial_particles(scene_);
  engine_ = make_engine(scene_, &initial);
  log_.capacity = scene_.max_contact_records;
  sampler_.init(scene_, planned_samples());
  clock_.next_checkpoint = scene_.checkpoint_interval > 0 ? scene_.checkpoint_interval
                                                          : std::numeric_limits<double>::infinity();
}

long Bed::planned_steps() const {
  long n = 0;
  for (int s = 0; s < static_cast<int>(scene_.stages.size()); ++s) n += engine_->grid(s).quanta;
  return n;
}

long Bed::planned_samples() const {
  long n = 0;
  for (int s = 0; s < static_cast<int>(scene_.stages.size()); ++s)
    if (scene_.stages[s].sample) {
      const StageGrid g = engine_->grid(s);
      n += g.quanta / g.sample_every;
    }
  return n;
}

Vec3 Bed::momentum() const {
  Vec3 p;
  for (const auto& v : velocity()) p += scene_.law.mass * v;
  return p;
}

// The stage plan: each stage is advanced in chunks that end on its sampling instants, on the
// checkpoint times and on `stop_at_time` (rounded up to whole quanta), and at most max_chunk long.
bool Bed::run(const std::function<void(const Bed&)>& on_checkpoint,
              const std::function<void(const Progress&)>& on_progress, double stop_at_time) {
  using wall_clock = std::chrono::steady_clock;
  const auto t0 = wall_clock::now();
  auto last_report = t0;
  const double total_time = scene_.total_time();
  const long planned = planned_steps(), planned_samples_total = planned_samples();
  const long steps_at_start = clock_.total_steps;
  const int stages = static_cast<int>(scene_.stages.size());
  while (clock_.stage < stages) {
    const Stage& stage = scene_.stages[clock_.stage];
    const StageGrid g = engine_->grid(clock_.stage);
    if (clock_.step_in_stage >= g.quanta) {
      engine_->end_stage();
      clock_.stage_start_time += static_cast<double>(g.quanta) * g.quantum;
      clock_.time = clock_.stage_start_time;
      clock_.step_in_stage = 0;
      ++clock_.stage;
      continue;
    }
    const long every = g.sample_every;
    long chunk = std::min<long>(g.quanta - clock_.step_in_stage, g.max_chunk);
    if (stage.sample) chunk = std::min(chunk, every - clock_.step_in_stage % every);
    auto quanta_until = [&](double t) {
      return std::max(1L, static_cast<long>(std::ceil((t - clock_.time) / g.quantum - 1e-9)));
    };
    if (std::isfinite(clock_.next_checkpoint)) chunk = std::min(chunk, quanta_until(clock_.next_checkpoint));
    if (stop_at_time > 0) chunk = std::min(chunk, quanta_until(stop_at_time));
    engine_->advance(chunk, clock_, log_, stage.sample);
    if (stage.sample && clock_.step_in_stage % every == 0 && sampler_.samples < planned_samples_total) {
      const Particles& p = engine_->particles(clock_);
      sampler_.add(p.position, p.velocity, p.spin, wall_z(), scene_.base_velocity(), scene_.law.diameter);
    }
    if (clock_.time >= clock_.next_checkpoint - 1e-12 * std::max(1.0, clock_.time)) {
      clock_.next_checkpoint += scene_.checkpoint_interval;
      if (on_checkpoint) on_checkpoint(*this);
    }
    const auto now = wall_clock::now();
    if (on_progress && now - last_report > std::chrono::seconds(1)) {
      last_report = now;
      on_progress({clock_.time, total_time, clock_.stage, clock_.total_steps, planned,
                   clock_.total_steps - steps_at_start, std::chrono::duration<double>(now - t0).count()});
    }
    if (stop_at_time > 0 && clock_.time >= stop_at_time - 1e-12 * std::max(1.0, stop_at_time)) return false;
  }
  return true;
}

}  // namespace stickslip::bulk

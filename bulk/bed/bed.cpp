#include "bulk/bed/bed.hpp"

#include "bulk/bed/engines.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace stickslip::bulk {

Bed::Bed(const Scene& scene) : scene_(scene) {
  validate(scene_);
  const Particles initial = initial_particles(scene_);
  engine_ = make_engine(scene_, &initial);
  log_.capacity = scene_.max_contact_records;
  sampler_.init(scene_, planned_samples());
  clock_.next_checkpoint =
      scene_.checkpoint_interval > 0 ? scene_.checkpoint_interval : std::numeric_limits<double>::infinity();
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

Sampler Bed::sampler() const {
  Sampler view = sampler_;
  engine_->add_pending(view);
  return view;
}

void Bed::continue_with(EngineKind kind) {
  if (kind == scene_.engine) return;
  const StageGrid g = engine_->grid(clock_.stage);
  if (finished() || clock_.step_in_stage != g.quanta)
    throw contact::ParameterError("--set engine", std::string(to_string(kind)),
                                  "a change of engine at the end of a stage (stop the run with --stop-at at a "
                                  "stage's end, then restart with --set engine=...)");
  Scene next = scene_;
  next.engine = kind;
  validate(next, clock_.stage + 1);  // before anything changes: the step limits bind the stages to come
  const Particles now = engine_->particles(clock_);
  engine_->add_pending(sampler_);  // the next engine starts with nothing held back
  next_stage(g);
  scene_ = next;
  engine_ = make_engine(scene_, &now);
}

// The stage of grid `g` is over: the clock moves to the start of the next one.
void Bed::next_stage(const StageGrid& g) {
  engine_->end_stage();
  clock_.stage_start_time += static_cast<double>(g.quanta) * g.quantum;
  clock_.time = clock_.stage_start_time;
  clock_.step_in_stage = 0;
  ++clock_.stage;
}

void Bed::check_state() const { check_blow_up(scene_, engine_->particles(clock_), clock_); }

void check_blow_up(const Scene& scene, const Particles& p, const RunClock& clock) {
  const double m = scene.law.mass, R = 0.5 * scene.law.diameter;
  const double inertia = contact::kInertiaFactor * m * R * R;
  // One pass: a non-finite component anywhere makes the sum non-finite.
  double sum = 0.0, kinetic = 0.0;
  for (int i = 0; i < p.size(); ++i) {
    const double v2 = norm2(p.velocity[i]), w2 = norm2(p.spin[i]);
    kinetic += 0.5 * m * v2 + 0.5 * inertia * w2;
    sum += p.position[i].x + p.position[i].y + p.position[i].z;
  }
  sum += kinetic;
  const Stage& stage = scene.stages[std::min<int>(clock.stage, static_cast<int>(scene.stages.size()) - 1)];
  const std::string where =
      fmt::format("at t = {:.9g} (stage {}, dt = t_c/{:g})", clock.time, stage.name, stage.steps_per_tc);
  const std::string cause =
      "; likely cause: the time step is too large for k_n (a particle pressed by several contacts at once "
      "needs more steps_per_tc than one contact's stability limit) or k_n is too small for these speeds";
  if (!std::isfinite(sum)) {
    for (int i = 0; i < p.size(); ++i) {
      const Vec3 c[3] = {p.position[i], p.velocity[i], p.spin[i]};
      const char* what[3] = {"position", "velocity", "spin"};
      for (int k = 0; k < 3; ++k)
        if (!isfinite(c[k]))
          throw BlowUp(
              fmt::format("the bed blew up {}: particle {} has a {} that is not finite{}", where, i, what[k], cause));
    }
    throw BlowUp(fmt::format("the bed blew up {}: the kinetic energy is not finite{}", where, cause));
  }
  const double u = scene.velocity_unit();
  const double height = scene.top_wall_height - scene.wall_min();
  const double bound = kBlowUpEnergyFactor * m * (0.5 * u * u + scene.gravity * height);
  const double mean = p.size() > 0 ? kinetic / p.size() : 0.0;
  if (mean > bound) {
    int fastest = 0;
    for (int i = 1; i < p.size(); ++i)
      if (norm2(p.velocity[i]) > norm2(p.velocity[fastest])) fastest = i;
    throw BlowUp(
        fmt::format("the bed blew up {}: the mean kinetic energy per particle {:.6g} exceeds {:g} m(U^2/2 + g H) = "
                    "{:.6g}, the fastest particle {} has |v| = {:.6g}{}",
                    where, mean, kBlowUpEnergyFactor, bound, fastest, norm(p.velocity[fastest]), cause));
  }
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
      next_stage(g);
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
    const bool checkpoint_due = clock_.time >= clock_.next_checkpoint - 1e-12 * std::max(1.0, clock_.time);
    const bool stop_due = stop_at_time > 0 && clock_.time >= stop_at_time - 1e-12 * std::max(1.0, stop_at_time);
    if (g.check_every <= 1 || clock_.step_in_stage % g.check_every == 0 || clock_.step_in_stage >= g.quanta ||
        checkpoint_due || stop_due)
      check_state();
    if (stage.sample && clock_.step_in_stage % every == 0 && sampler_.samples() < planned_samples_total)
      engine_->sample(sampler_, clock_, wall_z());
    if (checkpoint_due) {
      clock_.next_checkpoint += scene_.checkpoint_interval;
      if (on_checkpoint) on_checkpoint(*this);
    }
    const auto now = wall_clock::now();
    if (on_progress && now - last_report > std::chrono::seconds(1)) {
      last_report = now;
      on_progress({clock_.time, total_time, clock_.stage, clock_.total_steps, planned,
                   clock_.total_steps - steps_at_start, std::chrono::duration<double>(now - t0).count()});
    }
    if (stop_due) return false;
  }
  return true;
}

}  // namespace stickslip::bulk

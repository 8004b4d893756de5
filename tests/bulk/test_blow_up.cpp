// Stability and blow-ups of the bed: the explicit stability limit refused before a run (the impact
// solver's, damping included) matches the soft engine's own integrator; a state that blows up
// stops the run with the time, the particle and the cause.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "bulk/bed/bed.hpp"
#include "bulk/soft/soft_engine.hpp"
#include "collision/solver/integrators.hpp"

namespace stickslip::bulk {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// One sphere resting on a still wall, pressed by gravity (δ_eq = m g/k_n), displaced by 1e-6 of
// δ_eq (so that an unstable
// mode grows a millionfold before the sphere leaves the wall): the normal mode ω_0 = √(k_n/m), damping ratio ζ =
// γ_n/(2ω_0) given directly. Velocity Verlet with the damping at half-step velocities is stable iff ω_0 dt < 2(√(1+ζ²)
// − ζ). Runs at dt = factor · dt_max (the soft engine's own step; validation is bypassed on purpose) and returns the
// largest |δ − δ_eq| over steps 19000–20000 over that of steps 1–50 (more than one beat of the mode near ω dt = 2)
// (infinite if the sphere was thrown out of the box).
double resting_sphere_growth(double zeta, double factor) {
  Scene s = default_scene();
  s.base_length = 4.0;
  s.number_density = 1.0 / 16.0;  // N = 1
  s.amplitude = 0.0;
  s.frequency = 0.0;
  s.gravity = 100.0;
  s.law.k_n = 1.0e4;
  s.law.mu = 0.0;
  s.law.damping_input = contact::DampingInput::gamma_per_unit_mass;
  const double omega_0 = std::sqrt(s.law.k_n / s.law.mass);  // wall contact: m_eff = m
  s.gamma_n_wall = 2.0 * zeta * omega_0;
  s.law.gamma_n = s.gamma_n_wall;  // unused: one sphere
  s.tc_contact = contact::ContactKind::wall;
  const double dt_max = collision::verlet_max_stable_dt(s.coefficients(contact::ContactKind::wall));
  EXPECT_NEAR(dt_max * omega_0, 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta), 1e-12);
  const double dt = factor * dt_max;
  s.stages = {Stage{"run", 1.0, s.contact_time() / dt, false}};
  s.top_wall_height = 100.0;
  const double delta_eq = s.law.mass * s.gravity / s.law.k_n, kick = 1e-6 * delta_eq;
  Particles p;
  p.position = {Vec3{2.0, 2.0, 0.5 - delta_eq - kick}};
  // The engine starts with the weight as the only force: this cancels its first half-kick.
  p.velocity = {Vec3{0.0, 0.0, 0.5 * dt * s.gravity}};
  p.spin = {Vec3{}};
  SoftEngine engine(s, &p);
  RunClock clock;
  ContactLog log;
  double early = 0.0, late = 0.0;
  try {
    for (long step = 1; step <= 20000; ++step) {
      engine.advance(1, clock, log, false);
      const double a = std::abs(engine.particles(clock).position[0].z - (0.5 - delta_eq));
      if (step <= 50) early = std::max(early, a);
      if (step > 19000) late = std::max(late, a);
    }
  } catch (const BlowUp&) {
    return std::numeric_limits<double>::infinity();
  }
  return late / early;
}

TEST(BedStability, TheDampedLimitIsTheSoftEnginesOwn) {
  for (double zeta : {0.0, 0.3, 0.8}) {
    EXPECT_LT(resting_sphere_growth(zeta, 0.97), 1.5) << "zeta " << zeta;
    EXPECT_GT(resting_sphere_growth(zeta, 1.03), 100.0) << "zeta " << zeta;
  }
}

// Issue defect 2: the scenes that blew up silently are refused before running, by the stage.
TEST(BedStability, StepsAboveTheLimitAreRefusedByName) {
  auto refused_name = [](const std::vector<std::string>& settings) -> std::string {
    nlohmann::json j = to_json(default_scene());
    for (const auto& a : settings) apply_setting(j, a);
    try {
      validate(scene_from_json(j));
    } catch (const contact::ParameterError& e) {
      EXPECT_TRUE(contains(e.what(), "stability")) << e.what();
      return e.name();
    }
    return "";
  };
  EXPECT_EQ(refused_name({"law.kappa=20", "law.mu=1e6"}), "stages.0.steps_per_tc");           // N > 13.1
  EXPECT_EQ(refused_name({"law.gamma_t_ratio=100", "law.mu=1e6"}), "stages.0.steps_per_tc");  // damped tangential
  EXPECT_EQ(refused_name({"law.e_n=1e-6", "stages.0.steps_per_tc=5"}), "stages.0.steps_per_tc");
  EXPECT_EQ(refused_name({"law.kappa=8", "stages.1.steps_per_tc=5"}), "stages.1.steps_per_tc");
  EXPECT_EQ(refused_name({}), "");
  // κ = 20 at μ > 0: the tangential mode ω_t = ω_0 √(7κ/2) sets the limit N > t_c ω_t/2(...).
  Scene s = default_scene();
  s.law.kappa = 20.0;
  const double limit = s.contact_time() / collision::verlet_max_stable_dt(s.coefficients(contact::ContactKind::pair));
  EXPECT_NEAR(limit, 13.1, 0.05);
}

Scene one_stage(double duration) {
  Scene s = default_scene();
  s.number_density = 2.0;
  s.base_length = 5.0;
  s.law.k_n = 1.0e4;
  s.top_wall_height = 100.0;
  s.initial_spacing = 1.2;
  s.stages = {Stage{"run", duration, 20.0, true}};
  return s;
}

TEST(BedBlowUp, ANonFiniteStateNamesTheParticleAndTheTime) {
  const Scene s = one_stage(1.0);
  Particles p = initial_particles(s);
  RunClock clock;
  clock.time = 0.25;
  EXPECT_NO_THROW(check_blow_up(s, p, clock));
  p.velocity[7].y = std::numeric_limits<double>::quiet_NaN();
  try {
    check_blow_up(s, p, clock);
    FAIL() << "NaN accepted";
  } catch (const BlowUp& e) {
    EXPECT_TRUE(contains(e.what(), "particle 7")) << e.what();
    EXPECT_TRUE(contains(e.what(), "velocity")) << e.what();
    EXPECT_TRUE(contains(e.what(), "t = 0.25")) << e.what();
    EXPECT_TRUE(contains(e.what(), "k_n")) << e.what();
  }
}

TEST(BedBlowUp, UnboundedKineticEnergyIsABlowUp) {
  const Scene s = one_stage(1.0);
  Particles p = initial_particles(s);
  RunClock clock;
  const double u = s.velocity_unit(), height = s.top_wall_height - s.wall_min();
  const double bound = kBlowUpEnergyFactor * (0.5 * u * u + s.gravity * height);
  // Particle 3 alone carries N times the bound: the mean exceeds it.
  p.velocity[3] = {0.0, 0.0, std::sqrt(2.0 * bound * p.size()) * 1.01};
  try {
    check_blow_up(s, p, clock);
    FAIL() << "energy accepted";
  } catch (const BlowUp& e) {
    EXPECT_TRUE(contains(e.what(), "particle 3")) << e.what();
    EXPECT_TRUE(contains(e.what(), "kinetic energy")) << e.what();
  }
  p.velocity[3] = {0.0, 0.0, std::sqrt(2.0 * bound * p.size()) * 0.5};
  EXPECT_NO_THROW(check_blow_up(s, p, clock));
}

// k_n = 100: spheres falling from the lattice overlap by more than d/2 (v_n/ω_0 ≈ 0.6 d).
TEST(BedBlowUp, AnOverlapBeyondHalfADiameterStopsTheRun) {
  Scene s = one_stage(2.0);
  s.law.k_n = 100.0;
  s.stages[0].steps_per_tc = 10;
  s.initial_spacing = 1.5;
  s.number_density = 4.0;
  Bed bed(s);
  try {
    bed.run({}, {});
    FAIL() << "no blow-up";
  } catch (const BlowUp& e) {
    EXPECT_TRUE(contains(e.what(), "overlaps")) << e.what();
    EXPECT_TRUE(contains(e.what(), "particle")) << e.what();
    EXPECT_TRUE(contains(e.what(), "t = ")) << e.what();
  }
}

}  // namespace
}  // namespace stickslip::bulk

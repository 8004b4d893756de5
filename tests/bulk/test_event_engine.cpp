// The event-driven engine of the bed (bulk/event/event_engine.hpp): conservation laws, closed-form
// bouncers, inelastic collapse, restart, and agreement with the soft DEM on a small scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "bulk/bed/bed.hpp"
#include "bulk/bed/engines.hpp"
#include "first_difference.hpp"
#include "bulk/event/event_engine.hpp"
#include "bulk/sampling/sampler.hpp"

namespace stickslip::bulk {
namespace {

// 72 spheres on a 6 d × 6 d base (Nd² = 2), one sampled stage.
Scene event_scene(double mu, double e_n, double amplitude, double duration) {
  Scene s = default_scene();
  s.engine = EngineKind::event;
  s.number_density = 2.0;
  s.base_length = 6.0;
  s.amplitude = amplitude;
  s.law.mu = mu;
  s.law.e_n = e_n;
  s.top_wall_height = 200.0;
  s.initial_spacing = 1.2;
  s.stages = {Stage{"run", duration, 100.0, true}};
  s.sample_interval = 0.05;
  s.blocks = 4;
  return s;
}

// Smooth elastic spheres (e_n = 1, μ = 0: the map is e_n = 1, β = −1) on a fixed wall: every
// collision conserves energy, and flights are exact parabolas, so the total energy (kinetic +
// gravitational) is conserved to round-off.
TEST(EventEngine, ElasticSmoothBedOnAFixedWallConservesEnergyToRoundOff) {
  Scene s = event_scene(0.0, 1.0, 0.0, 50.0);
  s.frequency = 0.0;
  s.initial_speed = 3.0;  // U_0 = 0, so the initial rms speed is 3 √(gd)
  Bed bed(s);
  const double e0 = bed.total_energy();
  bed.run({}, {});
  const auto& engine = dynamic_cast<const EventEngine&>(bed.engine());
  EXPECT_GT(engine.collisions(), 1000);
  // Collisions of the TC model (within t_c of a particle's previous one: ~1% of them in the dense
  // layer near the wall) are elastic and smooth as well.
  EXPECT_LT(engine.tc_model_events(), engine.collisions() / 20);
  EXPECT_LT(std::abs(bed.total_energy() - e0), 1e-10 * std::abs(e0));
}

// Every recorded pair collision conserves linear momentum and angular momentum about the contact
// point exactly (up to round-off): m(Δv_i + Δv_j) = 0 and −m d n̂ × Δv_i + I(Δω_i + Δω_j) = 0.
TEST(EventEngine, PairCollisionsConserveLinearAndAngularMomentum) {
  Scene s = event_scene(0.5, 0.9, 0.5, 5.0);
  s.law.kappa = 0.75;
  Bed bed(s);
  bed.run({}, {});
  const double m = s.law.mass, d = s.law.diameter, inertia = contact::kInertiaFactor * m * 0.25 * d * d;
  long pairs = 0;
  for (const auto& r : bed.contact_records()) {
    if (r.j < 0) continue;
    ++pairs;
    const Vec3 dvi = r.post.v_i - r.pre.v_i, dvj = r.post.v_j - r.pre.v_j;
    const Vec3 dwi = r.post.omega_i - r.pre.omega_i, dwj = r.post.omega_j - r.pre.omega_j;
    const double scale = norm(r.pre.v_i) + norm(r.pre.v_j) + d * (norm(r.pre.omega_i) + norm(r.pre.omega_j));
    EXPECT_LT(norm(m * (dvi + dvj)), 1e-13 * m * scale);
    EXPECT_LT(norm(-m * d * cross(r.normal, dvi) + inertia * (dwi + dwj)), 1e-13 * m * d * scale);
    // The map's outcome is what was applied: e_n and β measured from pre/post are the map's.
    if (r.binary) {
      const auto p =
          dynamic_cast<const EventEngine&>(bed.engine()).map().at(contact::ContactKind::pair, r.impact_angle_deg);
      EXPECT_NEAR(r.e_n, p.e_n, 1e-9);
      if (r.impact_angle_deg > 1e-3) {
        EXPECT_NEAR(r.beta, p.beta, 1e-8);
      }
    }
  }
  EXPECT_GT(pairs, 100);
}

// With the verlet map each collision takes the DEM's outcome at its own first-touch phase
// P = frac(t/dt) on the soft DEM's time grid (dt = t_c/N of tc_contact), not a mean over phases:
// every recorded binary collision's e_n and β are the map's at (γ, P), and the phases are spread
// uniformly over the step (mean 1/2, variance 1/12).
TEST(EventEngine, VerletMapCollisionsTakeTheOutcomeAtTheirFirstTouchPhase) {
  Scene s = event_scene(10.0, 0.95, 0.5, 3.0);
  s.law.kappa = 0.75;
  s.tc_contact = contact::ContactKind::wall;
  s.event_map = EventMap::verlet;
  s.event_map_steps_per_tc = 10.0;
  Bed bed(s);
  bed.run({}, {});
  const auto& map = dynamic_cast<const EventEngine&>(bed.engine()).map();
  ASSERT_TRUE(map.phase_resolved());
  const double dt = s.contact_time() / s.event_map_steps_per_tc;
  long checked = 0;
  double sum = 0, sum2 = 0;
  for (const auto& r : bed.contact_records()) {
    if (!r.binary || r.impact_angle_deg < 1e-3) continue;
    const double x = r.t_start / dt, phase = x - std::floor(x);
    const auto kind = r.j < 0 ? contact::ContactKind::wall : contact::ContactKind::pair;
    const auto p = map.at(kind, r.impact_angle_deg, phase);
    EXPECT_NEAR(r.e_n, p.e_n, 1e-9) << r.t_start;
    EXPECT_NEAR(r.beta, p.beta, 1e-8) << r.t_start;
    sum += phase;
    sum2 += phase * phase;
    ++checked;
  }
  ASSERT_GT(checked, 500);
  const double mean = sum / checked, var = sum2 / checked - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4.0 * std::sqrt(1.0 / 12 / checked));
  EXPECT_NEAR(var, 1.0 / 12, 0.01);
}

// A smooth sphere dropped on a fixed plate (e_n = e, μ = 0) from rest at height z_0: bounce k is
// at t_k = t_1 + (2 e v_1/g)(1 − e^(k−1))/(1 − e), v_1 = √(2 g (z_0 − R)), t_1 = v_1/g — the
// inelastic collapse of the bouncing ball at t_∞ = t_1 + 2 e v_1/(g(1 − e)). The engine follows the
// closed form bounce by bounce until an interval 2 e^(k−1) v_1/g falls below t_c; from that bounce
// on the TC model makes the bounces elastic (no collapse: the run ends, tc_model_events counted).
TEST(EventEngine, BouncingBallFollowsTheClosedFormUntilTheTcModelTakesOver) {
  Scene s = event_scene(0.0, 0.5, 0.0, 0.0);
  s.base_length = 4.0;
  s.number_density = 1.0 / 16.0;  // N = 1
  s.frequency = 0.0;
  s.initial_speed = 0.0;
  s.initial_spacing = 1.5;
  s.law.k_n = 1e4;  // t_c(wall) ≈ 0.031: the TC model takes over after a few bounces
  s.stages = {Stage{"drop", 10.0, 100.0, true}};
  s.sample_interval = 0.01;
  Bed bed(s);
  ASSERT_EQ(bed.position().size(), 1u);
  const double z0 = bed.position()[0].z, e = 0.5, g = 1.0;
  const double v1 = std::sqrt(2.0 * g * (z0 - 0.5)), t1 = v1 / g;
  bed.run({}, {});
  const double tc_wall = contact::timescales(s.law, contact::ContactKind::wall).contact_duration(s.law.end_rule);
  int first_tc = 2;
  while (2.0 * std::pow(e, first_tc - 1) * v1 / g >= tc_wall) ++first_tc;
  int k = 0;
  for (const auto& r : bed.contact_records()) {
    ++k;
    if (!r.binary) break;
    const double expected = t1 + (2.0 * e * v1 / g) * (1.0 - std::pow(e, k - 1)) / (1.0 - e);
    EXPECT_NEAR(r.t_start, expected, 1e-12 * expected) << "bounce " << k;
    EXPECT_NEAR(r.e_n, e, 1e-12);
  }
  EXPECT_EQ(k, first_tc) << "the first elastic bounce";
  const auto& engine = dynamic_cast<const EventEngine&>(bed.engine());
  EXPECT_GT(engine.tc_model_events(), 100);
  EXPECT_GE(bed.position()[0].z, 0.5 - 1e-12);  // never through the wall
}

// Same seed → same state; run to T versus run to T/2, checkpoint, restore, run to T: bitwise equal.
TEST(EventEngine, RestartContinuesBitwiseIdentically) {
  Scene s = event_scene(0.5, 0.9, 0.5, 3.0);
  s.stages = {Stage{"equilibrate", 1.5, 10.0, false}, Stage{"sample", 1.5, 10.0, true}};
  Bed full(s), again(s);
  full.run({}, {});
  again.run({}, {});
  EXPECT_EQ(first_difference(full.serialize(), again.serialize()), -1);
  Bed first(s);
  EXPECT_FALSE(first.run({}, {}, 2.1));
  Bed resumed = Bed::deserialize(first.serialize());
  EXPECT_TRUE(resumed.run({}, {}));
  EXPECT_GT(full.contact_records().size(), 50u);
  EXPECT_EQ(first_difference(full.serialize(), resumed.serialize()), -1);
}

// The event engine's sample holds back each particle's run of samples in one bin (a sum per run
// instead of per sample): over 4 blocks, with collisions and bin changes inside runs, its profile
// sums and totals equal those of Sampler::add on the synchronized state at the same instants to
// round-off; the samples and block counts exactly.
TEST(EventEngine, HeldBackSamplesEqualThePlainSamplerToRoundOff) {
  Scene s = event_scene(0.5, 0.9, 0.5, 2.0);
  const Particles initial = initial_particles(s);
  EventEngine engine(s, &initial);
  const long planned = 40;
  Sampler held, plain;
  held.init(s, planned);
  plain.init(s, planned);
  RunClock clock;
  ContactLog log;
  for (long k = 0; k < planned; ++k) {
    engine.advance(1, clock, log, true);
    const double z_wall = s.wall_position(clock.time);
    engine.sample(held, clock, z_wall);
    engine.Engine::sample(plain, clock, z_wall);  // Sampler::add
  }
  ASSERT_GT(engine.collisions(), 100);
  EXPECT_EQ(held.samples(), plain.samples());
  EXPECT_EQ(held.block_samples(), plain.block_samples());
  Sampler before = held;
  engine.add_pending(held);
  EXPECT_NE(before.sums(), held.sums());  // something was held back
  ASSERT_EQ(held.sums().size(), plain.sums().size());
  double largest = 0;
  for (double a : plain.sums()) largest = std::max(largest, std::abs(a));
  for (std::size_t k = 0; k < plain.sums().size(); ++k)
    ASSERT_NEAR(held.sums()[k], plain.sums()[k], 1e-13 * largest) << "field " << k % kBinFields << " of entry " << k;
  for (std::size_t k = 0; k < plain.totals().size(); ++k)
    EXPECT_NEAR(held.totals()[k], plain.totals()[k], 1e-13 * std::abs(plain.totals()[k])) << k;
  // Counts are sums of small integers: exact.
  for (std::size_t k = 0; k < plain.sums().size(); k += kBinFields) EXPECT_EQ(held.sums()[k], plain.sums()[k]);
  // The held-back runs are in the engine's units: a sampler of a scene of another velocity unit is refused.
  Scene other = s;
  other.amplitude = 2.0 * s.amplitude;
  Sampler foreign;
  foreign.init(other, planned);
  EXPECT_THROW(engine.sample(foreign, clock, s.wall_position(clock.time)), std::logic_error);
  EXPECT_EQ(foreign.samples(), 0);
}

TEST(EventEngine, CorruptCheckpointIsRefused) {
  Bed bed(event_scene(0.5, 0.9, 0.5, 0.5));
  bed.run({}, {});
  std::string bytes = bed.serialize();
  bytes[bytes.size() / 3] ^= 0x20;
  EXPECT_THROW(Bed::deserialize(bytes), std::runtime_error);
}

}  // namespace
}  // namespace stickslip::bulk

namespace stickslip::bulk {
namespace {

// The event engine's twin of a soft-DEM scene: the same scene, with the verlet map at N steps per t_c.
Scene verlet_event_twin(const Scene& soft, double steps_per_tc) {
  Scene e = soft;
  e.engine = EngineKind::event;
  e.event_map = EventMap::verlet;
  e.event_map_steps_per_tc = steps_per_tc;
  return e;
}

// The two engines on the same small scene and initial state (256 spheres, Nd² = 4, k_n = 1e6,
// the soft DEM at t_c/20, the event engine with the verlet map at that dt): the whole-bed
// K_N = Σ½|v|²/Σ(Î/2)|Ω|² within 4 combined block errors and the T_z profile within χ²/bin < 4 over
// the bins with ≥ 1000 particle-samples. Seeds 1, 2, 3 gave ΔK_N/σ = +1.2, −0.6, −1.5 and χ²/bin
// 0.24, 1.27, 1.42 (bench/bed/compare_engines.py on the same runs through the CLI). The height
// average K is not compared: here it is 0.08–0.21 higher in the soft DEM (1.2–3.8σ), with a median
// pair β 0.961–0.972 against the map's 0.978–0.984 — at k_n = 1e6 a contact lasts 2e-3, so the
// frozen-normal map is not exact; at the default k_n = 1e8 see bulk/README.md "Event-driven engine".
TEST(EventEngineValidation, ShortRunAgreesWithTheSoftDemOnASmallScene) {
  Scene s = default_scene();
  s.number_density = 4.0;
  s.base_length = 8.0;
  s.law.k_n = 1e6;
  s.law.e_n = 0.9;
  s.top_wall_height = 100.0;
  s.initial_spacing = 1.2;
  s.stages = {Stage{"equilibrate", 20.0, 20.0, false}, Stage{"sample", 40.0, 20.0, true}};
  s.sample_interval = 0.02;
  s.blocks = 8;
  const Scene e = verlet_event_twin(s, 20.0);
  Bed soft(s), event(e);
  soft.run({}, {});
  event.run({}, {});
  const BedStatistics a = analyse(soft.sampler(), s, s.sample_interval, soft.median_pair_beta());
  const BedStatistics b = analyse(event.sampler(), e, e.sample_interval, event.median_pair_beta());
  const double sigma = std::hypot(a.K_number_weighted_stderr, b.K_number_weighted_stderr);
  RecordProperty("dK_N_over_sigma", std::to_string((b.K_number_weighted - a.K_number_weighted) / sigma));
  EXPECT_LT(std::abs(b.K_number_weighted - a.K_number_weighted), 4.0 * sigma)
      << "soft " << a.K_number_weighted << " +- " << a.K_number_weighted_stderr << ", event " << b.K_number_weighted
      << " +- " << b.K_number_weighted_stderr;
  double chi2 = 0;
  int bins = 0;
  for (std::size_t k = 0; k < std::min(a.profile.size(), b.profile.size()); ++k) {
    if (a.profile[k].count < 1000 || b.profile[k].count < 1000) continue;
    if (a.profile_stderr[k].count < 2 || b.profile_stderr[k].count < 2) continue;
    const double var = std::pow(a.profile_stderr[k].T[2], 2) + std::pow(b.profile_stderr[k].T[2], 2);
    chi2 += std::pow(a.profile[k].T[2] - b.profile[k].T[2], 2) / var;
    ++bins;
  }
  ASSERT_GT(bins, 10);
  RecordProperty("chi2_per_bin_Tz", std::to_string(chi2 / bins));
  EXPECT_LT(chi2 / bins, 4.0) << bins << " bins";
}

// Quartiles of β of the recorded binary pair contacts.
std::array<double, 3> pair_beta_quartiles(const Bed& bed) {
  std::vector<double> beta;
  for (const auto& r : bed.contact_records())
    if (r.binary && r.j >= 0) beta.push_back(r.beta);
  std::sort(beta.begin(), beta.end());
  if (beta.empty()) return {NAN, NAN, NAN};
  return {beta[beta.size() / 4], beta[beta.size() / 2], beta[3 * beta.size() / 4]};
}

// At the paper's equilibration step (t_c/10 of the wall contact) a sticking contact's β depends
// almost only on its number of steps, n or n + 1 by its first-touch phase: κ = 3/4, μ = 10 gives
// β = −0.777 for most phases, so the soft DEM's pair β has q1 = q2 = −0.777. A map of the mean over
// phases put them at −0.70 (a value no DEM contact has) and K_N 34% too high in the default bed;
// the phase-resolved map gives each collision the outcome at its phase. 256 spheres, k_n = 1e8,
// 5 units to equilibrate and 20 sampled (~1000 binary pair contacts): seeds 1, 2 gave soft
// q1/q2/q3 = −0.777/−0.777/−0.632 and −0.777/−0.777/−0.634, the event engine −0.777/−0.777/−0.635
// and −0.777/−0.777/−0.625.
TEST(EventEngineValidation, PairBetaQuartilesAtTheEquilibrationStepAreTheSoftDems) {
  Scene s = default_scene();
  s.base_length = 8.0;
  s.law.kappa = 0.75;
  s.law.mu = 10.0;
  s.tc_contact = contact::ContactKind::wall;
  s.top_wall_height = 100.0;
  s.initial_spacing = 1.2;
  s.stages = {Stage{"equilibrate", 5.0, 10.0, false}, Stage{"sample", 20.0, 10.0, true}};
  const Scene e = verlet_event_twin(s, 10.0);
  Bed soft(s), event(e);
  soft.run({}, {});
  event.run({}, {});
  const auto a = pair_beta_quartiles(soft), b = pair_beta_quartiles(event);
  for (int q = 0; q < 3; ++q) RecordProperty("dbeta_q" + std::to_string(q + 1), std::to_string(b[q] - a[q]));
  EXPECT_NEAR(a[1], -0.777, 0.002);  // the soft DEM's own mode (stickslip impact at N = 7.07, most phases)
  EXPECT_NEAR(b[0], a[0], 0.01);
  EXPECT_NEAR(b[1], a[1], 0.01);
  EXPECT_NEAR(b[2], a[2], 0.03);
}

}  // namespace
}  // namespace stickslip::bulk

namespace stickslip::bulk {
namespace {

// Defect: a scene of ~1e7 spheres under a 4 GB limit ran 19 s, then died of std::bad_alloc. The
// estimate refuses it by name before anything is allocated; the default scene passes.
TEST(BedMemory, SceneTooLargeForTheMemoryIsRefusedBeforeAllocating) {
  Scene big = default_scene();
  big.number_density = 24.0;
  big.base_length = 632.0;  // N = 9.6e6, within validate's 1e7
  for (EngineKind e : {EngineKind::soft, EngineKind::event}) {
    big.engine = e;
    try {
      require_memory(big, 4000000000ULL);
      FAIL() << "1e7 spheres accepted in 4 GB";
    } catch (const contact::ParameterError& err) {
      EXPECT_EQ(err.name(), "number_density");
    }
  }
  Scene def = default_scene();
  EXPECT_NO_THROW(require_memory(def, 4000000000ULL));
  EXPECT_LT(estimated_memory_bytes(def), 100000000ULL);
  EXPECT_GT(available_memory_bytes(), 0ULL);
}

}  // namespace
}  // namespace stickslip::bulk

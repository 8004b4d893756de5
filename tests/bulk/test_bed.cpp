// Physics and bookkeeping tests of the vibrated bed (bulk/), small scenes at small k_n.
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <memory>
#include <numbers>
#include <nlohmann/json.hpp>

#include "bulk/bed/bed.hpp"
#include "first_difference.hpp"
#include "bulk/io/output.hpp"
#include "bulk/sampling/sampler.hpp"

namespace stickslip::bulk {
namespace {

// 50 spheres on a 5 d × 5 d base, k_n = 1e4 (t_c ≈ 0.022 √(d/g)), one stage.
Scene small_scene(double mu, double e_n, double amplitude, double duration, double steps_per_tc = 20.0) {
  Scene s = default_scene();
  s.number_density = 2.0;
  s.base_length = 5.0;
  s.amplitude = amplitude;
  s.law.k_n = 1.0e4;
  s.law.mu = mu;
  s.law.e_n = e_n;
  s.top_wall_height = 100.0;
  s.initial_spacing = 1.2;
  s.stages = {Stage{"run", duration, steps_per_tc, true}};
  s.sample_interval = 0.05;
  s.blocks = 4;
  return s;
}

TEST(BedScene, DefaultFileIsTheBuiltInDefault) {
  const Scene file = load_scene(std::string(STICKSLIP_SOURCE_DIR) + "/bulk/scene/scenes/default.json");
  EXPECT_EQ(to_json(file), to_json(default_scene()));
  EXPECT_EQ(file.particle_count(), 1600);
}

TEST(BedScene, BadSettingsAreRefusedWithTheirName) {
  nlohmann::json j = to_json(default_scene());
  EXPECT_THROW(apply_setting(j, "law.nonexistent=1"), contact::ParameterError);
  EXPECT_THROW(apply_setting(j, "law.mu=abc"), contact::ParameterError);
  EXPECT_THROW(apply_setting(j, "stages.7.duration=1"), contact::ParameterError);
  apply_setting(j, "law.mu=-1");
  try {
    validate(scene_from_json(j));
    FAIL() << "mu = -1 accepted";
  } catch (const contact::ParameterError& e) {
    EXPECT_EQ(e.name(), "law.mu");  // the key as written in the scene
  }
  j = to_json(default_scene());
  apply_setting(j, "skin=0");
  EXPECT_THROW(validate(scene_from_json(j)), contact::ParameterError);
}

// Frictionless, elastic (e_n = 1, μ = 0), fixed wall (A = 0): velocity Verlet conserves the total
// energy (kinetic + gravitational + springs) up to its bounded O(dt²) oscillation.
TEST(BedPhysics, FrictionlessElasticBedWithFixedWallConservesEnergy) {
  Scene s = small_scene(0.0, 1.0, 0.0, 20.0, 50.0);
  s.initial_speed = 0.0;
  s.frequency = 0.0;
  s.checkpoint_interval = 0.5;
  Bed bed(s);
  const double e0 = bed.total_energy();
  double worst = 0;
  bed.run([&](const Bed& b) { worst = std::max(worst, std::abs(b.total_energy() - e0) / std::abs(e0)); }, {});
  worst = std::max(worst, std::abs(bed.total_energy() - e0) / std::abs(e0));
  EXPECT_GT(bed.contacts_ended(), 100);  // the bed did collide
  EXPECT_LT(worst, 1e-4) << "relative energy drift";
  RecordProperty("relative_energy_error", std::to_string(worst));
}

// Pair forces are equal and opposite and a frictionless wall pushes along z only: the horizontal
// momentum stays at its initial value (zero) to round-off; μ = 0 compiles rotation out: ω ≡ 0.
TEST(BedPhysics, FrictionlessVibratedBedKeepsZeroHorizontalMomentumAndNoRotation) {
  Scene s = small_scene(0.0, 0.9, 0.5, 10.0);
  s.initial_energy_ratio = 0.5;  // ignored without friction
  Bed bed(s);
  const Vec3 p0 = bed.momentum();
  EXPECT_LT(std::abs(p0.x) + std::abs(p0.y), 1e-12);
  bed.run({}, {});
  EXPECT_GT(bed.contacts_ended(), 100);
  const Vec3 p = bed.momentum();
  double scale = 0;
  for (const auto& v : bed.velocity()) scale += norm(v);
  EXPECT_LT(std::abs(p.x), 1e-12 * scale);
  EXPECT_LT(std::abs(p.y), 1e-12 * scale);
  for (const auto& w : bed.omega()) {
    EXPECT_EQ(w.x, 0.0);
    EXPECT_EQ(w.y, 0.0);
    EXPECT_EQ(w.z, 0.0);
  }
  // Profile error bars: populated bins have one value per block and a positive standard error
  // (this short run from a lattice is a transient, so the error need not be small); rotation is
  // absent, so its errors are exactly zero.
  const BedStatistics st = analyse(bed.sampler(), s, s.sample_interval, bed.median_pair_beta());
  ASSERT_EQ(st.profile_stderr.size(), st.profile.size());
  int checked = 0;
  for (std::size_t k = 0; k < st.profile.size(); ++k) {
    if (st.profile[k].count < 100) continue;
    ++checked;
    const ProfileRow& e = st.profile_stderr[k];
    EXPECT_EQ(e.count, s.blocks);
    EXPECT_GT(e.T[2], 0.0);
    EXPECT_EQ(e.TR[0], 0.0);
  }
  EXPECT_GT(checked, 3);
}

// Eq. (6), T_o = √2 U_0²/(π Nd²(1 − e_n²)), is the leading order in ε = Nd²(1 − e_n²) of the
// energy balance between an elastic vibrating base and inelastic, smooth particles. Here ε = 0.19
// (Nd² = 1, e_n = 0.9, μ = 0, walls elastic: γ_n,wall = 0), k_n = 1e5, 100 spheres on 10 d × 10 d,
// 400 time units to settle (T_o ≈ 120 g d: flights of ~15 √(d/g)) and 300 sampled. Three seeds
// gave U_0²/T_o_fit over eq. (6) = 0.97, 0.89, 0.82 (block standard error ≈ 7%); at ε = 0.76 the
// ratio is 4.3 (higher orders in ε), so 30% is a real bound.
TEST(BedPhysics, DiluteSmoothBedFollowsEq6) {
  Scene s = default_scene();
  s.number_density = 1.0;
  s.base_length = 10.0;
  s.law.k_n = 1.0e5;
  s.law.mu = 0.0;
  s.law.e_n = 0.9;
  s.law.damping_input = contact::DampingInput::gamma_per_unit_mass;
  const double zeta = contact::damping_ratio_for_restitution(0.9);
  s.law.gamma_n = 2.0 * zeta * std::sqrt(s.law.k_n / (0.5 * s.law.mass));  // pair contacts: e_n = 0.9
  s.gamma_n_wall = 0.0;                                                    // elastic base
  s.stages = {Stage{"settle", 400.0, 10.0, false}, Stage{"sample", 300.0, 10.0, true}};
  Bed bed(s);
  bed.run({}, {});
  const BedStatistics st = analyse(bed.sampler(), s, s.sample_interval, bed.median_pair_beta());
  const double u0 = s.base_velocity(), eps = s.number_density * (1.0 - 0.9 * 0.9);
  const double ratio = (u0 * u0 / st.T_o_fit) / (std::numbers::pi / std::sqrt(2.0) * eps);
  RecordProperty("U0sq_over_To_over_eq6", std::to_string(ratio));
  EXPECT_GT(st.T_o_fit_stderr, 0.0);
  EXPECT_LT(st.T_o_fit_stderr, 0.15 * st.T_o_fit);
  EXPECT_NEAR(ratio, 1.0, 0.3) << "T_o_fit " << st.T_o_fit << " +- " << st.T_o_fit_stderr << ", eq. (6) " << st.T_o_eq6;
  EXPECT_NEAR(st.T_o_eq6, std::sqrt(2.0) * u0 * u0 / (std::numbers::pi * eps), 1e-9 * st.T_o_eq6);
}

TEST(BedRun, SameSeedSameStateDifferentSeedDifferentState) {
  Scene s = small_scene(0.5, 0.9, 0.5, 2.0);
  Bed a(s), b(s);
  a.run({}, {});
  b.run({}, {});
  EXPECT_EQ(first_difference(a.serialize(), b.serialize()), -1);
  s.seed = 2;
  Bed c(s);
  c.run({}, {});
  EXPECT_NE(first_difference(a.serialize(), c.serialize()), -1);
}

// Portable determinism: the initial state comes from GSL's MT19937 (its own reference: the 1000th
// output for seed 4357 is 1186927261) through gsl_rng_uniform, the same on every platform — the
// first particle's x jitter is the first uniform draw of the scene's seed.
TEST(BedRun, TheInitialStateIsDrawnFromGslMt19937) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 4357);
  unsigned long value = 0;
  for (int k = 0; k < 1000; ++k) value = gsl_rng_get(rng.get());
  EXPECT_EQ(value, 1186927261ul);
  Scene s = small_scene(0.5, 0.9, 0.5, 1.0);
  s.seed = 12345;
  const Particles p = initial_particles(s);
  gsl_rng_set(rng.get(), 12345);
  const int per_row = static_cast<int>(std::floor(s.base_length / s.initial_spacing));
  const double spacing = s.base_length / per_row, free_gap = 0.5 * (s.initial_spacing - s.law.diameter);
  EXPECT_EQ(p.position[0].x, 0.5 * spacing + free_gap * (gsl_rng_uniform(rng.get()) - 0.5));
  EXPECT_EQ(p.position[0].y, 0.5 * spacing + free_gap * (gsl_rng_uniform(rng.get()) - 0.5));
  // A seed outside GSL's 32-bit range would alias another: refused.
  s.seed = 1ull << 32;
  EXPECT_THROW(validate(s), contact::ParameterError);
}

// Run to T versus run to T/2, checkpoint, restore, run to T: bitwise the same state (positions,
// velocities, histories, samples, contact records), with friction and a stage change.
TEST(BedRun, RestartContinuesBitwiseIdentically) {
  Scene s = small_scene(0.5, 0.9, 0.5, 1.5);
  s.stages = {Stage{"equilibrate", 1.0, 10.0, false}, Stage{"sample", 1.0, 20.0, true}};
  Bed full(s);
  full.run({}, {});
  Bed first(s);
  EXPECT_FALSE(first.run({}, {}, 1.3));
  const std::string bytes = first.serialize();
  Bed resumed = Bed::deserialize(bytes);
  EXPECT_TRUE(resumed.run({}, {}));
  EXPECT_GT(full.contact_records().size(), 10u);
  EXPECT_EQ(first_difference(full.serialize(), resumed.serialize()), -1);
}

// A record of the run holds its own samples: continuing the run (and asking for the samples again)
// does not change a record taken earlier.
TEST(BedRun, ARecordTakenMidRunKeepsItsSamples) {
  Scene s = small_scene(0.5, 0.9, 0.5, 1.0);
  Bed bed(s);
  EXPECT_FALSE(bed.run({}, {}, 0.5));
  const RunRecord early = record_of(bed);
  const long samples = early.sampler.samples();
  const std::vector<double> acc = early.sampler.sums();
  ASSERT_GT(samples, 0);
  EXPECT_TRUE(bed.run({}, {}));
  const RunRecord late = record_of(bed);
  EXPECT_GT(late.sampler.samples(), samples);
  EXPECT_EQ(early.sampler.samples(), samples);
  EXPECT_EQ(early.sampler.sums(), acc);
}

TEST(BedRun, CorruptCheckpointIsRefused) {
  Bed bed(small_scene(0.5, 0.9, 0.5, 0.2));
  bed.run({}, {});
  const std::string good = bed.serialize();
  EXPECT_NO_THROW(Bed::deserialize(good));
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_THROW(Bed::deserialize(flipped), std::runtime_error);
  EXPECT_THROW(Bed::deserialize(good.substr(0, good.size() - 9)), std::runtime_error);
  std::string magic = good;
  magic[0] = 'X';
  EXPECT_THROW(Bed::deserialize(magic), std::runtime_error);
  std::string version = good;
  version[8] = 99;
  EXPECT_THROW(Bed::deserialize(version), std::runtime_error);
}

}  // namespace
}  // namespace stickslip::bulk

namespace stickslip::bulk {
namespace {

// The bed's β against the impact solver's at the contact's own impact angle, same integrator
// (velocity Verlet) and dt = t_c/100: binary pair contacts of a vibrated bed.
TEST(BedValidation, BinaryPairBetaMatchesTheImpactSolver) {
  Scene s = small_scene(0.5, 0.95, 0.5, 0.0);
  s.law.k_n = 1.0e5;
  s.number_density = 3.0;
  s.base_length = 6.0;
  s.stages = {Stage{"equilibrate", 5.0, 10.0, false}, Stage{"sample", 3.0, 100.0, true}};
  Bed bed(s);
  bed.run({}, {});
  std::vector<double> errors;
  long regimes = 0, regimes_agree = 0, gross = 0;
  for (const auto& r : bed.contact_records()) {
    if (!r.binary || r.j < 0 || r.impact_angle_deg < 1.0 || r.impact_angle_deg > 89.0) continue;
    collision::ImpactSetup setup;
    setup.law = s.law;
    setup.contact = contact::ContactKind::pair;
    setup.angle_deg = r.impact_angle_deg;
    collision::IntegratorSettings is;
    is.integrator = collision::Integrator::verlet;
    is.steps_per_tc = 100.0;
    is.phase = 0.5;
    const auto table = collision::solve_impact(setup, is);
    errors.push_back(std::abs(r.beta - table.beta));
    ++regimes;
    if (r.regime == table.regime) ++regimes_agree;
    if (table.regime == collision::Regime::gross_sliding) ++gross;
  }
  ASSERT_GT(errors.size(), 100u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], p90 = errors[errors.size() * 9 / 10];
  RecordProperty("median_abs_beta_error", std::to_string(median));
  RecordProperty("p90_abs_beta_error", std::to_string(p90));
  EXPECT_LT(median, 0.02);
  EXPECT_LT(p90, 0.1);
  // The regime comes from the contact's own stick/slide log; it must be the impact solver's.
  EXPECT_GT(gross, 10);
  EXPECT_GE(regimes_agree, regimes * 95 / 100) << regimes_agree << " of " << regimes;
}

}  // namespace
}  // namespace stickslip::bulk

namespace stickslip::bulk {
namespace {

// append_contact_row formats with std::to_chars (common/csv.hpp); the text must be what fprintf's %d, %.9g and %.6f
// give (the format contacts.csv has always had), for ordinary, tiny, huge, signed-zero and
// non-finite values.
std::string printf_row(const ContactRecord& r) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  const char* kind = r.j >= 0 ? "pair" : (r.j == kBottomWall ? "bottom_wall" : "top_wall");
  std::fprintf(f, "%d,%d,%s,%.9g,%.9g,%.9g,%.9g,%.9g", r.i, r.j, kind, r.t_start, r.t_end, r.normal.x, r.normal.y,
               r.normal.z);
  for (const collision::BodyState* s : {&r.pre, &r.post})
    for (const Vec3* v : {&s->v_i, &s->v_j, &s->omega_i, &s->omega_j})
      std::fprintf(f, ",%.9g,%.9g,%.9g", v->x, v->y, v->z);
  std::fprintf(f, ",%.9g,%.6f,%.9g,%.9g,%d,%s,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r.speed, r.impact_angle_deg, r.e_n,
               r.beta, r.binary ? 1 : 0, std::string(collision::to_string(r.regime)).c_str(), r.sliding_fraction,
               r.delta_E, r.delta_translational, r.delta_rotational, r.exchange, r.theta, r.delta_E_tangential);
  std::fclose(f);
  std::string s(buf, len);
  std::free(buf);
  // A non-finite value is an empty cell (never nan or inf).
  std::string row, cell;
  std::istringstream cells(s.substr(0, s.size() - 1));
  for (bool first = true; std::getline(cells, cell, ','); first = false) {
    if (cell == "nan" || cell == "-nan" || cell == "inf" || cell == "-inf") cell.clear();
    row += (first ? "" : ",") + cell;
  }
  return row + "\n";
}

std::string row_of(const ContactRecord& r) {
  std::string s;
  append_contact_row(s, r);
  return s;
}

TEST(ContactsCsv, RowsAreTheTextOfPrintfFormats) {
  const double values[] = {0.0,
                           -0.0,
                           1.0,
                           -1.0 / 3.0,
                           2.0 / 3.0 * 1e-300,
                           6.02214076e23,
                           1e300,
                           -1.7976931348623157e308,
                           4.9e-324,
                           123456789.0,
                           1234567890.0,
                           0.000123456789012,
                           89.9999995,
                           0.5,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           -std::numeric_limits<double>::quiet_NaN()};
  const int n = static_cast<int>(std::size(values));
  for (int shift = 0; shift < n; ++shift) {
    auto v = [&](int k) { return values[(k + shift) % n]; };
    ContactRecord r;
    r.i = 17 + shift;
    r.j = shift % 3 == 0 ? kBottomWall : (shift % 3 == 1 ? kTopWall : 1234);
    r.t_start = v(0), r.t_end = v(1), r.normal = {v(2), v(3), v(4)};
    r.pre = {{v(5), v(6), v(7)}, {v(8), v(9), v(10)}, {v(11), v(12), v(13)}, {v(14), v(15), v(16)}};
    r.post = {{v(17), v(0), v(1)}, {v(2), v(3), v(4)}, {v(5), v(6), v(7)}, {v(8), v(9), v(10)}};
    r.speed = v(11), r.impact_angle_deg = v(12), r.e_n = v(13), r.beta = v(14);
    r.binary = shift % 2 == 0;
    r.regime = shift % 2 ? collision::Regime::gross_sliding : collision::Regime::sticking;
    r.sliding_fraction = v(15);
    r.delta_E = v(16), r.delta_translational = v(17), r.delta_rotational = v(0), r.exchange = v(1), r.theta = v(2);
    r.delta_E_tangential = v(3);
    EXPECT_EQ(row_of(r), printf_row(r)) << "shift " << shift;
  }
}

// The same for a million values: random bit patterns, random magnitudes from 1e-320 to 1e300, and
// the hard cases of %.9g — 9- and 10-digit decimals and their midpoints (x.xxxxxxxx5), and values
// that round up across a power of ten (9.999999995e-5 becomes 0.0001, 999999999.5 becomes 1e+09:
// the style follows the rounded exponent).
TEST(ContactsCsv, RowsAreTheTextOfPrintfFormatsForMillionsOfValues) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(rng.get(), 20261224);
  auto value = [&](int k) -> double {
    const unsigned long draw = gsl_rng_get(rng.get());
    switch (k % 6) {
      case 0: {  // any finite bit pattern
        double x;
        std::uint64_t bits = (std::uint64_t(gsl_rng_get(rng.get())) << 32) ^ gsl_rng_get(rng.get());
        std::memcpy(&x, &bits, sizeof x);
        return std::isfinite(x) ? x : 1.5;
      }
      case 1:  // log-uniform magnitudes
        return (draw & 1 ? -1 : 1) * std::pow(10.0, -320.0 + 620.0 * gsl_rng_uniform(rng.get()));
      case 2:  // the magnitudes of a run's velocities and energies
        return (draw & 1 ? -1 : 1) * std::pow(10.0, -6.0 + 10.0 * gsl_rng_uniform(rng.get()));
      case 3: {  // a 10-digit decimal ending in 5 (a %.9g midpoint), parsed as a double
        char text[40];
        std::snprintf(text, sizeof text, "%c%lu.%09lu5e%d", draw & 1 ? '-' : '+', 1 + draw % 9,
                      gsl_rng_get(rng.get()) % 1000000000UL, static_cast<int>(draw % 41) - 20);
        return std::strtod(text, nullptr);
      }
      case 4: {  // a 9-digit decimal, and the doubles next to it
        char text[40];
        std::snprintf(text, sizeof text, "%lu.%08lue%d", 1 + draw % 9, gsl_rng_get(rng.get()) % 100000000UL,
                      static_cast<int>(draw % 31) - 15);
        const double x = std::strtod(text, nullptr);
        const int step = static_cast<int>(draw % 3) - 1;
        return step == 0 ? x : std::nextafter(x, step * std::numeric_limits<double>::infinity());
      }
      default: {  // just below a power of ten: 9.99999999(4|5|6)e±m and its neighbours
        const char* tail[] = {"4", "5", "6", "49999999", "50000001"};
        char text[48];
        std::snprintf(text, sizeof text, "9.99999999%se%d", tail[draw % 5], static_cast<int>(draw % 21) - 10);
        return std::nextafter(std::strtod(text, nullptr), (draw >> 8) & 1 ? 0.0 : 10.0);
      }
    }
  };
  int mismatches = 0;
  for (int row = 0; row < 25000 && mismatches < 5; ++row) {
    ContactRecord r;
    double v[40];
    for (int k = 0; k < 40; ++k) v[k] = value(k + row);
    r.t_start = v[0], r.t_end = v[1], r.normal = {v[2], v[3], v[4]};
    r.pre = {{v[5], v[6], v[7]}, {v[8], v[9], v[10]}, {v[11], v[12], v[13]}, {v[14], v[15], v[16]}};
    r.post = {{v[17], v[18], v[19]}, {v[20], v[21], v[22]}, {v[23], v[24], v[25]}, {v[26], v[27], v[28]}};
    r.speed = v[29], r.e_n = v[30], r.beta = v[31];
    r.delta_E = v[32], r.delta_translational = v[33], r.delta_rotational = v[34], r.exchange = v[35];
    r.theta = v[36], r.delta_E_tangential = v[37];
    r.impact_angle_deg = 45.0, r.sliding_fraction = 0.5;
    const std::string got = row_of(r), want = printf_row(r);
    if (got != want) ++mismatches;
    EXPECT_EQ(got, want) << "row " << row;
  }
}

}  // namespace
}  // namespace stickslip::bulk

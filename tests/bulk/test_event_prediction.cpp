// Prediction kernels and calendar of the event-driven bed (bulk/event): each against a closed form
// or an independent long-double reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bulk/event/calendar.hpp"
#include "bulk/event/prediction.hpp"
#include "bulk/scene/scene.hpp"

namespace stickslip::bulk::event {
namespace {

using ld = long double;
constexpr double kG = 1.0;
constexpr double kR = 0.5;  // d = 1

VibratingWall default_wall(WallMotion m) { return {0.5, 2.26, m}; }  // A = 0.5 d, f = 2.26 √(g/d)
VibratingWall fast_wall(WallMotion m) { return {0.05, 20.0, m}; }    // A = 0.05 d, f = 20 √(g/d)
std::vector<VibratingWall> all_walls() {
  return {default_wall(WallMotion::sine), default_wall(WallMotion::wiggle), fast_wall(WallMotion::sine),
          fast_wall(WallMotion::wiggle)};
}

// The gap h(t) = z0 − R + vz τ − ½gτ² − z_w(t) in long double, independent of the kernel's code.
// ω is the double 2πf of the simulation's wall (Scene::wall_position), so that both model one wall.
struct LongGap {
  ld base, vz, t0, g, a, omega;
  bool sine;
  LongGap(double z0, double vz_, double t0_, double g_, const VibratingWall& w)
      : base(ld(z0) - ld(kR)),
        vz(vz_),
        t0(t0_),
        g(g_),
        a(w.amplitude),
        omega(2.0 * std::numbers::pi * w.frequency),
        sine(w.motion == WallMotion::sine) {}
  ld wall(ld t) const { return sine ? a * sinl(omega * t) : a * (1.0L - cosl(omega * t)); }
  ld wall_velocity(ld t) const { return sine ? a * omega * cosl(omega * t) : a * omega * sinl(omega * t); }
  ld h(ld t) const { return base + vz * (t - t0) - 0.5L * g * (t - t0) * (t - t0) - wall(t); }
  ld dh(ld t) const { return vz - g * (t - t0) - wall_velocity(t); }
  ld curvature_bound() const { return 1.01L * (g + a * omega * omega); }  // ≥ max |h''|
};

struct Reference {
  double time = kNever;    // first point of {h ≤ 0, h' < 0} in [t0, t_max]
  bool ambiguous = false;  // a dip the grid could neither exclude nor resolve
  double slope = 0.0;      // h' there
};

// Long-double bisection to the crossing of a function with f(lo) > 0 ≥ f(hi).
template <class F>
ld bisect(const F& f, ld lo, ld hi) {
  for (int i = 0; i < 200; ++i) {
    const ld mid = 0.5L * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return hi;
}

// Brute force: cells of a grid refined down to kMinCell wherever no rigorous bound excludes a
// contact, scanned in time order, the first sign change bisected in long double. With |h''| ≤ M,
// a cell [a, b] of width w has h > 0 if min(h(a), h(b)) > M w²/8 (the chord minus the largest
// sag), or if h(b) > 0 and h'(b) + M w < 0 (falling throughout), or h(a) > 0 and h'(a) − M w > 0.
Reference reference_bottom(double z0, double vz, double t0, double t_max, const VibratingWall& w, double g = kG) {
  constexpr ld kMinCell = 2e-8L;
  const LongGap gap(z0, vz, t0, g, w);
  const ld m = gap.curvature_bound();
  Reference ref;
  ld a = t0;
  if (gap.h(a) <= 0) {
    const ld u = gap.dh(a);
    if (u < 0) return {t0, false, double(u)};
    // Leaving: h' ≥ u − M τ > 0 up to τ = u/M, so h rises monotonically there.
    const ld b = a + u / m;
    if (!(u > 0) || gap.h(b) <= 0) return {kNever, true};
    a = bisect([&](ld t) { return -gap.h(t); }, a, b);  // h(a) ≥ 0 just after leaving
    if (gap.h(a) <= 0) a = b;
  }
  struct Cell {
    ld lo, hi, h_lo, h_hi, dh_lo, dh_hi;
  };
  std::vector<Cell> stack{{a, ld(t_max), gap.h(a), gap.h(ld(t_max)), gap.dh(a), gap.dh(ld(t_max))}};
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    const ld width = c.hi - c.lo;
    if (std::min(c.h_lo, c.h_hi) > m * width * width / 8) continue;
    if (c.h_hi > 0 && c.dh_hi + m * width < 0) continue;
    if (c.h_lo > 0 && c.dh_lo - m * width > 0) continue;
    if (width <= kMinCell) {
      if (c.h_hi <= 0) {
        const ld t = bisect([&](ld t) { return gap.h(t); }, c.lo, c.hi);
        return {double(t), ref.ambiguous, double(gap.dh(t))};
      }
      ref.ambiguous = true;
      continue;
    }
    const ld mid = 0.5L * (c.lo + c.hi);
    const ld h_mid = gap.h(mid), dh_mid = gap.dh(mid);
    stack.push_back({mid, c.hi, h_mid, c.h_hi, dh_mid, c.dh_hi});
    stack.push_back({c.lo, mid, c.h_lo, h_mid, c.dh_lo, dh_mid});
  }
  return ref;
}

// 1e-10 relative in time, unless the root is worse conditioned: the double gap carries the
// round-off of its terms and of the phase ωt (Aω ulp(ωt)); divided by the approach speed |h'|,
// that is the time resolution double arithmetic allows.
double root_tolerance(double t, double slope, double z0, double vz, double t0, const VibratingWall& w) {
  const double tau = t - t0, eps = std::numeric_limits<double>::epsilon();
  const double omega = w.angular_frequency();
  const double noise = eps * (std::abs(z0) + std::abs(vz * tau) + 0.5 * kG * tau * tau + 2 * w.amplitude) +
                       w.amplitude * omega * eps * std::abs(omega * t);
  return std::max(1e-10 * std::max(std::abs(t), 1.0), 8.0 * noise / std::max(std::abs(slope), 1e-300));
}

// --- free flight ------------------------------------------------------------------------------

TEST(FreeFlight, ParabolaConservesEnergyAndComposes) {
  const Vec3 r{0.3, -1.2, 4.0}, v{1.5, -0.25, 3.0};
  const double g = 1.0;
  for (double t : {-2.0, 0.0, 0.7, 3.1, 10.0}) {
    const Vec3 r_t = position_at(r, v, 0.5, t, g), v_t = velocity_at(v, 0.5, t, g);
    // ½v² + g z is constant on a parabola; x, y move uniformly.
    EXPECT_NEAR(0.5 * norm2(v_t) + g * r_t.z, 0.5 * norm2(v) + g * r.z, 1e-13);
    EXPECT_NEAR(r_t.x, r.x + v.x * (t - 0.5), 1e-14);
    EXPECT_DOUBLE_EQ(v_t.y, v.y);
    // Flying 0.5 → 2 → t equals flying 0.5 → t.
    const FreeFlight mid = advance({r, v, 0.5}, 2.0, g);
    const Vec3 r_two = position_at(mid, t, g);
    EXPECT_NEAR(r_two.z, r_t.z, 1e-13);
    EXPECT_NEAR(velocity_at(mid, t, g).z, v_t.z, 1e-14);
  }
  // Apex height v_z²/2g above the start, reached at v_z/g.
  EXPECT_NEAR(position_at(r, v, 0.0, v.z / g, g).z - r.z, v.z * v.z / (2 * g), 1e-14);
}

// --- the wall ---------------------------------------------------------------------------------

TEST(VibratingWallModel, IsBitwiseTheScenesWall) {
  for (WallMotion m : {WallMotion::sine, WallMotion::wiggle}) {
    Scene s = default_scene();
    s.wall_motion = m;
    const VibratingWall w = VibratingWall::of(s);
    EXPECT_EQ(w.lowest(), s.wall_min());
    EXPECT_EQ(w.highest(), s.wall_max());
    for (double t = 0.0; t < 50.0; t += 0.0137) {
      ASSERT_EQ(w.position(t), s.wall_position(t)) << t;
      ASSERT_EQ(w.velocity(t), s.wall_velocity(t)) << t;
    }
  }
}

TEST(VibratingWallModel, LiftOffIsWhereTheWallDeceleratesThroughMinusG) {
  for (const VibratingWall& w : all_walls()) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> time(0.0, 20.0);
    for (int i = 0; i < 200; ++i) {
      const double t = time(rng);
      const double t_off = lift_off_time(t, kG, w);
      ASSERT_GE(t_off, t);
      const double period = 1.0 / w.frequency;
      ASSERT_LT(t_off - t, period);
      if (t_off == t) {
        EXPECT_LT(w.acceleration(t), -kG);
        continue;
      }
      // z_w'' = −g at lift-off, above −g just before (the particle still pressed), below after.
      const double scale = w.amplitude * std::pow(w.angular_frequency(), 2);
      EXPECT_NEAR(w.acceleration(t_off), -kG, 1e-12 * scale);
      EXPECT_GT(w.acceleration(t_off - 1e-6 * period), -kG);
      EXPECT_LT(w.acceleration(t_off + 1e-6 * period), -kG);
      // ... and nowhere in between is the wall below −g.
      for (int k = 1; k < 50; ++k) ASSERT_GE(w.acceleration(t + (t_off - t) * k / 50.0), -kG);
    }
  }
  EXPECT_EQ(lift_off_time(1.0, kG, VibratingWall{0.05, 0.5, WallMotion::sine}), kNever);  // Aω² < g
}

// --- bottom wall: closed forms ------------------------------------------------------------------

TEST(BottomWall, FixedWallIsTheQuadraticRoot) {
  const VibratingWall fixed{0.0, 2.26, WallMotion::sine};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> vel(-100.0, 100.0), lg(-12.0, 2.0), start(0.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double gap0 = std::pow(10.0, lg(rng)), vz = vel(rng), t0 = start(rng);
    const double z0 = kR + gap0;
    const WallHit hit = predict_bottom_wall(z0, vz, t0, kNever, kR, kG, fixed);
    // gap0 + vz τ − ½gτ² = 0, the positive root, in long double.
    const ld D = gap0, v = vz, sq = sqrtl(v * v + 2.0L * kG * D);
    const ld tau = v > 0 ? (v + sq) / kG : 2.0L * D / (sq - v);
    ASSERT_TRUE(hit.hit());
    EXPECT_NEAR(hit.time - t0, double(tau), 4e-15 * std::max(double(tau), t0)) << gap0 << " " << vz;
    EXPECT_EQ(hit.wall_velocity, 0.0);
  }
}

TEST(BottomWall, ReleasedAboveTheTopTurningPointLandsWhenTheWallIsNextAtTheTop) {
  // The wall is at its top at t0 and again at t0 + k/f; a centre at R + top + gT²/2 − vz T with
  // vz < gT/2 stays above R + top before T = k/f, so the first contact is exactly t0 + T.
  std::mt19937_64 rng(5);
  for (const VibratingWall& w : all_walls()) {
    const double top_phase = w.motion == WallMotion::sine ? 0.25 : 0.5;  // in periods
    for (int k = 1; k <= 4; ++k) {
      for (int m : {0, 3, 17}) {
        const double t0 = (top_phase + m) / w.frequency, T = k / w.frequency;
        std::uniform_real_distribution<double> vel(-10.0, 0.5 * kG * T * 0.99);
        for (double vz : {0.0, vel(rng), vel(rng)}) {
          const double z0 = kR + w.highest() + 0.5 * kG * T * T - vz * T;
          const WallHit hit = predict_bottom_wall(z0, vz, t0, kNever, kR, kG, w);
          ASSERT_TRUE(hit.hit());
          EXPECT_NEAR(hit.time, t0 + T, 1e-12 * (t0 + T)) << "k=" << k << " vz=" << vz;
          EXPECT_NEAR(hit.wall_position, w.highest(), 1e-10);
          EXPECT_NEAR(hit.wall_velocity, 0.0, 1e-9 * w.amplitude * w.angular_frequency());
        }
      }
    }
  }
}

TEST(BottomWall, HoveringParticleWithoutGravityIsMetWhenTheRisingWallReachesIt) {
  // g = 0, vz = 0, lowest point at c: A sin ωt = c while rising, ωt = asin(c/A) + 2πk.
  const VibratingWall w = default_wall(WallMotion::sine);
  const double omega = w.angular_frequency();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> level(-0.99, 0.99), below(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const double c = level(rng) * w.amplitude;
    const double first = std::asin(c / w.amplitude);
    // Start while the wall is below c: phase in (π − asin, 2π + asin), plus whole periods.
    const double phase0 =
        std::numbers::pi - first + below(rng) * (std::numbers::pi + 2 * first) + 2 * std::numbers::pi * (i % 7);
    const double t0 = phase0 / omega;
    const double expected = (first + 2 * std::numbers::pi * (i % 7 + 1)) / omega;
    const WallHit hit = predict_bottom_wall(kR + c, 0.0, t0, kNever, kR, 0.0, w);
    ASSERT_TRUE(hit.hit()) << c << " " << t0;
    EXPECT_NEAR(hit.time, expected, 1e-12 * expected);
    EXPECT_GT(hit.wall_velocity, 0.0);
  }
  // Above the wall's reach without gravity: never.
  EXPECT_FALSE(predict_bottom_wall(kR + 0.6, 0.0, 0.3, kNever, kR, 0.0, w).hit());
  EXPECT_FALSE(predict_bottom_wall(kR + 0.1, 50.0, 0.3, kNever, kR, 0.0, w).hit());
}

TEST(BottomWall, ApproachingOverlapCollidesAtOnceAndLeavingOverlapDoesNot) {
  for (const VibratingWall& w : all_walls()) {
    for (double t0 : {0.0, 0.1234, 3.7}) {
      for (double under : {0.0, -1e-15, -1e-13}) {
        const double z0 = kR + w.position(t0) + under;
        const double vw = w.velocity(t0);
        // Approaching: immediate, at t0 itself (under = 0: within the round-off of R + z_w).
        const WallHit now = predict_bottom_wall(z0, vw - 0.3, t0, kNever, kR, kG, w);
        if (under < 0.0)
          EXPECT_EQ(now.time, t0);
        else
          EXPECT_NEAR(now.time, t0, 1e-15 * std::max(t0, 1.0));
        // Leaving (just after a collision): a later, new collision.
        // (out of the wall by h'²/2|h''| ≫ |h(t0)|: the reference sees the particle leave)
        for (double out : {1e-4, 1e-3, 0.3, 5.0}) {
          const WallHit next = predict_bottom_wall(z0, vw + out, t0, t0 + 50.0, kR, kG, w);
          const Reference ref = reference_bottom(z0, vw + out, t0, t0 + 50.0, w);
          ASSERT_FALSE(ref.ambiguous);
          ASSERT_TRUE(next.hit());
          EXPECT_GT(next.time, t0);
          EXPECT_NEAR(next.time, ref.time, root_tolerance(ref.time, ref.slope, z0, vw + out, t0, w))
              << "out=" << out << " under=" << under;
        }
      }
    }
  }
}

// Leaving a collision too slowly to get out of the round-off overlap while the wall gains on the
// particle (h'' < 0): h' turns negative at τ = h'(t0)/|h''| with h still ≤ 0, the onset of a
// resting contact, returned as a contact with zero approach speed.
TEST(BottomWall, LeavingTooSlowlyToGetOutIsAContactWhereTheWallCatchesUp) {
  for (const VibratingWall& w : all_walls()) {
    for (double t0 : {0.05, 1.3, 7.77}) {
      const double z0 = kR + w.position(t0) - 1e-13;
      const double curvature = -kG - w.acceleration(t0);  // h''
      if (curvature > -1.0) continue;
      const double out = 1e-7;  // rises by out²/2|h''| ≤ 5e-15 d: stays inside the 1e-13 overlap
      const WallHit hit = predict_bottom_wall(z0, w.velocity(t0) + out, t0, kNever, kR, kG, w);
      ASSERT_TRUE(hit.hit());
      EXPECT_GT(hit.time, t0);
      // τ = h'(t0)/|h''| to first order; the change of h'' over τ (|h'''| ≤ Aω³) bounds the rest.
      const double tau = out / -curvature;
      const double jerk = w.amplitude * std::pow(w.angular_frequency(), 3);
      // Plus the kernel's resolution: kRootTimeUlps ulps of t, and the round-off of h' over |h''|.
      const double eps = std::numeric_limits<double>::epsilon();
      const double resolution = 2 * kRootTimeUlps * eps * t0 +
                                4 * eps * (std::abs(w.velocity(t0)) + w.amplitude * w.angular_frequency()) / -curvature;
      EXPECT_NEAR(hit.time - t0, tau, tau * jerk * tau / -curvature + resolution);
      const double vz = w.velocity(t0) + out - kG * (hit.time - t0);
      EXPECT_NEAR(vz - hit.wall_velocity, 0.0, 1e-3 * out);
      EXPECT_LT(z0 + (hit.time - t0) * (w.velocity(t0) + out - 0.5 * kG * (hit.time - t0)) - kR, hit.wall_position);
    }
  }
}

TEST(BottomWall, WindowEndIsRespected) {
  const VibratingWall w = default_wall(WallMotion::sine);
  const double z0 = kR + 3.0, vz = 1.0, t0 = 0.2;
  const WallHit hit = predict_bottom_wall(z0, vz, t0, kNever, kR, kG, w);
  ASSERT_TRUE(hit.hit());
  EXPECT_FALSE(predict_bottom_wall(z0, vz, t0, hit.time * (1 - 1e-12), kR, kG, w).hit());
  EXPECT_EQ(predict_bottom_wall(z0, vz, t0, hit.time, kR, kG, w).time, hit.time);
  EXPECT_FALSE(predict_bottom_wall(z0, vz, t0, t0 - 1.0, kR, kG, w).hit());
}

// --- bottom wall: against the brute-force reference ----------------------------------------------

struct Stats {
  int cases = 0, hits = 0;
  double worst = 0.0;  // largest |t − t_ref| / root_tolerance
};

void check_against_reference(double z0, double vz, double t0, double t_max, const VibratingWall& w, Stats& st,
                             const char* what) {
  const Reference ref = reference_bottom(z0, vz, t0, t_max, w);
  ASSERT_FALSE(ref.ambiguous) << what << " z0=" << z0 << " vz=" << vz << " t0=" << t0;
  const WallHit hit = predict_bottom_wall(z0, vz, t0, t_max, kR, kG, w);
  ++st.cases;
  if (ref.time == kNever) {
    ASSERT_FALSE(hit.hit()) << what << " found " << hit.time << " z0=" << z0 << " vz=" << vz << " t0=" << t0;
    return;
  }
  ++st.hits;
  ASSERT_TRUE(hit.hit()) << what << " missed " << ref.time << " z0=" << z0 << " vz=" << vz << " t0=" << t0;
  const double err = std::abs(hit.time - ref.time) / root_tolerance(ref.time, ref.slope, z0, vz, t0, w);
  st.worst = std::max(st.worst, err);
  ASSERT_LE(err, 1.0) << what << " t=" << hit.time << " ref=" << ref.time << " z0=" << z0 << " vz=" << vz
                      << " t0=" << t0;
  EXPECT_EQ(hit.wall_position, w.position(hit.time));
  EXPECT_EQ(hit.wall_velocity, w.velocity(hit.time));
}

TEST(BottomWall, RandomStatesFindTheEarliestContact) {
  for (const VibratingWall& w : all_walls()) {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> start(0.0, 20.0), fast(-100.0, 100.0), slow(-1.0, 1.0), u(0.0, 1.0);
    Stats st;
    for (int i = 0; i < 1500; ++i) {
      const double t0 = start(rng);
      // Gaps from 1e-12 d to 100 d, mostly close to the wall.
      const double gap0 = i % 3 == 0 ? 3.0 * u(rng) : std::pow(10.0, -12.0 + 14.0 * u(rng));
      const double vz = (i % 2 == 0 ? fast(rng) : slow(rng)) + (i % 4 == 1 ? w.velocity(t0) : 0.0);
      const double z0 = kR + w.position(t0) + gap0;
      check_against_reference(z0, vz, t0, t0 + 250.0, w, st, "random");
      // Just after a collision: gap 0 up to the round-off of R + z_w, leaving at 1e-3 … 30 √(gd).
      const double leaving = w.velocity(t0) + std::pow(10.0, -3.0 + 4.5 * u(rng));
      check_against_reference(kR + w.position(t0), leaving, t0, t0 + 250.0, w, st, "departing");
    }
    std::printf("wall A=%g f=%g %s: %d cases, %d contacts, worst |dt|/tol = %.2e\n", w.amplitude, w.frequency,
                std::string(to_string(w.motion)).c_str(), st.cases, st.hits, st.worst);
    EXPECT_GT(st.hits, st.cases * 9 / 10);
  }
}

// h touches 0 with h' = 0 at t_m inside a convex piece (wall decelerating harder than g), the
// minimum gap ±δ with δ ≤ 1e-9 d: a shallow collision just before t_m, or a miss and a later one.
TEST(BottomWall, GrazingApproachesAreDecidedByTheSignOfTheMinimumGap) {
  for (const VibratingWall& w : all_walls()) {
    const double omega = w.angular_frequency();
    const double s = kG / (w.amplitude * omega * omega);
    const double alpha = std::asin(s), shift = w.motion == WallMotion::sine ? 0.0 : 0.5 * std::numbers::pi;
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int hits = 0, misses = 0;
    for (int i = 0; i < 400; ++i) {
      // θ_m well inside (α, π − α), where h'' = −g + Aω² sin θ > 0.
      const double span = std::numbers::pi - 2 * alpha;
      const double theta = alpha + span * (0.1 + 0.8 * u(rng));
      const double t_m = (theta + shift + 2 * std::numbers::pi * (i % 11)) / omega;
      const double t_piece = (alpha + shift + 2 * std::numbers::pi * (i % 11)) / omega;
      const double sign = i % 2 == 0 ? -1.0 : 1.0;
      const double delta = sign * std::pow(10.0, -12.0 + 3.0 * u(rng));
      const FreeFlight at_m{{0, 0, kR + w.position(t_m) + delta}, {0, 0, w.velocity(t_m)}, t_m};
      const double t0 = t_m - (t_m - t_piece) * 0.9 * u(rng);
      const FreeFlight p = advance(at_m, t0, kG);
      Stats st;
      check_against_reference(p.r.z, p.v.z, t0, t0 + 30.0, w, st, sign < 0 ? "graze-in" : "graze-out");
      const WallHit hit = predict_bottom_wall(p, t0 + 30.0, kR, kG, w);
      ASSERT_TRUE(hit.hit());
      const double width = std::sqrt(2 * 1e-9 / (w.amplitude * omega * omega * std::sin(theta) - kG));
      if (sign < 0) {
        ++hits;
        EXPECT_NEAR(hit.time, t_m, 2 * width);
        EXPECT_LE(hit.time, t_m);
      } else {
        ++misses;
        EXPECT_GT(hit.time, t_m + 10 * width);  // not the graze
      }
      // Deterministic: the same bits give the same answer.
      EXPECT_EQ(predict_bottom_wall(p, t0 + 30.0, kR, kG, w).time, hit.time);
    }
    EXPECT_EQ(hits, 200);
    EXPECT_EQ(misses, 200);
  }
}

// A particle bouncing with e = 0.5 on the vibrating wall: every prediction is made from the
// post-collision state (gap 0 up to round-off, leaving), must be a new, later collision and agree
// with the reference. When the chattering collapses (approach speed < 1e-4 √(gd)) the particle
// rides on the wall until it lifts off (lift_off_time) and flies again from there.
TEST(BottomWall, ChatteringNeverRepeatsNorMissesACollision) {
  constexpr double e = 0.5;
  for (const VibratingWall& w : all_walls()) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> start(0.0, 10.0), u(0.0, 1.0);
    Stats st;
    int bounces = 0, lift_offs = 0;
    for (int traj = 0; traj < 10; ++traj) {
      const double t_start = start(rng);
      FreeFlight p{
          {0, 0, kR + w.position(t_start) + 1e-3 * u(rng)}, {0, 0, w.velocity(t_start) - 0.1 * u(rng)}, t_start};
      bool riding = false;
      for (int k = 0; k < 300; ++k) {
        const double t_max = p.t + 100.0;
        if (riding) {
          // At lift-off h = h' = h'' = 0: the reference starts a little later, in free flight.
          const FreeFlight later = advance(p, p.t + 1e-3 / w.frequency, kG);
          check_against_reference(later.r.z, later.v.z, later.t, t_max, w, st, "lift-off");
        } else {
          check_against_reference(p.r.z, p.v.z, p.t, t_max, w, st, "chatter");
        }
        const WallHit hit = predict_bottom_wall(p, t_max, kR, kG, w);
        ASSERT_TRUE(hit.hit());
        ASSERT_GT(hit.time, p.t) << "a collision repeated, bounce " << k;
        p = advance(p, hit.time, kG);
        const double approach = p.v.z - hit.wall_velocity;  // relative normal velocity, < 0
        ASSERT_LT(approach, 0.0) << "bounce " << k;
        ++bounces;
        p.v.z = hit.wall_velocity - e * approach;
        riding = -approach < 1e-4;
        if (riding) {  // inelastic collapse: ride on the wall until it decelerates faster than g
          ++lift_offs;
          const double t_off = lift_off_time(p.t, kG, w);
          ASSERT_GT(t_off, p.t);
          p = {{p.r.x, p.r.y, kR + w.position(t_off)}, {p.v.x, p.v.y, w.velocity(t_off)}, t_off};
        }
      }
    }
    std::printf("chatter A=%g f=%g %s: %d bounces, %d lift-offs, worst |dt|/tol = %.2e\n", w.amplitude, w.frequency,
                std::string(to_string(w.motion)).c_str(), bounces, lift_offs, st.worst);
    EXPECT_EQ(bounces, 3000);
    EXPECT_GT(lift_offs, 10);
  }
}

// --- top wall ---------------------------------------------------------------------------------

TEST(TopWall, SmallerRootWithoutCancellation) {
  const double H = 100.0;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> lg(-14.0, 1.5), vel(0.0, 100.0);
  for (int i = 0; i < 5000; ++i) {
    const double gap = std::pow(10.0, lg(rng)), vz = vel(rng), t0 = 3.0;
    const double z0 = H - kR - gap;
    const double t = predict_top_wall(z0, vz, t0, kR, kG, H);
    // ½gτ² − vz τ + D = 0 in long double from the same rounded D.
    const ld D = ld(H) - ld(kR) - ld(z0), v = vz, disc = v * v - 2.0L * kG * D;
    if (disc <= 0) {
      EXPECT_EQ(t, kNever);
      continue;
    }
    const ld tau = 2.0L * D / (v + sqrtl(disc));
    ASSERT_NE(t, kNever);
    EXPECT_NEAR(t - t0, double(tau), 4e-16 * t0 + 1e-14 * double(tau)) << gap << " " << vz;
  }
  // Closed form: thrown from z0 at vz, apex (z0 + vz²/2g) above H − R, contact where vz(t) > 0.
  const double t = predict_top_wall(90.0, 20.0, 0.0, kR, kG, H);
  EXPECT_NEAR(90.0 + 20.0 * t - 0.5 * t * t, H - kR, 1e-12);
  EXPECT_GT(20.0 - t, 0.0);
}

TEST(TopWall, JustCollidedOverlappingAndApexCases) {
  const double H = 10.0, t0 = 1.5;
  for (double over : {0.0, 1e-16, -1e-16}) {
    const double z0 = H - kR + over;
    EXPECT_EQ(predict_top_wall(z0, -2.0, t0, kR, kG, H), kNever);             // leaving after a collision
    EXPECT_EQ(predict_top_wall(z0, 2.0, t0, kR, kG, H) <= t0 + 1e-15, true);  // approaching: at once
  }
  EXPECT_EQ(predict_top_wall(H - kR + 1e-12, 2.0, t0, kR, kG, H), t0);
  // The apex exactly at H − R (vz² = 2gD) is a touch: no collision; just below the apex: none.
  EXPECT_EQ(predict_top_wall(H - kR - 2.0, 2.0, t0, kR, kG, H), kNever);
  EXPECT_EQ(predict_top_wall(H - kR - 2.0, 1.99, t0, kR, kG, H), kNever);
  EXPECT_NE(predict_top_wall(H - kR - 2.0, 2.01, t0, kR, kG, H), kNever);
  // Without gravity: D/vz.
  EXPECT_DOUBLE_EQ(predict_top_wall(H - kR - 3.0, 1.5, t0, kR, 0.0, H), t0 + 2.0);
}

// --- pairs ------------------------------------------------------------------------------------

TEST(Pair, RootAgreesWithLongDoubleAndLandsAtContact) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> lg(-13.0, 1.0), speed(-2.0, 2.0);
  int hits = 0;
  for (int i = 0; i < 5000; ++i) {
    Vec3 dir{n(rng), n(rng), n(rng)};
    dir = dir / norm(dir);
    const Vec3 r = dir * (1.0 + std::pow(10.0, lg(rng)));
    const Vec3 v = Vec3{n(rng), n(rng), n(rng)} * std::pow(10.0, speed(rng));
    const double t = predict_pair(r, v, 2.0, 1.0);
    const ld b = ld(r.x) * v.x + ld(r.y) * v.y + ld(r.z) * v.z;
    const ld a = ld(v.x) * v.x + ld(v.y) * v.y + ld(v.z) * v.z;
    const ld c = ld(r.x) * r.x + ld(r.y) * r.y + ld(r.z) * r.z - 1.0L;
    const ld disc = b * b - a * c;
    if (b >= 0 || disc <= 0) {
      EXPECT_EQ(t, kNever);
      continue;
    }
    ++hits;
    const ld tau = c / (-b + sqrtl(disc));
    ASSERT_NE(t, kNever);
    // The kernel's c = |r|² − d² carries ~2ε|r|² of round-off; the root moves by that over (−b + √disc).
    const double c_noise = 4.0 * std::numeric_limits<double>::epsilon() * norm2(r) / double(-b + sqrtl(disc));
    EXPECT_NEAR(t - 2.0, double(tau), 1e-15 * 2.0 + 1e-13 * double(tau) + c_noise);
    const Vec3 at = r + v * (t - 2.0);
    EXPECT_NEAR(norm(at), 1.0, 1e-13);
    EXPECT_LT(dot(at, v), 0.0);  // approaching at contact
  }
  EXPECT_GT(hits, 1000);
}

TEST(Pair, JustCollidedOverlappingAndMissingPairs) {
  const Vec3 n{0.6, 0.0, 0.8};
  for (double s : {1.0, 1.0 + 1e-16, 1.0 - 2e-16, 1.0 - 1e-12}) {
    const Vec3 r = n * s;
    EXPECT_EQ(predict_pair(r, n * 0.5, 4.0, 1.0), kNever) << s;  // separating after a collision
    if (s <= 1.0) {
      EXPECT_EQ(predict_pair(r, n * -0.5, 4.0, 1.0), 4.0) << s;  // approaching overlap: at once
    }
  }
  // Tangential: passes at exactly d (touch, no collision) and just outside.
  EXPECT_EQ(predict_pair({0.0, 1.0, 0.0}, {-1.0, 0.0, 0.0}, 0.0, 1.0), kNever);
  EXPECT_EQ(predict_pair({5.0, 1.0 + 1e-9, 0.0}, {-1.0, 0.0, 0.0}, 0.0, 1.0), kNever);
  EXPECT_NEAR(predict_pair({5.0, 1.0 - 1e-9, 0.0}, {-1.0, 0.0, 0.0}, 0.0, 1.0), 5.0, 1e-4);
  // Head-on: gap 3 closed at 2 → 1.5.
  EXPECT_DOUBLE_EQ(predict_pair({4.0, 0.0, 0.0}, {-2.0, 0.0, 0.0}, 1.0, 1.0), 2.5);
}

TEST(Pair, FromStatesAtTheirOwnTimesWithMinimumImage) {
  const double L = 10.0, g = 1.0;
  // i at x = 9.5 touches j's image at x = 10.5 and separates from it (just collided): none.
  const FreeFlight i{{9.5, 2.0, 3.0}, {0.5, 0.0, 2.0}, 0.0};
  const FreeFlight j{{0.5, 2.0, 3.0}, {1.5, 0.0, 2.0}, 0.0};
  EXPECT_EQ(predict_pair(i, j, 0.0, 1.0, g, L, L), kNever);
  // Reversed velocities: the same touching pair approaches and collides at once.
  const FreeFlight j_in{{0.5, 2.0, 3.0}, {-0.5, 0.0, 2.0}, 0.0};
  EXPECT_EQ(predict_pair(i, j_in, 0.0, 1.0, g, L, L), 0.0);
  const FreeFlight k = advance({{1.5, 2.0, 3.0}, {-0.5, 0.0, 2.0}, 0.0}, -0.7, g);  // state at an older time
  const FreeFlight i2{{9.5, 2.0, 3.0}, {0.5, 0.0, 2.0}, 0.0};
  // At t = 0: i at 9.5, k at 1.5 ≡ 11.5 → 2 apart, closing at 1: contact at t = 1.
  EXPECT_NEAR(predict_pair(i2, k, 0.0, 1.0, g, L, L), 1.0, 1e-14);
  // Same heights, different own times: gravity cancels only at the common time.
  EXPECT_NEAR(predict_pair(k, i2, 0.0, 1.0, g, L, L), 1.0, 1e-14);
}

TEST(Pair, MinimumImage) {
  const Vec3 r = minimum_image({7.0, -6.0, 30.0}, 10.0, 8.0);
  EXPECT_DOUBLE_EQ(r.x, -3.0);
  EXPECT_DOUBLE_EQ(r.y, 2.0);
  EXPECT_DOUBLE_EQ(r.z, 30.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 m = minimum_image({u(rng), u(rng), 0.0}, 10.0, 8.0);
    EXPECT_LE(std::abs(m.x), 5.0);
    EXPECT_LE(std::abs(m.y), 4.0);
  }
}

// --- calendar -----------------------------------------------------------------------------------

std::vector<Event> drain(EventCalendar& c) {
  std::vector<Event> out;
  while (auto e = c.pop()) out.push_back(*e);
  return out;
}

// The brute-force references of the calendar tests below.

// Every field of an event that the calendar's order and staleness read.
bool same_event(const Event& x, const Event& y) {
  return x.time == y.time && x.type == y.type && x.a == y.a && x.b == y.b && x.count_a == y.count_a &&
         x.count_b == y.count_b;
}

std::string text(const Event& e) {
  char s[160];
  std::snprintf(s, sizeof s, "{t = %.17g, type %d, a %d, b %d, counts %llu %llu}", e.time, static_cast<int>(e.type),
                e.a, e.b, static_cast<unsigned long long>(e.count_a), static_cast<unsigned long long>(e.count_b));
  return s;
}

// The event schedule(time, type, a, b) stores: a pair as (min, max), stamped with the counters.
Event stamped(double time, EventType type, int a, int b, const std::vector<std::uint64_t>& counters) {
  Event e{time, type, b == kNoParticle ? a : std::min(a, b), b == kNoParticle ? kNoParticle : std::max(a, b), 0, 0};
  e.count_a = counters[e.a];
  if (e.b != kNoParticle) e.count_b = counters[e.b];
  return e;
}

// `got`, what a pop returned, is the earliest (by `earlier`) valid event of `pending` and `crossing`
// (each particle's latest crossing), which is then removed from them; `empty`: there was none.
template <class Stale>
::testing::AssertionResult pops_the_earliest(const std::optional<Event>& got, std::vector<Event>& pending,
                                             std::vector<std::optional<Event>>& crossing, const Stale& stale,
                                             bool& empty) {
  std::vector<Event> valid;
  for (const Event& e : pending)
    if (!stale(e)) valid.push_back(e);
  for (const auto& e : crossing)
    if (e && !stale(*e)) valid.push_back(*e);
  empty = valid.empty();
  if (empty)
    return got ? ::testing::AssertionFailure() << "popped " << text(*got) << " with no valid event left"
               : ::testing::AssertionSuccess();
  const Event want = *std::min_element(valid.begin(), valid.end(), earlier);
  if (!got) return ::testing::AssertionFailure() << "popped nothing, want " << text(want);
  if (!same_event(*got, want))
    return ::testing::AssertionFailure() << "popped " << text(*got) << ", want " << text(want);
  if (want.type == EventType::cell_crossing)
    crossing[want.a].reset();
  else
    pending.erase(std::find_if(pending.begin(), pending.end(), [&](const Event& e) { return same_event(e, want); }));
  return ::testing::AssertionSuccess();
}

TEST(Calendar, PopsInTimeOrder) {
  EventCalendar c(100);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> times;
  for (int i = 0; i < 1000; ++i) {
    times.push_back(u(rng));
    c.schedule(times.back(), EventType::bottom_wall, i % 100);
  }
  std::sort(times.begin(), times.end());
  const auto out = drain(c);
  ASSERT_EQ(out.size(), times.size());
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].time, times[i]);
  EXPECT_FALSE(c.pop().has_value());
  EXPECT_FALSE(c.schedule(kNever, EventType::top_wall, 3));
  EXPECT_EQ(c.size(), 0u);
  EXPECT_THROW(c.schedule(std::nan(""), EventType::top_wall, 3), std::invalid_argument);
  EXPECT_THROW(c.schedule(1.0, EventType::pair_collision, 3, 100), std::invalid_argument);
}

TEST(Calendar, InvalidatedParticlesEventsAreDropped) {
  EventCalendar c(4);
  c.schedule(1.0, EventType::pair_collision, 0, 1);
  c.schedule(2.0, EventType::bottom_wall, 1);
  c.schedule(3.0, EventType::pair_collision, 2, 3);
  c.schedule(4.0, EventType::wall_zone, kNoParticle);  // an event of no particle: in a list of its own
  c.invalidate(1);                                     // particle 1 changed: both of its events are stale
  c.schedule(5.0, EventType::bottom_wall, 1);          // its new prediction is valid
  EXPECT_EQ(c.size(), 5u);
  const auto peeked = c.peek();
  ASSERT_TRUE(peeked);
  EXPECT_EQ(peeked->time, 3.0);
  const auto out = drain(c);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].time, 3.0);
  EXPECT_EQ(out[1].type, EventType::wall_zone);
  EXPECT_EQ(out[1].a, kNoParticle);
  EXPECT_EQ(out[2].time, 5.0);
  EXPECT_EQ(out[2].count_a, 1u);
  // compact drops the stale ones without touching the order of the rest.
  c.schedule(1.0, EventType::top_wall, 2);
  c.schedule(0.5, EventType::top_wall, 3);
  c.schedule(2.0, EventType::pair_collision, 2, 0);
  c.invalidate(3);
  c.compact();
  EXPECT_EQ(c.size(), 2u);
  const auto rest = drain(c);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].time, 1.0);
  EXPECT_EQ(rest[1].a, 0);  // pair stored with a < b
  EXPECT_EQ(rest[1].b, 2);
}

TEST(Calendar, TiesAreBrokenByTypeThenParticlesWhateverTheSchedulingOrder) {
  struct Item {
    EventType type;
    std::int32_t a, b;
  };
  const std::vector<Item> items{{EventType::bottom_wall, 5, kNoParticle},
                                {EventType::pair_collision, 3, 7},
                                {EventType::pair_collision, 3, 2},
                                {EventType::top_wall, 1, kNoParticle},
                                {EventType::bottom_wall, 2, kNoParticle},
                                {EventType::pair_collision, 1, 9},
                                {EventType::wall_zone, kNoParticle, kNoParticle}};
  std::vector<Event> first;
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Item> order = items;
    std::shuffle(order.begin(), order.end(), rng);
    EventCalendar c(10);
    for (const Item& it : order) c.schedule(0.25, it.type, it.a, it.b);
    const auto out = drain(c);
    ASSERT_EQ(out.size(), items.size());
    if (trial == 0) {
      first = out;
      // (time, type, a, b): pairs (1,9) (2,3) (3,7), walls 2 then 5, top 1, the wall zone of no particle.
      EXPECT_EQ(out[0].a, 1);
      EXPECT_EQ(out[0].b, 9);
      EXPECT_EQ(out[1].a, 2);
      EXPECT_EQ(out[1].b, 3);
      EXPECT_EQ(out[2].b, 7);
      EXPECT_EQ(out[3].type, EventType::bottom_wall);
      EXPECT_EQ(out[3].a, 2);
      EXPECT_EQ(out[4].a, 5);
      EXPECT_EQ(out[5].type, EventType::top_wall);
      EXPECT_EQ(out[6].type, EventType::wall_zone);
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      EXPECT_EQ(out[k].type, first[k].type);
      EXPECT_EQ(out[k].a, first[k].a);
      EXPECT_EQ(out[k].b, first[k].b);
    }
  }
}

// The calendar against the definition of its order: after any sequence of schedules, crossings,
// renewals, invalidations and pops, the next event popped is the earliest (by `earlier`) of the valid
// events scheduled and not yet popped, where a particle's crossing replaces its previous one.
TEST(Calendar, PopsTheEarliestValidEventAgainstABruteForceReference) {
  constexpr int n = 37;
  EventCalendar c(n);
  std::vector<Event> reference;                   // scheduled and not popped, stale or not
  std::vector<std::optional<Event>> crossing(n);  // each particle's latest crossing, if not popped
  std::vector<std::uint64_t> counters(n, 0);
  auto stale = [&](const Event& e) {
    return (e.a != kNoParticle && counters[e.a] != e.count_a) || (e.b != kNoParticle && counters[e.b] != e.count_b);
  };
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> particle(0, n - 1), action(0, 9);
  std::uniform_int_distribution<int> tick(0, 40);  // few distinct times: ties broken by type, particles, counters
  double now = 0.0;
  long pops = 0;
  for (int step = 0; step < 20000; ++step) {
    const int a = particle(rng);
    const double time = now + 0.125 * tick(rng);
    switch (action(rng)) {
      case 0:
      case 1:
      case 2: {
        const int b = particle(rng);
        const EventType type = b == a ? EventType::bottom_wall : EventType::pair_collision;
        c.schedule(time, type, a, b == a ? kNoParticle : b);
        reference.push_back(stamped(time, type, a, b == a ? kNoParticle : b, counters));
        break;
      }
      case 3:
      case 4: {
        const double t = tick(rng) == 0 ? kNever : time;
        c.schedule_crossing(t, a);
        crossing[a].reset();
        if (t != kNever) crossing[a] = Event{t, EventType::cell_crossing, a, kNoParticle, counters[a], 0};
        break;
      }
      case 5:
        c.renew(a);
        ++counters[a];
        crossing[a].reset();
        break;
      case 6:
        c.invalidate(a);
        ++counters[a];
        break;
      default: {
        const auto got = c.pop();
        bool empty = false;
        ASSERT_TRUE(pops_the_earliest(got, reference, crossing, stale, empty)) << "step " << step;
        if (empty) break;
        now = got->time;
        ++pops;
      }
    }
  }
  EXPECT_GT(pops, 3000);
  // The checkpoint view: the valid events, crossings included.
  std::size_t valid = 0;
  for (const Event& e : reference) valid += !stale(e);
  for (const auto& e : crossing) valid += e && !stale(*e);
  EXPECT_EQ(c.entries().size(), valid);
}

// The same definition when the times are spread over many orders of magnitude, far beyond the
// bucket window, and scheduled before the last event popped: the calendar's buckets, its overflow
// heap and the moves of its window back and forth must not change which event comes next.
TEST(Calendar, PopsTheEarliestValidEventWhateverTheSpreadOfTimes) {
  constexpr int n = 53;
  EventCalendar c(n);
  std::vector<Event> valid_events;  // scheduled, valid, not popped; crossings in `crossing`
  std::vector<std::optional<Event>> crossing(n);
  std::vector<std::uint64_t> counters(n, 0);
  auto stale = [&](const Event& e) {
    return (e.a != kNoParticle && counters[e.a] != e.count_a) || (e.b != kNoParticle && counters[e.b] != e.count_b);
  };
  std::mt19937_64 rng(23);
  std::uniform_int_distribution<int> particle(0, n - 1), action(0, 9), spread(0, 7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double now = 0.0;
  // Near ties, a dense cluster at the front, far future and past (before `now`), huge magnitudes.
  auto draw_time = [&]() {
    switch (spread(rng)) {
      case 0:
        return now + 1e-3 * std::floor(8.0 * u(rng));
      case 1:
        return now + 1e-9 * u(rng);
      case 2:
        return now + 1e6 * u(rng);
      case 3:
        return now - 10.0 * u(rng);
      case 4:
        return 1e300 * u(rng);
      case 5:
        return now + 1e3 * u(rng);
      default:
        return now + std::pow(10.0, -6.0 + 9.0 * u(rng));  // every bucket width has some beyond its window
    }
  };
  long pops = 0, popped_before_previous = 0, empty_pops = 0;
  for (int step = 0; step < 30000; ++step) {
    const int a = particle(rng);
    // Every 5000 steps, a stretch of pops and future events only: the window advances through a
    // sparse future, and what waited beyond it must come in before it is due.
    const bool advancing = step % 5000 >= 3000;
    const double time = advancing ? now + std::pow(10.0, -6.0 + 9.0 * u(rng)) : draw_time();
    switch (advancing ? (action(rng) < 3 ? 0 : 9) : action(rng)) {
      case 0:
      case 1:
      case 2:
      case 3: {
        const int b = particle(rng);
        const EventType type = b == a ? EventType::top_wall : EventType::pair_collision;
        c.schedule(time, type, a, b == a ? kNoParticle : b);
        valid_events.push_back(stamped(time, type, a, b == a ? kNoParticle : b, counters));
        break;
      }
      case 4:
      case 5:
        c.schedule_crossing(time, a);
        crossing[a] = Event{time, EventType::cell_crossing, a, kNoParticle, counters[a], 0};
        break;
      case 6:
        c.renew(a);
        ++counters[a];
        crossing[a].reset();
        break;
      default: {
        std::erase_if(valid_events, stale);
        const auto got = c.pop();
        bool empty = false;
        ASSERT_TRUE(pops_the_earliest(got, valid_events, crossing, stale, empty)) << "step " << step;
        if (empty) {
          ++empty_pops;
          break;
        }
        popped_before_previous += got->time < now;
        now = got->time;
        ++pops;
      }
    }
  }
  EXPECT_GT(pops, 5000);
  EXPECT_GT(popped_before_previous, 100);  // the window did move back
  EXPECT_GT(empty_pops, 10);               // and it drained
}
}  // namespace
}  // namespace stickslip::bulk::event

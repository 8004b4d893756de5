#include "bulk/event/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stickslip::bulk::event {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;
constexpr int kMaxRootIterations = 200;

struct Sample {
  double f;          // function value
  double df;         // its derivative
  double d2f = 0.0;  // its second derivative (0: Newton steps)
};

// Safeguarded Newton on a bracket with f(lo) > 0 ≥ f(hi): returns hi of the final bracket, a time
// with f ≤ 0 within kRootTimeUlps ulps of one with f > 0 (or adjacent doubles).
template <class F>
double close_bracket(const F& f, double lo, Sample s_lo, double hi, Sample s_hi) {
  // Newton from the end nearer the root (smaller |f|).
  double x = hi;
  Sample sx = s_hi;
  if (s_lo.f < -s_hi.f) {
    x = lo;
    sx = s_lo;
  }
  double last_step = 2.0 * (hi - lo);  // the first Newton step may span the bracket
  for (int it = 0; it < kMaxRootIterations; ++it) {
    const double width = hi - lo;
    const double tol = kRootTimeUlps * kEps * std::max(std::abs(lo), std::abs(hi));
    const double mid = lo + 0.5 * width;
    if (!(width > tol) || mid <= lo || mid >= hi) break;
    double next = mid;
    if (sx.df != 0.0) {
      // The nearer root of the local quadratic f + f'δ + f''δ²/2 (Newton's δ when f'' = 0), in the
      // form without cancellation; nudged half a tolerance past the root so that the bracket also
      // closes from the far side.
      const double disc = sx.df * sx.df - 2.0 * sx.f * sx.d2f;
      const double step = disc >= 0.0 ? -2.0 * sx.f / (sx.df + std::copysign(std::sqrt(disc), sx.df)) : -sx.f / sx.df;
      const double newton = x + step + (sx.f > 0.0 ? 0.5 : -0.5) * tol;
      // Accept only inside the bracket and while the steps at least halve (otherwise bisect).
      if (newton > lo && newton < hi && std::abs(newton - x) <= 0.5 * last_step) next = newton;
    }
    last_step = std::abs(next - x);
    if (next == mid) last_step = 0.5 * width;
    x = next;
    sx = f(x);
    if (sx.f > 0.0)
      lo = x;
    else
      hi = x;
  }
  return hi;
}

// h(t) = z0 − R + vz τ − ½gτ² − z_w(t) and its first two derivatives; z_w as VibratingWall.
class BottomGap {
 public:
  BottomGap(double z0, double vz, double t0, double radius, double gravity, const VibratingWall& wall)
      : base_(z0 - radius),
        vz_(vz),
        t0_(t0),
        g_(gravity),
        a_(wall.amplitude),
        omega_(wall.angular_frequency()),
        sine_(wall.motion == WallMotion::sine) {}

  struct Value {
    double h, dh, d2h;
  };
  Value operator()(double t) const {
    const double tau = t - t0_;
    const double phase = omega_ * t;
    const double s = std::sin(phase);
    const double c = std::cos(phase);
    const double aw = a_ * omega_ * omega_;
    double zw, vw, acc;
    if (sine_) {
      zw = a_ * s;
      vw = a_ * omega_ * c;
      acc = -aw * s;
    } else {
      zw = a_ * (1.0 - c);
      vw = a_ * omega_ * s;
      acc = aw * c;
    }
    return {base_ + tau * (vz_ - 0.5 * g_ * tau) - zw, vz_ - g_ * tau - vw, -g_ - acc};
  }

 private:
  double base_, vz_, t0_, g_, a_, omega_;
  bool sine_;
};

Sample value_of(const BottomGap::Value& v) { return {v.h, v.dh, v.d2h}; }
Sample slope_of(const BottomGap::Value& v) { return {v.dh, v.d2h}; }
Sample minus_slope_of(const BottomGap::Value& v) { return {-v.dh, -v.d2h}; }

// t0 + τ moved earlier (side = −1) or later (+1) by kBandMargin relative in τ and a few ulps of t,
// so that a rounded parabola root cannot clip the window.
double widened(double t0, double tau, double side) {
  const double t = t0 + tau * (1.0 + side * kBandMargin);
  return t + side * kRootTimeUlps * kEps * std::abs(t);
}

// The zeros of h'' = −g + Aω² sin(θ), θ = ωt − shift, in time order: zero j sits at
// θ = α + 2π⌊j/2⌋ (+ π − 2α for odd j). The piece ending at an odd zero is convex, at an even one
// concave.
class CurvatureZeros {
 public:
  CurvatureZeros(double gravity, const VibratingWall& wall) {
    omega_ = wall.angular_frequency();
    const double reach = wall.amplitude * omega_ * omega_;
    exist_ = wall.amplitude > 0.0 && reach > gravity;
    if (!exist_) return;
    alpha_ = std::asin(gravity / reach);
    shift_ = wall.motion == WallMotion::sine ? 0.0 : 0.5 * kPi;
  }
  bool exist() const { return exist_; }
  // Index of the first zero strictly after t.
  long long first_after(double t) const {
    const double u = omega_ * t - shift_ - alpha_;
    const double k = std::floor(u / (2.0 * kPi));
    const double r = u - 2.0 * kPi * k;
    long long j = 2 * static_cast<long long>(k) + (r < kPi - 2.0 * alpha_ ? 1 : 2);
    while (time(j) <= t) ++j;
    while (j > 0 && time(j - 1) > t) --j;
    return j;
  }
  double time(long long j) const {
    const long long k = j >= 0 ? j / 2 : -((-j + 1) / 2);
    const bool odd = (j - 2 * k) != 0;
    const double theta = alpha_ + 2.0 * kPi * static_cast<double>(k) + (odd ? kPi - 2.0 * alpha_ : 0.0);
    return (theta + shift_) / omega_;
  }
  static bool convex_before(long long j) { return (j % 2) != 0; }

 private:
  double omega_ = 0.0, alpha_ = 0.0, shift_ = 0.0;
  bool exist_ = false;
};

constexpr double kNone = -1.0;  // sentinel of piece_contact: no point of S on the piece

// Earliest point of S = {h ≤ 0, h' < 0} on [p, q], where h is convex or concave throughout and
// |h''| ≤ m. Every bracket handed to close_bracket has, besides the crossing sought, no point
// where h is within round-off of 0: near a departure (h(p) ≈ 0, h'(p) > 0) or an exit at q
// (h(q) ≈ 0, h'(q) > 0) the evaluated sign of h is noise, and bisection could land there.
double piece_contact(const BottomGap& gap, bool convex, double m, double p, const BottomGap::Value& vp, double q,
                     const BottomGap::Value& vq) {
  auto value = [&](double t) { return value_of(gap(t)); };
  if (!convex) {
    double t_max_gap = p;  // where h' turns negative
    BottomGap::Value v_max = vp;
    if (vp.dh > 0.0) {
      if (vq.dh >= 0.0 || vq.h > 0.0) return kNone;
      // Step off the departure: h ≥ h(p) + h'(p)τ − mτ²/2, so h(p + h'(p)/m) ≥ h(p) + h'(p)²/2m.
      const double off = p + vp.dh / m;
      if (off < q) {
        const BottomGap::Value v_off = gap(off);
        if (v_off.h > 0.0) return close_bracket(value, off, value_of(v_off), q, value_of(vq));
      }
      // Leaving too slowly for that: did the particle get out before h' turned negative?
      t_max_gap = close_bracket([&](double t) { return slope_of(gap(t)); }, p, slope_of(vp), q, slope_of(vq));
      v_max = gap(t_max_gap);
    } else if (vq.dh >= 0.0) {
      return kNone;  // h' ≡ 0: no approach
    }
    if (v_max.h <= 0.0) return t_max_gap;
    if (vq.h > 0.0) return kNone;
    return close_bracket(value, t_max_gap, value_of(v_max), q, value_of(vq));
  }
  if (vp.dh >= 0.0) return kNone;
  if (vp.h <= 0.0) return p;
  if (vq.h <= 0.0) {
    if (vq.dh > 0.0) {
      // Leaving again at q: step back, h ≤ h(q) − h'(q)τ + mτ²/2, so h(q − h'(q)/m) ≤ h(q) − h'(q)²/2m.
      const double back = q - vq.dh / m;
      if (back > p) {
        const BottomGap::Value v_back = gap(back);
        if (v_back.h <= 0.0) return close_bracket(value, p, value_of(vp), back, value_of(v_back));
      }
    }
    return close_bracket(value, p, value_of(vp), q, value_of(vq));
  }
  if (vq.dh <= 0.0) return kNone;
  // Minimum inside, both ends above: the tangents at p and q bound h from below.
  const double span = q - p;
  double u = (vp.h - vq.h + vq.dh * span) / (vq.dh - vp.dh);
  u = std::clamp(u, 0.0, span);
  const double lower = std::max(vp.h + vp.dh * u, vq.h + vq.dh * (u - span));
  if (lower > 0.0) return kNone;
  const double t_min_gap =
      close_bracket([&](double t) { return minus_slope_of(gap(t)); }, p, minus_slope_of(vp), q, minus_slope_of(vq));
  const BottomGap::Value v_min = gap(t_min_gap);
  if (!(v_min.h < 0.0)) return kNone;  // a touch (min gap exactly 0) is no collision
  return close_bracket(value, p, value_of(vp), t_min_gap, value_of(v_min));
}

}  // namespace

double fall_time(double D, double vz, double g) {
  const double sq = std::sqrt(vz * vz + 2.0 * g * D);
  if (vz > 0.0) return g > 0.0 ? (vz + sq) / g : kNever;
  return 2.0 * D / (sq - vz);  // vz = g = 0: 2D/0 = kNever
}

FreeFlight advance(const FreeFlight& p, double t, double gravity) {
  return {position_at(p, t, gravity), velocity_at(p, t, gravity), t};
}

double VibratingWall::angular_frequency() const { return 2.0 * std::numbers::pi * frequency; }

// The scene's wall (bulk::wall_position, bulk::wall_velocity): bitwise the same z_w(t), z_w'(t).
double VibratingWall::position(double t) const { return wall_position(motion, amplitude, frequency, t); }
double VibratingWall::velocity(double t) const { return wall_velocity(motion, amplitude, frequency, t); }

double VibratingWall::acceleration(double t) const {
  const double omega = angular_frequency();
  const double phase = omega * t;
  const double aw = amplitude * omega * omega;
  return motion == WallMotion::sine ? -aw * std::sin(phase) : aw * std::cos(phase);
}

double VibratingWall::lowest() const { return motion == WallMotion::sine ? -amplitude : 0.0; }
double VibratingWall::highest() const { return motion == WallMotion::sine ? amplitude : 2.0 * amplitude; }

WallHit predict_bottom_wall(double z0, double vz, double t0, double t_max, double radius, double gravity,
                            const VibratingWall& wall) {
  if (!(t_max >= t0)) return {};
  const double z_rel = z0 - radius;  // height of the sphere's lowest point
  const double top = wall.highest();
  const double bottom = wall.lowest();
  const double period = wall.amplitude > 0.0 ? 1.0 / wall.frequency : 0.0;

  // Before the lowest point falls to max z_w the gap is positive.
  double t_start = t0;
  if (z_rel > top) {
    const double tau = fall_time(z_rel - top, vz, gravity);
    if (tau == kNever) return {};
    t_start = std::max(t0, widened(t0, tau, -1.0));
  }
  // Once it is below min z_w (falling) the gap is ≤ 0: the crossing lies before.
  double t_end;
  const double above_bottom = z_rel - bottom;
  if (above_bottom > 0.0) {
    t_end = widened(t0, fall_time(above_bottom, vz, gravity), 1.0);
  } else {
    // Inside the wall's reach at its lowest (only from round-off or a broken state): rising, it
    // falls back through the level later; otherwise one period decides.
    const double disc = vz * vz + 2.0 * gravity * above_bottom;
    if (vz > 0.0 && gravity > 0.0 && disc > 0.0)
      t_end = widened(t0, (vz + std::sqrt(disc)) / gravity, 1.0);
    else
      t_end = t0 + std::max(vz, 0.0) / std::max(gravity, 1e-300) + period;
  }
  if (gravity == 0.0) {
    // Without gravity a rising particle leaves the wall's reach for good; a hovering one is met
    // within a period or never.
    if (vz > 0.0)
      t_end = std::min(t_end, widened(t0, std::max(top - z_rel, 0.0) / vz, 1.0));
    else if (vz == 0.0)
      t_end = std::min(t_end, t_start + period);
  }
  const double t_stop = std::min(t_end, t_max);
  if (!(t_start <= t_stop) || t_stop == kNever) return {};

  // Starting within reach of the wall and rising above it, the particle is out of reach between
  // the two crossings of max z_w: 2|D|/(vz + √disc) and (vz + √disc)/g, D = z_rel − max z_w ≤ 0.
  double gap_from = kNever, gap_to = kNever;
  if (z_rel <= top && vz > 0.0) {
    const double disc = vz * vz + 2.0 * gravity * (z_rel - top);
    if (disc > 0.0) {
      const double sq = std::sqrt(disc);
      gap_from = widened(t0, 2.0 * (top - z_rel) / (vz + sq), 1.0);
      gap_to = gravity > 0.0 ? widened(t0, (vz + sq) / gravity, -1.0) : kNever;
      if (!(gap_from < gap_to)) gap_from = gap_to = kNever;
    }
  }

  const BottomGap gap(z0, vz, t0, radius, gravity, wall);
  const CurvatureZeros zeros(gravity, wall);
  const double omega = wall.angular_frequency();
  const double max_curvature = gravity + wall.amplitude * omega * omega;  // |h''| ≤ g + Aω²
  // Earliest point of S on [from, to], piece by piece.
  auto scan = [&](double from, double to) -> double {
    long long j = zeros.exist() ? zeros.first_after(from) : 0;
    double p = from;
    BottomGap::Value vp = gap(p);
    for (;;) {
      double q = to;
      bool convex = false;
      if (zeros.exist()) {
        q = std::min(q, zeros.time(j));
        convex = CurvatureZeros::convex_before(j);
      }
      const BottomGap::Value vq = gap(q);
      const double t = piece_contact(gap, convex, max_curvature, p, vp, q, vq);
      if (t != kNone || q >= to) return t;
      p = q;
      vp = vq;
      ++j;
    }
  };
  double t = scan(t_start, std::min(t_stop, gap_from));
  if (t == kNone && gap_to <= t_stop) t = scan(gap_to, t_stop);
  if (t == kNone) return {};
  return {t, wall.position(t), wall.velocity(t)};
}

double lift_off_time(double t, double gravity, const VibratingWall& wall) {
  const CurvatureZeros zeros(gravity, wall);
  if (!zeros.exist()) return kNever;
  if (-gravity - wall.acceleration(t) > 0.0) return t;  // already decelerating harder than g
  long long j = zeros.first_after(t);
  if (CurvatureZeros::convex_before(j)) ++j;  // the next concave → convex zero
  return zeros.time(j);
}

double predict_top_wall(double z0, double vz, double t0, double radius, double gravity, double height) {
  if (!(vz > 0.0)) return kNever;
  const double gap = height - radius - z0;
  if (gap <= 0.0) return t0;
  const double disc = vz * vz - 2.0 * gravity * gap;
  if (!(disc > 0.0)) return kNever;
  return t0 + 2.0 * gap / (vz + std::sqrt(disc));
}

double predict_pair(const FreeFlight& i, const FreeFlight& j, double t_now, double diameter, double gravity,
                    double box_x, double box_y) {
  const Vec3 r = minimum_image(position_at(i, t_now, gravity) - position_at(j, t_now, gravity), box_x, box_y);
  // Gravity cancels in the relative velocity only at a common time.
  return predict_pair(r, velocity_at(i, t_now, gravity) - velocity_at(j, t_now, gravity), t_now, diameter);
}

Vec3 minimum_image(Vec3 r, double box_x, double box_y) {
  r.x -= box_x * std::round(r.x / box_x);
  r.y -= box_y * std::round(r.y / box_y);
  return r;
}

}  // namespace stickslip::bulk::event

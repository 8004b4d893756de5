#pragma once
// Prediction kernels of the event-driven (hard-sphere) bed: exact free flight under gravity, the
// first contact with the vibrating bottom wall, with the fixed top wall and between two spheres.
// Pure functions of the state they are given; no tolerances in length (see "Tolerances" below).
//
// Geometry (Tiwari, Bose & Kumaran, arXiv:2509.00474, the vibrated bed): gravity g along −z,
// periodic in x and y, bottom wall z_w(t) = A sin 2πft ("sine") or A(1 − cos 2πft) ("wiggle"),
// fixed top wall at z = H, spheres of diameter d (R = d/2).
//
// Contact convention, the same for every kernel: with s(t) the gap (surface separation) along the
// contact normal, a collision is the earliest time of the set
//     S = { t ≥ t0 : s(t) ≤ 0 and s'(t) < 0 }       (in contact and approaching).
// Consequences, which make the kernels safe to call again right after processing a collision:
//  - a pair or particle that just collided (s(t0) = 0 up to round-off, either sign, and s'(t0) > 0)
//    is not in S at t0: the next collision returned is a genuinely new one, however soon;
//  - a slight overlap from round-off that is still approaching (s(t0) ≤ 0, s'(t0) < 0) collides
//    immediately: the kernel returns t0 itself;
//  - a touch with zero approach speed (gap minimum exactly 0, s' = 0) is no collision: a hard-sphere
//    impulse is proportional to the approach speed, so a tangential touch exchanges nothing.
//    Grazes are decided by the sign of the evaluated minimum gap, deterministically (the same input
//    bits give the same answer); near a graze the decision can only be wrong where |min gap| is at
//    the round-off of the gap, and there the approach speed is O(√(round-off)), so either decision
//    changes the trajectory by that much.
#include <cmath>
#include <cstdint>
#include <limits>

#include "bulk/scene/scene.hpp"
#include "contact/vec3.hpp"

namespace stickslip::bulk::event {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

// A particle's state (position, velocity) at its own time t; between events it flies on the exact
// parabola r(t') = r + v (t' − t) − ½ g (t' − t)² ẑ.
struct FreeFlight {
  Vec3 r;
  Vec3 v;
  double t = 0.0;
};

// r(t) = r_p + v_p (t − t_p) − ½ g (t − t_p)² ẑ  (exact free flight, any sign of t − t_p).
inline Vec3 position_at(const Vec3& r_p, const Vec3& v_p, double t_p, double t, double gravity) {
  const double tau = t - t_p;
  return {r_p.x + v_p.x * tau, r_p.y + v_p.y * tau, r_p.z + tau * (v_p.z - 0.5 * gravity * tau)};
}
// v(t) = v_p − g (t − t_p) ẑ.
inline Vec3 velocity_at(const Vec3& v_p, double t_p, double t, double gravity) {
  return {v_p.x, v_p.y, v_p.z - gravity * (t - t_p)};
}
inline Vec3 position_at(const FreeFlight& p, double t, double gravity) {
  return position_at(p.r, p.v, p.t, t, gravity);
}
inline Vec3 velocity_at(const FreeFlight& p, double t, double gravity) { return velocity_at(p.v, p.t, t, gravity); }
// The state carried to time t (position_at and velocity_at together).
FreeFlight advance(const FreeFlight& p, double t, double gravity);

// The bottom wall: bitwise the same z_w(t), z_w'(t) as Scene::wall_position and Scene::wall_velocity
// (phase 2πft evaluated in the same order), so the event engine sees the bed's wall.
struct VibratingWall {
  double amplitude = 0.0;  // A
  double frequency = 0.0;  // f
  WallMotion motion = WallMotion::sine;

  static VibratingWall of(const Scene& s) { return {s.amplitude, s.frequency, s.wall_motion}; }
  double angular_frequency() const;     // ω = 2πf
  double position(double t) const;      // z_w(t)
  double velocity(double t) const;      // z_w'(t)
  double acceleration(double t) const;  // z_w''(t) = −Aω² sin 2πft (sine), Aω² cos 2πft (wiggle)
  double lowest() const;                // min z_w: −A (sine), 0 (wiggle)
  double highest() const;               // max z_w: A (sine), 2A (wiggle)
};

struct WallHit {
  double time = kNever;        // contact time, or kNever: no collision in the window
  double wall_position = 0.0;  // z_w(time)
  double wall_velocity = 0.0;  // z_w'(time); the particle's is vz − g (time − t0)
  bool hit() const { return time != kNever; }
};

// First collision of a particle (centre height z0, vertical velocity vz at time t0) with the
// vibrating bottom wall in [t0, t_max]: the earliest t in S for the gap
//     h(t) = z0 + vz τ − ½ g τ² − R − z_w(t),  τ = t − t0,
// or none (time = kNever). Returns t0 itself only for an approaching overlap (h(t0) ≤ 0, h'(t0) < 0);
// a particle leaving too slowly to get out of a round-off overlap gets a contact with zero
// approach speed where the wall catches up with it (below: "never got out").
// Preconditions: g ≥ 0, A ≥ 0, f > 0 when A > 0, radius > 0, finite inputs; t_max may be kNever
// (with g > 0 the answer is then always finite; with g = 0 the search also ends once the particle
// has risen above the wall's reach).
//
// Algorithm. h'' = −g − z_w'' = −g + Aω² sin(θ), with θ = 2πft (sine) or 2πft − π/2 (wiggle), so
// the zeros of h'' are known in closed form: θ = α, π − α (mod 2π), α = asin(g/(Aω²)) (none when
// Aω² ≤ g or A = 0). Between consecutive zeros h is either convex or concave, so h' is monotone
// and h has at most one extremum there; the first point of S on such a piece [p, q] follows from
// h, h' at the two ends:
//  - concave (h'' ≤ 0): if h(p) > 0 ≥ h(q) the superlevel set {h > 0} is an interval containing p,
//    so there is exactly one crossing in [p, q]; if h'(q) ≥ 0 or h(q) > 0 there is none;
//  - convex (h'' > 0): none if h'(p) ≥ 0; t = p if h(p) ≤ 0 < −h'(p); if h(q) ≤ 0 one crossing in
//    [p, q]; if h(q) > 0 and the minimum is inside, the two tangents at p and q bound h from below
//    (their intersection value > 0: no contact); otherwise the minimum t_m is located and, if
//    h(t_m) < 0, the crossing is bracketed by [p, t_m].
// Round-off: right after a collision h(p) is 0 ± round-off, and there the evaluated sign of h is
// noise that bisection could mistake for a crossing (the old collision again). So no bracket
// touches such a point: leaving at p (h'(p) > 0, concave piece) the bracket starts at
// p + h'(p)/M, where h ≥ h(p) + h'(p)²/2M (M = g + Aω² ≥ |h''|); if h is still ≤ 0 there the
// maximum t_M (zero of h') is located: h(t_M) ≤ 0 means the particle never got out and t_M is
// returned (contact with zero approach speed: the onset of a resting contact, see lift_off_time),
// otherwise the crossing is bracketed by [t_M, q]. Symmetrically, leaving again at q (convex
// piece, h(q) ≤ 0 < h'(q)) the bracket ends at q − h'(q)/M, where h ≤ h(q) − h'(q)²/2M.
// Only the part of [t0, t_max] where contact is possible is cut into pieces: from the time the
// centre falls to R + max z_w (before it h > 0) to the time it falls to R + min z_w (by then
// h ≤ 0: the crossing has happened), leaving out the flight above R + max z_w of a particle that
// starts within reach and rises out of it; all closed-form parabola roots, widened by kBandMargin.
// Brackets are refined by a safeguarded Newton iteration (the root of the local quadratic
// h + h'δ + h''δ²/2 from the last iterate, nudged half a tolerance past the root so the bracket
// closes from both sides; bisection whenever the step leaves the bracket or fails to halve),
// which keeps h(lo) > 0 ≥ h(hi). About 8 evaluations of h (one sin and cos each) per call on the
// default bed.
//
// Guarantees (exact arithmetic for h; in floating point up to the round-off of h):
//  - never a missed collision: every piece is decided by monotonicity/convexity, not sampling;
//  - never the same collision twice (see the convention above);
//  - the earliest collision: pieces are visited in time order and, within a piece, the crossing
//    found is the unique first one;
//  - the returned time has h(time) ≤ 0 as evaluated, within kRootTimeUlps ulps of a time with h > 0.
// Tolerances: no length tolerance; root brackets are closed to kRootTimeUlps units in the last
// place of the time (≈ 4ε|t|, with at most 200 iterations); the contact window is widened by
// kBandMargin (relative, in τ) plus kRootTimeUlps ulps of t on both sides so that a rounded
// parabola root cannot clip it.
WallHit predict_bottom_wall(double z0, double vz, double t0, double t_max, double radius, double gravity,
                            const VibratingWall& wall);
inline WallHit predict_bottom_wall(const FreeFlight& p, double t_max, double radius, double gravity,
                                   const VibratingWall& wall) {
  return predict_bottom_wall(p.r.z, p.v.z, p.t, t_max, radius, gravity, wall);
}

inline constexpr double kRootTimeUlps = 4.0;
inline constexpr double kBandMargin = 1e-9;

// Next time ≥ t at which the wall's acceleration falls through −g (z_w'' = −g, decreasing): a
// particle riding on the wall leaves it there. kNever if the wall never decelerates that hard
// (Aω² ≤ g). For the caller's treatment of a resting contact (the end of a chattering sequence).
double lift_off_time(double t, double gravity, const VibratingWall& wall);

// First collision with the fixed top wall at z = H: z(t) + R = H while vz(t) > 0, i.e. the smaller
// root of ½ g τ² − vz τ + D = 0, D = H − R − z0, written τ = 2D/(vz + √(vz² − 2gD)) (no cancellation).
// kNever if vz ≤ 0 or the apex stays below (vz² − 2gD ≤ 0: a touch at the apex is no collision);
// t0 itself if D ≤ 0 and vz > 0 (approaching overlap); none if D ≤ 0 and vz ≤ 0 (just collided).
double predict_top_wall(double z0, double vz, double t0, double radius, double gravity, double height);

// First collision of two spheres of diameter d: r = r_i − r_j, v = v_i − v_j at time t0 (gravity
// cancels: r(t) = r + v τ). With b = r·v, c = |r|² − d², a = |v|²: approaching requires b < 0;
// c ≤ 0 and b < 0: overlap from round-off that approaches, returns t0; c > 0: contact iff
// b² − a c > 0, at τ = c/(−b + √(b² − a c)) (the smaller root without cancellation).
// kNever otherwise (separating, just collided, or a tangential miss).
inline double predict_pair(const Vec3& r_ij, const Vec3& v_ij, double t0, double diameter) {
  const double b = dot(r_ij, v_ij);
  if (!(b < 0.0)) return kNever;
  const double c = norm2(r_ij) - diameter * diameter;
  if (c <= 0.0) return t0;
  const double disc = b * b - norm2(v_ij) * c;
  if (!(disc > 0.0)) return kNever;
  return t0 + c / (-b + std::sqrt(disc));
}
// The same from two states at their own times, brought to t_now, with the minimum image in x, y.
double predict_pair(const FreeFlight& i, const FreeFlight& j, double t_now, double diameter, double gravity,
                    double box_x, double box_y);

// τ > 0 at which a centre at height D > 0 above a level, moving at vz, falls through it: the positive
// root of D + vz τ − ½gτ² = 0 in the forms without cancellation, (vz + √(vz² + 2gD))/g rising and
// 2D/(√(vz² + 2gD) − vz) falling. kNever if never (g = 0 and vz ≥ 0).
double fall_time(double D, double vz, double g);

// Minimum image of a separation in the periodic x, y directions (box L_x × L_y); z untouched.
Vec3 minimum_image(Vec3 r, double box_x, double box_y);

}  // namespace stickslip::bulk::event

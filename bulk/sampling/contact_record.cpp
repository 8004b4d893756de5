#include "bulk/sampling/contact_record.hpp"

#include "common/csv.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>

namespace stickslip::bulk {

namespace {
// Components of v in the orthonormal frame (n̂, k̂, n̂ × k̂): the impact solver's frame (+x, +y, +z).
Vec3 in_frame(const Vec3& v, const Vec3& n, const Vec3& k, const Vec3& b) { return {dot(v, n), dot(v, k), dot(v, b)}; }

collision::BodyState rotate(const collision::BodyState& s, const Vec3& n, const Vec3& k, const Vec3& b) {
  return {in_frame(s.v_i, n, k, b), in_frame(s.v_j, n, k, b), in_frame(s.omega_i, n, k, b),
          in_frame(s.omega_j, n, k, b)};
}
}  // namespace

ActiveContact begin_contact(int i, int j, const Vec3& normal, const collision::BodyState& pre, const Vec3& slip,
                            double t_start) {
  ActiveContact a;
  a.rec.i = i;
  a.rec.j = j;
  a.rec.t_start = t_start;
  a.rec.normal = normal;
  a.rec.pre = pre;
  const double s = norm(slip);
  a.slip_direction = s > 0 ? slip / s : Vec3{};
  return a;
}

void finish_contact(ActiveContact& a, const Scene& scene) {
  ContactRecord& rec = a.rec;
  const bool pair = rec.j >= 0;
  const Vec3 n = rec.normal;
  Vec3 k = a.slip_direction;
  if (norm2(k) == 0.0) {  // head-on: any tangent direction
    k = std::abs(n.x) < 0.9 ? cross(n, Vec3{1, 0, 0}) : cross(n, Vec3{0, 1, 0});
    k = k / norm(k);
  }
  const Vec3 b = cross(n, k);

  collision::ImpactResult r;
  r.setup.law = scene.law;
  r.setup.contact = pair ? contact::ContactKind::pair : contact::ContactKind::wall;
  r.pre = rotate(rec.pre, n, k, b);
  r.post = rotate(rec.post, n, k, b);
  if (!pair) r.pre.v_j = r.pre.omega_j = r.post.v_j = r.post.omega_j = Vec3{};
  const double R = 0.5 * scene.law.diameter;
  const Vec3 v = r.pre.v_i - r.pre.v_j;
  const Vec3 spin = R * r.pre.omega_i + (pair ? R : 0.0) * r.pre.omega_j;
  const Vec3 n0{1, 0, 0};
  const Vec3 slip = v - dot(v, n0) * n0 + cross(spin, n0);
  const double v_n = dot(v, n0);
  rec.speed = std::sqrt(v_n * v_n + norm2(slip));
  rec.impact_angle_deg = std::atan2(norm(slip), std::abs(v_n)) * 180.0 / std::numbers::pi;
  r.setup.speed = rec.speed > 0 ? rec.speed : 1.0;
  r.phases = a.phases;
  r.repulsive_end = a.repulsive_end > 0 ? a.repulsive_end : rec.t_end - rec.t_start;
  r.slip_reversed = a.slip_reversed;
  r.slip_reversal_time = a.slip_reversal_time;
  r.contact_duration = rec.t_end - rec.t_start;
  // Time of maximum compression, closed form atan2(ω_d, ζω_0)/ω_d (classify_regime needs it).
  const auto ts = contact::timescales(scene.law, r.setup.contact);
  r.max_compression_time = std::atan2(ts.omega_d, ts.damping_ratio * ts.omega_0) / ts.omega_d;
  collision::measure_outcome(r);
  rec.regime = r.phases.empty() ? collision::Regime::sticking : collision::classify_regime(r);
  double sliding = 0;
  for (const auto& p : r.phases)
    if (p.sliding) sliding += p.t_end - p.t_start;
  rec.sliding_fraction = r.contact_duration > 0 ? sliding / r.contact_duration : 0.0;
  rec.e_n = r.e_n;
  rec.beta = r.beta;
  set_energies(rec, r.energy, r.setup.speed, scene);
}

void set_energies(ContactRecord& rec, const collision::EnergyTerms& e, double speed, const Scene& scene) {
  const double u0 = scene.velocity_unit();
  const double to_paper = (speed * speed) / (u0 * u0);
  rec.delta_E = e.delta_total * to_paper;
  rec.exchange = e.exchange * to_paper;
  rec.theta = e.theta;
  rec.delta_E_tangential = e.tangential_loss * to_paper;
  rec.delta_translational = e.delta_translational * to_paper;
  rec.delta_rotational = e.delta_rotational * to_paper;
}

namespace {
// The columns of contacts.csv (common/csv.hpp): %d, %.9g and %.6f; an undefined value (the event
// engine's sliding_fraction, Θ without a loss) is an empty cell, as in profiles.csv.
csv::Columns<ContactRecord> contact_columns() {
  using csv::Buffer;
  using R = ContactRecord;
  csv::Columns<R> c = {
      {"i", [](Buffer& o, const R& r) { csv::integer(o, r.i); }},
      {"j", [](Buffer& o, const R& r) { csv::integer(o, r.j); }},
      {"kind", [](Buffer& o,
                  const R& r) { csv::text(o, r.j >= 0 ? "pair" : (r.j == kBottomWall ? "bottom_wall" : "top_wall")); }},
      {"t_start", [](Buffer& o, const R& r) { csv::general(o, r.t_start, 9); }},
      {"t_end", [](Buffer& o, const R& r) { csv::general(o, r.t_end, 9); }},
      {"nx", [](Buffer& o, const R& r) { csv::general(o, r.normal.x, 9); }},
      {"ny", [](Buffer& o, const R& r) { csv::general(o, r.normal.y, 9); }},
      {"nz", [](Buffer& o, const R& r) { csv::general(o, r.normal.z, 9); }},
  };
  // pre_vix … post_wjz: the pre- and post-collision v_i, v_j, ω_i, ω_j, component by component.
  static constexpr std::string_view kStates[2] = {"pre", "post"}, kVectors[4] = {"vi", "vj", "wi", "wj"},
                                    kAxes[3] = {"x", "y", "z"};
  for (int s = 0; s < 2; ++s)
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) {
        const std::string name = std::string(kStates[s]) + "_" + std::string(kVectors[v]) + std::string(kAxes[k]);
        c.push_back({name, [s, v, k](Buffer& o, const R& r) {
                       const collision::BodyState& b = s == 0 ? r.pre : r.post;
                       const Vec3* vectors[4] = {&b.v_i, &b.v_j, &b.omega_i, &b.omega_j};
                       const Vec3& x = *vectors[v];
                       csv::general(o, k == 0 ? x.x : k == 1 ? x.y : x.z, 9);
                     }});
      }
  const csv::Columns<R> tail = {
      {"speed", [](Buffer& o, const R& r) { csv::general(o, r.speed, 9); }},
      {"impact_angle_deg", [](Buffer& o, const R& r) { csv::fixed(o, r.impact_angle_deg, 6); }},
      {"e_n", [](Buffer& o, const R& r) { csv::general(o, r.e_n, 9); }},
      {"beta", [](Buffer& o, const R& r) { csv::general(o, r.beta, 9); }},
      {"binary", [](Buffer& o, const R& r) { csv::integer(o, r.binary ? 1 : 0); }},
      {"regime", [](Buffer& o, const R& r) { csv::text(o, collision::to_string(r.regime)); }},
      {"sliding_fraction", [](Buffer& o, const R& r) { csv::fixed(o, r.sliding_fraction, 6); }},
      {"delta_E", [](Buffer& o, const R& r) { csv::general(o, r.delta_E, 9); }},
      {"delta_E_tr", [](Buffer& o, const R& r) { csv::general(o, r.delta_translational, 9); }},
      {"delta_E_rot", [](Buffer& o, const R& r) { csv::general(o, r.delta_rotational, 9); }},
      {"E_exch", [](Buffer& o, const R& r) { csv::general(o, r.exchange, 9); }},
      {"Theta", [](Buffer& o, const R& r) { csv::general(o, r.theta, 9); }},
      {"delta_E_tangential", [](Buffer& o, const R& r) { csv::general(o, r.delta_E_tangential, 9); }},
  };
  c.insert(c.end(), tail.begin(), tail.end());
  return c;
}

const csv::Columns<ContactRecord>& columns() {
  static const csv::Columns<ContactRecord> c = contact_columns();
  return c;
}
}  // namespace

const char* contact_csv_header() {
  static const std::string h = [] {
    std::string text = csv::header(columns());
    text.pop_back();  // the newline
    return text;
  }();
  return h.c_str();
}

void append_contact_row(std::string& out, const ContactRecord& r) {
  thread_local csv::Buffer row;
  row.clear();
  csv::append_row(row, columns(), r);
  out.append(row.data(), row.size());
}

}  // namespace stickslip::bulk

#include "bulk/sampling/contact_record.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>

namespace stickslip::bulk {

namespace {
// Components of v in the orthonormal frame (n̂, k̂, n̂ × k̂): the impact solver's frame (+x, +y, +z).
Vec3 in_frame(const Vec3& v, const Vec3& n, const Vec3& k, const Vec3& b) { return {dot(v, n), dot(v, k), dot(v, b)}; }

collision::BodyState rotate(const collision::BodyState& s, const Vec3& n, const Vec3& k, const Vec3& b) {
  return {in_frame(s.v_i, n, k, b), in_frame(s.v_j, n, k, b), in_frame(s.omega_i, n, k, b), in_frame(s.omega_j, n, k, b)};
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

const char* contact_csv_header() {
  return "i,j,kind,t_start,t_end,nx,ny,nz,"
         "pre_vix,pre_viy,pre_viz,pre_vjx,pre_vjy,pre_vjz,pre_wix,pre_wiy,pre_wiz,pre_wjx,pre_wjy,pre_wjz,"
         "post_vix,post_viy,post_viz,post_vjx,post_vjy,post_vjz,post_wix,post_wiy,post_wiz,post_wjx,post_wjy,post_wjz,"
         "speed,impact_angle_deg,e_n,beta,binary,regime,sliding_fraction,delta_E,delta_E_tr,delta_E_rot,E_exch,Theta,delta_E_tangential";
}

namespace {

// One CSV row built with std::to_chars: the same text as printf's %.9g (general, 9 digits), %.6f
// and %d, several times faster than fprintf (contacts.csv was most of an event-engine run's time).
class RowText {
 public:
  // An undefined value (the event engine's sliding_fraction, Θ without a loss) is an empty cell, as
  // in profiles.csv, never nan or inf.
  void general9(double x) {
    if (std::isfinite(x)) put(std::to_chars(p_, end(), x, std::chars_format::general, 9));
  }
  void fixed6(double x) {
    if (std::isfinite(x)) put(std::to_chars(p_, end(), x, std::chars_format::fixed, 6));
  }
  void integer(int x) { put(std::to_chars(p_, end(), x)); }
  void text(std::string_view s) {
    if (s.size() > static_cast<std::size_t>(end() - p_)) throw std::length_error("contacts.csv row too long");
    std::memcpy(p_, s.data(), s.size());
    p_ += s.size();
  }
  void comma() { text(","); }
  std::string_view view() const { return {buf_, static_cast<std::size_t>(p_ - buf_)}; }

 private:
  char* end() { return buf_ + sizeof buf_; }
  void put(std::to_chars_result r) {
    if (r.ec != std::errc()) throw std::length_error("contacts.csv row too long");
    p_ = r.ptr;
  }
  char buf_[4096];  // a row holds 46 fields; %.6f of the largest double is 316 characters
  char* p_ = buf_;
};

void format_contact_row(RowText& row, const ContactRecord& r) {
  row.integer(r.i);
  row.comma();
  row.integer(r.j);
  row.comma();
  row.text(r.j >= 0 ? "pair" : (r.j == kBottomWall ? "bottom_wall" : "top_wall"));
  for (double x : {r.t_start, r.t_end, r.normal.x, r.normal.y, r.normal.z}) row.comma(), row.general9(x);
  for (const collision::BodyState* s : {&r.pre, &r.post})
    for (const Vec3* v : {&s->v_i, &s->v_j, &s->omega_i, &s->omega_j})
      for (double x : {v->x, v->y, v->z}) row.comma(), row.general9(x);
  row.comma(), row.general9(r.speed);
  row.comma(), row.fixed6(r.impact_angle_deg);
  row.comma(), row.general9(r.e_n);
  row.comma(), row.general9(r.beta);
  row.comma(), row.integer(r.binary ? 1 : 0);
  row.comma(), row.text(collision::to_string(r.regime));
  row.comma(), row.fixed6(r.sliding_fraction);
  for (double x : {r.delta_E, r.delta_translational, r.delta_rotational, r.exchange, r.theta, r.delta_E_tangential})
    row.comma(), row.general9(x);
  row.text("\n");
}
}  // namespace

void write_contact_row(std::FILE* f, const ContactRecord& r) {
  RowText row;
  format_contact_row(row, r);
  std::fwrite(row.view().data(), 1, row.view().size(), f);
}

void append_contact_row(std::string& out, const ContactRecord& r) {
  RowText row;
  format_contact_row(row, r);
  out.append(row.view());
}

}  // namespace stickslip::bulk

#include "collision/tables/angle_series.hpp"

#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace stickslip::collision {

namespace {
constexpr double kGrazingDeg = 90.0;
}  // namespace

// Nodes (with the γ = 90° limit appended) and their GSL state: one interpolant per piece between
// regime boundaries that are nodes, so that no derivative estimate reaches across a kink of β(γ).
struct AngleSeries::Interpolant {
  struct Piece {
    std::size_t first = 0, count = 0;  // nodes [first, first + count)
    gsl_interp* e_interp = nullptr;
    gsl_interp* beta_interp = nullptr;
    gsl_interp_accel* accel = nullptr;  // per piece: it caches an index into the piece's nodes
  };
  std::vector<double> angle, e_n, beta;
  std::vector<std::size_t> splits;  // interior node indices where a piece ends and the next begins
  std::vector<Piece> pieces;
  std::vector<double> piece_start;  // angle of the first node of pieces 1, 2, …

  Interpolant(std::vector<double> a, std::vector<double> e, std::vector<double> b, std::vector<std::size_t> at)
      : angle(std::move(a)), e_n(std::move(e)), beta(std::move(b)), splits(std::move(at)) {
    const std::size_t n = angle.size();
    if (n < 2) return;
    std::size_t first = 0;
    for (std::size_t k = 0; k <= splits.size(); ++k) {
      const std::size_t last = k < splits.size() ? splits[k] : n - 1;
      Piece p;
      p.first = first;
      p.count = last - first + 1;
      const gsl_interp_type* type = p.count >= 3 ? gsl_interp_steffen : gsl_interp_linear;
      p.e_interp = gsl_interp_alloc(type, p.count);
      p.beta_interp = gsl_interp_alloc(type, p.count);
      p.accel = gsl_interp_accel_alloc();
      gsl_interp_init(p.e_interp, angle.data() + first, e_n.data() + first, p.count);
      gsl_interp_init(p.beta_interp, angle.data() + first, beta.data() + first, p.count);
      pieces.push_back(p);
      if (k > 0) piece_start.push_back(angle[first]);
      first = last;
    }
  }
  Interpolant(const Interpolant& o) : Interpolant(o.angle, o.e_n, o.beta, o.splits) {}
  Interpolant& operator=(const Interpolant&) = delete;
  ~Interpolant() {
    for (Piece& p : pieces) {
      gsl_interp_free(p.e_interp);
      gsl_interp_free(p.beta_interp);
      gsl_interp_accel_free(p.accel);
    }
  }

  // Below the first node: the straight line through the first two (β is smooth as γ → 0).
  double extrapolate(const std::vector<double>& y, double a) const {
    return y[0] + (a - angle[0]) * (y[1] - y[0]) / (angle[1] - angle[0]);
  }
  void eval(double a, double* e, double* b) const {
    if (angle.size() == 1) {
      if (e) *e = e_n[0];
      if (b) *b = beta[0];
    } else if (a < angle[0]) {
      if (e) *e = extrapolate(e_n, a);
      if (b) *b = extrapolate(beta, a);
    } else {
      const Piece& p = pieces[static_cast<std::size_t>(std::upper_bound(piece_start.begin(), piece_start.end(), a) -
                                                       piece_start.begin())];
      const double* x = angle.data() + p.first;
      if (e) *e = gsl_interp_eval(p.e_interp, x, e_n.data() + p.first, a, p.accel);
      if (b) *b = gsl_interp_eval(p.beta_interp, x, beta.data() + p.first, a, p.accel);
    }
  }
};

AngleSeries::AngleSeries(std::vector<double> angle_deg, std::vector<double> e_n, std::vector<double> beta,
                         std::vector<double> boundaries_deg, std::vector<Regime> regimes)
    : boundaries_(std::move(boundaries_deg)), regimes_(std::move(regimes)) {
  const std::size_t n = angle_deg.size();
  auto fail = [](const std::string& what) { throw std::invalid_argument("angle series: " + what); };
  if (n == 0) fail("no nodes");
  if (e_n.size() != n || beta.size() != n) fail("e_n, beta and angle have different lengths");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(angle_deg[i] >= 0 && angle_deg[i] <= kGrazingDeg)) fail("angle outside [0, 90] degrees");
    if (i > 0 && !(angle_deg[i] > angle_deg[i - 1])) fail("angles not increasing");
    if (!std::isfinite(e_n[i]) || !std::isfinite(beta[i])) fail("non-finite e_n or beta");
  }
  if (regimes_.size() != boundaries_.size() + 1) fail("regimes must number one more than boundaries");
  for (std::size_t i = 1; i < boundaries_.size(); ++i)
    if (!(boundaries_[i] > boundaries_[i - 1])) fail("regime boundaries not increasing");
  // Pieces split at the boundaries that are nodes (compute_table makes every boundary a node).
  std::vector<std::size_t> splits;
  for (double b : boundaries_) {
    const auto it = std::lower_bound(angle_deg.begin(), angle_deg.end(), b - 1e-9);
    const auto i = static_cast<std::size_t>(it - angle_deg.begin());
    if (it != angle_deg.end() && std::abs(*it - b) <= 1e-9 && i > 0 && (splits.empty() || splits.back() < i))
      splits.push_back(i);
  }
  if (angle_deg.back() < kGrazingDeg) {
    // The γ = 90° limit β = −1 is bridged linearly only from Walton's line or a (nearly) smooth series.
    if (!bridges_to_grazing(regimes_.back(), beta.back()))
      fail("the last node (" + std::to_string(angle_deg.back()) + " deg) is " +
           std::string(to_string(regimes_.back())) + ", not gross sliding: extend the angles towards 90 degrees");
    angle_deg.push_back(kGrazingDeg);
    e_n.push_back(e_n.back());
    beta.push_back(-1.0);
  }
  if (!splits.empty() && splits.back() == angle_deg.size() - 1) splits.pop_back();  // a boundary at the last node
  interp_ = std::make_unique<Interpolant>(std::move(angle_deg), std::move(e_n), std::move(beta), std::move(splits));
}

AngleSeries AngleSeries::from_node_regimes(std::vector<double> angle_deg, std::vector<double> e_n,
                                           std::vector<double> beta, const std::vector<Regime>& node_regimes) {
  if (node_regimes.size() != angle_deg.size() || node_regimes.empty())
    throw std::invalid_argument("angle series: one regime per node required");
  std::vector<double> boundaries;
  std::vector<Regime> regimes{node_regimes.front()};
  for (std::size_t i = 1; i < node_regimes.size(); ++i)
    if (node_regimes[i] != regimes.back()) {
      boundaries.push_back(angle_deg[i]);
      regimes.push_back(node_regimes[i]);
    }
  return AngleSeries(std::move(angle_deg), std::move(e_n), std::move(beta), std::move(boundaries), std::move(regimes));
}

AngleSeries::AngleSeries(const AngleSeries& o)
    : interp_(std::make_unique<Interpolant>(*o.interp_)), boundaries_(o.boundaries_), regimes_(o.regimes_) {}
AngleSeries& AngleSeries::operator=(const AngleSeries& o) {
  if (this != &o) *this = AngleSeries(o);
  return *this;
}
AngleSeries::AngleSeries(AngleSeries&&) noexcept = default;
AngleSeries& AngleSeries::operator=(AngleSeries&&) noexcept = default;
AngleSeries::~AngleSeries() = default;

namespace {
double clamp_angle(double a) { return std::clamp(a, 0.0, kGrazingDeg); }
}  // namespace

AngleSeries::Point AngleSeries::at(double angle_deg) const {
  Point p;
  if (std::isnan(angle_deg)) {
    p.e_n = p.beta = std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  const double a = clamp_angle(angle_deg);
  interp_->eval(a, &p.e_n, &p.beta);
  p.regime = regime(a);
  return p;
}

double AngleSeries::beta(double angle_deg) const {
  if (std::isnan(angle_deg)) return angle_deg;
  double b;
  interp_->eval(clamp_angle(angle_deg), nullptr, &b);
  return b;
}

double AngleSeries::e_n(double angle_deg) const {
  if (std::isnan(angle_deg)) return angle_deg;
  double e;
  interp_->eval(clamp_angle(angle_deg), &e, nullptr);
  return e;
}

Regime AngleSeries::regime(double angle_deg) const {
  const auto above = std::upper_bound(boundaries_.begin(), boundaries_.end(), angle_deg);
  return regimes_[static_cast<std::size_t>(above - boundaries_.begin())];
}

const std::vector<double>& AngleSeries::node_angles_deg() const { return interp_->angle; }
const std::vector<double>& AngleSeries::node_e_n() const { return interp_->e_n; }
const std::vector<double>& AngleSeries::node_beta() const { return interp_->beta; }

}  // namespace stickslip::collision

#include "collision/lookup.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace stickslip::collision {

struct BetaLookup::Series {
  Key key;
  std::vector<double> angle, beta, e_n;
  gsl_interp* beta_interp = nullptr;
  gsl_interp* e_interp = nullptr;
  ~Series() {
    if (beta_interp) gsl_interp_free(beta_interp);
    if (e_interp) gsl_interp_free(e_interp);
  }
  double eval(const std::vector<double>& y, gsl_interp* interp, double a) const {
    const std::size_t n = angle.size();
    if (n == 1) return y[0];
    if (a <= angle[0]) return y[0] + (a - angle[0]) * (y[1] - y[0]) / (angle[1] - angle[0]);
    if (a >= angle[n - 1]) return y[n - 1];
    return gsl_interp_eval(interp, angle.data(), y.data(), a, nullptr);
  }
};

BetaLookup::BetaLookup() = default;
BetaLookup::BetaLookup(BetaLookup&&) noexcept = default;
BetaLookup& BetaLookup::operator=(BetaLookup&&) noexcept = default;
BetaLookup::~BetaLookup() = default;

BetaLookup BetaLookup::from_csv(const std::string& path) {
  gsl_set_error_handler_off();
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read beta table " + path);
  BetaLookup lookup;
  std::string line;
  std::vector<std::string> header;
  std::map<std::tuple<double, double, double, int, int>, std::unique_ptr<Series>> by_key;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      lookup.metadata_ += line + '\n';
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (header.empty()) {
      header = f;
      continue;
    }
    auto col = [&](const char* name) -> const std::string& {
      const auto it = std::find(header.begin(), header.end(), name);
      if (it == header.end()) throw std::runtime_error(path + ": no column " + name);
      const auto i = static_cast<std::size_t>(it - header.begin());
      if (i >= f.size()) throw std::runtime_error(path + ":" + std::to_string(line_no) + ": short row");
      return f[i];
    };
    try {
      Key k{std::stod(col("kappa")), std::stod(col("mu")), std::stod(col("e_n_target")),
            contact::end_rule_from_string(col("end_rule")), contact::contact_kind_from_string(col("contact"))};
      auto& s = by_key[{k.kappa, k.mu, k.e_n, static_cast<int>(k.end_rule), static_cast<int>(k.contact)}];
      if (!s) {
        s = std::make_unique<Series>();
        s->key = k;
      }
      s->angle.push_back(std::stod(col("angle_deg")));
      s->beta.push_back(std::stod(col("beta")));
      s->e_n.push_back(std::stod(col("e_n")));
    } catch (const std::invalid_argument&) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": malformed row");
    }
  }
  for (auto& [key, s] : by_key) {
    const std::size_t n = s->angle.size();
    for (std::size_t i = 1; i < n; ++i)
      if (!(s->angle[i] > s->angle[i - 1])) throw std::runtime_error(path + ": angles not increasing within a series");
    if (n >= 3) {
      s->beta_interp = gsl_interp_alloc(gsl_interp_steffen, n);
      s->e_interp = gsl_interp_alloc(gsl_interp_steffen, n);
      gsl_interp_init(s->beta_interp, s->angle.data(), s->beta.data(), n);
      gsl_interp_init(s->e_interp, s->angle.data(), s->e_n.data(), n);
    } else if (n == 2) {
      s->beta_interp = gsl_interp_alloc(gsl_interp_linear, n);
      s->e_interp = gsl_interp_alloc(gsl_interp_linear, n);
      gsl_interp_init(s->beta_interp, s->angle.data(), s->beta.data(), n);
      gsl_interp_init(s->e_interp, s->angle.data(), s->e_n.data(), n);
    }
    lookup.series_.push_back(std::move(s));
  }
  if (lookup.series_.empty()) throw std::runtime_error(path + ": no rows");
  return lookup;
}

const BetaLookup::Series& BetaLookup::find(const Key& k) const {
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  for (const auto& s : series_)
    if (close(s->key.kappa, k.kappa) && close(s->key.mu, k.mu) && close(s->key.e_n, k.e_n) &&
        s->key.end_rule == k.end_rule && s->key.contact == k.contact)
      return *s;
  std::ostringstream msg;
  msg << "kappa=" << k.kappa << " mu=" << k.mu << " e_n=" << k.e_n << " end_rule=" << contact::to_string(k.end_rule)
      << " contact=" << contact::to_string(k.contact);
  throw contact::ParameterError("table series", msg.str(), "a (kappa, mu, e_n, end_rule, contact) present in the table");
}

double BetaLookup::beta(const Key& key, double angle_deg) const {
  const Series& s = find(key);
  return s.eval(s.beta, s.beta_interp, angle_deg);
}

double BetaLookup::e_n(const Key& key, double angle_deg) const {
  const Series& s = find(key);
  return s.eval(s.e_n, s.e_interp, angle_deg);
}

std::size_t BetaLookup::series_count() const { return series_.size(); }
const std::string& BetaLookup::metadata() const { return metadata_; }

}  // namespace stickslip::collision

#include "collision/tables/lookup.hpp"

#include "common/csv.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace stickslip::collision {

struct BetaLookup::Entry {
  Key key;
  AngleSeries series;
};

BetaLookup::BetaLookup() = default;
BetaLookup::BetaLookup(BetaLookup&&) noexcept = default;
BetaLookup& BetaLookup::operator=(BetaLookup&&) noexcept = default;
BetaLookup::~BetaLookup() = default;

BetaLookup BetaLookup::from_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read beta table " + path);
  struct Nodes {
    Key key;
    std::vector<double> angle, beta, e_n;
    std::vector<Regime> regime;
  };
  BetaLookup lookup;
  std::map<std::tuple<double, double, double, int, int>, Nodes> by_key;
  csv::Reader rows(in, path);
  while (rows.next()) {
    try {
      Key k{std::stod(rows["kappa"]), std::stod(rows["mu"]), std::stod(rows["e_n_target"]),
            contact::end_rule_from_string(rows["end_rule"]), contact::contact_kind_from_string(rows["contact"])};
      Nodes& s = by_key[{k.kappa, k.mu, k.e_n, static_cast<int>(k.end_rule), static_cast<int>(k.contact)}];
      s.key = k;
      s.angle.push_back(std::stod(rows["angle_deg"]));
      s.beta.push_back(std::stod(rows["beta"]));
      s.e_n.push_back(std::stod(rows["e_n"]));
      s.regime.push_back(regime_from_string(rows["regime"]));
    } catch (const std::invalid_argument&) {  // std::stod and contact::ParameterError
      throw std::runtime_error(path + ":" + std::to_string(rows.line()) + ": malformed row");
    }
  }
  lookup.metadata_ = rows.comments();
  for (auto& [tuple, s] : by_key) {
    try {
      lookup.series_.push_back(std::make_unique<Entry>(Entry{
          s.key, AngleSeries::from_node_regimes(std::move(s.angle), std::move(s.e_n), std::move(s.beta), s.regime)}));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}: series kappa={:g} mu={:g} e_n={:g} {}: {}", path, s.key.kappa, s.key.mu,
                                           s.key.e_n, contact::to_string(s.key.contact), e.what()));
    }
  }
  if (lookup.series_.empty()) throw std::runtime_error(path + ": no rows");
  return lookup;
}

const AngleSeries& BetaLookup::series(const Key& k) const {
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  for (const auto& s : series_)
    if (close(s->key.kappa, k.kappa) && close(s->key.mu, k.mu) && close(s->key.e_n, k.e_n) &&
        s->key.end_rule == k.end_rule && s->key.contact == k.contact)
      return s->series;
  throw contact::ParameterError("table series",
                                fmt::format("kappa={:g} mu={:g} e_n={:g} end_rule={} contact={}", k.kappa, k.mu, k.e_n,
                                            contact::to_string(k.end_rule), contact::to_string(k.contact)),
                                "a (kappa, mu, e_n, end_rule, contact) present in the table");
}

double BetaLookup::beta(const Key& key, double angle_deg) const { return series(key).beta(angle_deg); }
double BetaLookup::e_n(const Key& key, double angle_deg) const { return series(key).e_n(angle_deg); }
std::size_t BetaLookup::series_count() const { return series_.size(); }
const std::string& BetaLookup::metadata() const { return metadata_; }

}  // namespace stickslip::collision

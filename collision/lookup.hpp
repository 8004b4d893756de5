#pragma once
// Interpolating lookup β(γ), e_n(γ) over a β table (GSL Steffen interpolation: monotone between
// nodes, no overshoot at the kinks of regime boundaries). The bed uses it to compare its contacts
// with the table. Series are matched exactly on (κ, μ, e_n, end rule, contact); γ is interpolated.
#include <memory>
#include <string>
#include <vector>

#include "contact/lsd_parameters.hpp"

namespace stickslip::collision {

class BetaLookup {
 public:
  // Reads a CSV written by `stickslip table`; throws std::runtime_error on a malformed file.
  static BetaLookup from_csv(const std::string& path);
  BetaLookup(BetaLookup&&) noexcept;
  BetaLookup& operator=(BetaLookup&&) noexcept;
  ~BetaLookup();

  struct Key {
    double kappa, mu, e_n;
    contact::EndRule end_rule = contact::EndRule::overlap;
    contact::ContactKind contact = contact::ContactKind::pair;
  };
  // Interpolated at angle γ (degrees). Inside [first, last] node: Steffen; below the first node:
  // linear extrapolation from the first two nodes (β is smooth as γ → 0); above the last: the last
  // value. Throws contact::ParameterError when no series matches the key (naming the field).
  double beta(const Key& key, double angle_deg) const;
  double e_n(const Key& key, double angle_deg) const;
  std::size_t series_count() const;
  const std::string& metadata() const;  // the table's '#' header lines

 private:
  struct Series;
  BetaLookup();
  const Series& find(const Key& key) const;
  std::vector<std::unique_ptr<Series>> series_;
  std::string metadata_;
};

}  // namespace stickslip::collision

#pragma once
// A β table read from a CSV written by `stickslip table`: its series, matched exactly on
// (κ, μ, e_n, end rule, contact), each an AngleSeries (angle_series.hpp: Steffen interpolation in γ,
// the γ → 90° limit, regimes). Resolve a series once with series(key) and evaluate that; beta() and
// e_n() search the series on every call and are meant for occasional use.
#include <memory>
#include <string>
#include <vector>

#include "collision/tables/angle_series.hpp"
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
  // The series of this key; throws contact::ParameterError when none matches (naming the field).
  const AngleSeries& series(const Key& key) const;
  // series(key).beta(γ), series(key).e_n(γ), γ in degrees.
  double beta(const Key& key, double angle_deg) const;
  double e_n(const Key& key, double angle_deg) const;
  std::size_t series_count() const;
  const std::string& metadata() const;  // the table's '#' header lines

 private:
  struct Entry;
  BetaLookup();
  std::vector<std::unique_ptr<Entry>> series_;
  std::string metadata_;
};

}  // namespace stickslip::collision

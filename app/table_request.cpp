// `stickslip table`'s options into its grid (table_request.hpp).
#include "app/table_request.hpp"

namespace stickslip::app {

collision::TableGrid grid_of(const TableRequest& r) {
  collision::TableGrid g = r.grid;
  std::vector<std::string> contacts = r.contacts;
  if (r.paper) {
    const auto p = collision::paper_grid();
    if (g.kappa.empty()) g.kappa = p.kappa;
    if (g.mu.empty()) g.mu = p.mu;
    if (g.e_n.empty()) g.e_n = p.e_n;
    if (g.angles_deg.empty() && r.angle_range.empty()) g.angles_deg = p.angles_deg;
    if (!r.contacts_given) contacts = {"pair", "wall"};
  }
  if (!r.angle_range.empty()) {
    if (r.angle_range.size() != 3)
      throw ParameterError("angle_range", std::to_string(r.angle_range.size()) + " numbers",
                           "3 numbers: start stop step");
    if (!r.grid.angles_deg.empty())
      throw ParameterError("angle_range", "given with angles", "either angles or angle_range, not both");
    g.angles_deg = collision::angle_range(r.angle_range[0], r.angle_range[1], r.angle_range[2]);
  }
  g.end_rules.clear();
  for (const auto& rule : r.rules) g.end_rules.push_back(contact::end_rule_from_string(rule));
  g.contacts.clear();
  for (const auto& c : contacts) g.contacts.push_back(contact::contact_kind_from_string(c));
  g.integrator.integrator = collision::integrator_from_string(r.integrator);
  g.distribution = collision::angle_distribution_from_string(r.distribution);
  return g;
}

}  // namespace stickslip::app

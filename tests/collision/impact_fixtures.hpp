// Shared by the collision tests: an impact setup from its parameters, and the seven worked
// examples of docs/model.md#worked-examples (an independent exact solution, printed to 6 digits).
#pragma once
#include "collision/solver/impact.hpp"
#include "contact/lsd_parameters.hpp"

namespace stickslip::collision::testing_data {

inline ImpactSetup make_setup(double kappa, double mu, double e_n, double angle,
                              contact::ContactKind kind = contact::ContactKind::pair,
                              contact::EndRule rule = contact::EndRule::overlap) {
  ImpactSetup s;
  s.law.kappa = kappa;
  s.law.mu = mu;
  s.law.e_n = e_n;
  s.law.end_rule = rule;
  s.contact = kind;
  s.angle_deg = angle;
  return s;
}

struct Worked {
  double kappa, mu, e_n, angle;
  contact::ContactKind kind;
  contact::EndRule rule;
  double e_out, beta, sliding_fraction;
};

inline constexpr Worked kWorkedExamples[] = {
    {0.75, 0.5, 0.95, 30, contact::ContactKind::pair, contact::EndRule::overlap, 0.950000, 0.111439, 0.1626},
    {2.0 / 7, 0.1, 0.95, 30, contact::ContactKind::pair, contact::EndRule::overlap, 0.950000, 0.181839, 0.9737},
    {0.75, 10, 0.95, 10, contact::ContactKind::pair, contact::EndRule::overlap, 0.950000, -0.312922, 0.0026},
    {2.0 / 7, 0.5, 0.95, 60, contact::ContactKind::pair, contact::EndRule::overlap, 0.950000, 0.941505, 0.5903},
    {0.75, 0.5, 0.95, 50, contact::ContactKind::wall, contact::EndRule::overlap, 0.950000, 0.473535, 0.4883},
    {0.75, 0.5, 0.85, 30, contact::ContactKind::pair, contact::EndRule::force, 0.854558, 0.237206, 0.1702},
    {2.0 / 7, 0.5, 0.95, 80, contact::ContactKind::pair, contact::EndRule::overlap, 0.950000, -0.398045, 0.9954},
};

}  // namespace stickslip::collision::testing_data

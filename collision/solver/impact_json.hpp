#pragma once
// JSON form of an impact result (keys documented in README "impact output").
#include <nlohmann/json_fwd.hpp>

#include "collision/solver/impact.hpp"

namespace stickslip::collision {

nlohmann::json to_json(const ImpactSetup& s);
nlohmann::json to_json(const IntegratorSettings& s);
nlohmann::json to_json(const ImpactResult& r);

}  // namespace stickslip::collision

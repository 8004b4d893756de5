#pragma once
// From measured restitution against impact angle to LSD parameters (README "stickslip calibrate",
// docs/calibration.md): a weighted least-squares fit of κ, μ, γ_t/γ_n and e_n (any subset; the rest
// fixed) on the reference impact solver, after a global start on a grid over the bounds, with
// standard errors and correlations from the Jacobian at the optimum; Walton's three-parameter model
// (e_n, μ, β₀) fitted to the same data alongside; and the time step the fitted law needs in a DEM
// (dem_time_step.hpp).
//
// A plain function of plain data: calibrate(data, options) → CalibrationResult, to_json(result).
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "collision/calibration/dem_time_step.hpp"
#include "collision/solver/impact.hpp"
#include "collision/calibration/restitution_data.hpp"

namespace stickslip::collision {

enum class LsdParameter { kappa, mu, gamma_t_ratio, e_n };
inline constexpr std::array<LsdParameter, 4> kLsdParameters{LsdParameter::kappa, LsdParameter::mu,
                                                            LsdParameter::gamma_t_ratio, LsdParameter::e_n};
std::string_view to_string(LsdParameter p);
LsdParameter lsd_parameter_from_string(std::string_view s, const std::string& option);  // throws ParameterError

struct Bounds {
  double lower = 0.0, upper = 1.0;
};
// The physical ranges searched by default: κ ∈ [0.05, 2], μ ∈ [0, 2], γ_t/γ_n ∈ [0, 2], e_n ∈ [0.05, 1].
std::array<Bounds, 4> default_bounds();

struct CalibrationOptions {
  contact::ContactKind contact = contact::ContactKind::wall;
  contact::EndRule end_rule = contact::EndRule::overlap;
  std::vector<LsdParameter> fit;                    // fitted, in this order
  std::array<std::optional<double>, 4> fixed;       // by LsdParameter; γ_t/γ_n defaults to 0 when neither
  std::array<Bounds, 4> bounds = default_bounds();  // of the fitted parameters
  int grid_points = 400;     // global start: about this many grid points over the fitted parameters
  int max_local_fits = 8;    // local fits from the best discrete local minima of the grid
  bool global_start = true;  // false: one local fit from `start` (tests of the error estimate)
  std::array<double, 4> start{0.5, 0.5, 0.0, 0.9};
  bool walton = true;
  std::optional<DtSearchOptions> time_step;  // set: find the DEM step the fitted law needs
};

// Throws ParameterError: nothing to fit, a parameter both fitted and fixed (or fitted twice), a
// parameter neither fitted nor fixed (κ, μ, e_n), fixed values or bounds outside the physical
// ranges, lower ≥ upper, a fixed value outside its bounds, bounds on e_n that exclude the measured
// e_n, fewer measurements than fitted parameters + 1.
void validate(const RestitutionData& data, const CalibrationOptions& options);

// The model at one angle.
struct ModelPoint {
  double angle_deg = 0.0, e_n = 0.0, beta = 0.0, e_t = 0.0;
  Regime regime = Regime::sticking;
};
double model_value(const ModelPoint& p, Observable o);
// The LSD law on the reference solver at each angle.
std::vector<ModelPoint> lsd_model(const contact::LsdParameters& law, contact::ContactKind contact,
                                  const std::vector<double>& angles_deg);
// Walton's model: e_n constant, β = min(β₀, −1 + (7/2) μ (1 + e_n) cot γ) (sticking at β₀ below the
// angle where the sliding line meets it, gross sliding above).
struct WaltonParameters {
  double e_n = 0.9, mu = 0.2, beta0 = 0.4;
};
ModelPoint walton_model(const WaltonParameters& w, double angle_deg);

struct FitParameterValue {
  std::string name;
  double value = 0.0, stderr_ = 0.0;  // stderr NaN: not determined by the data (singular JᵀJ)
  bool at_bound = false;
};

struct FitSummary {
  std::vector<FitParameterValue> parameters;     // the fitted ones
  std::vector<std::vector<double>> correlation;  // between them
  double chi2 = 0.0;
  int dof = 0;
  double chi2_per_dof = 0.0;
  std::vector<double> rms_residual;  // per measured column, unweighted (model − data)
  std::vector<ModelPoint> model;     // at the data's angles
};

struct LocalMinimum {
  std::array<double, 4> values{};  // every LSD parameter (fixed ones included)
  double chi2 = 0.0;
  bool converged = false;
  bool at_bound = false;
  int iterations = 0;
};

struct WaltonFit {
  WaltonParameters parameters;
  std::vector<std::string> fixed;  // e_n is fixed (to the LSD's) when the data carry no e_n
  FitSummary summary;
};

// How the two fits compare over the points of each LSD regime.
struct RegimeComparison {
  Regime regime = Regime::sticking;
  int points = 0;
  double chi2_lsd = 0.0, chi2_walton = 0.0;
};

struct CalibrationResult {
  RestitutionData data;
  CalibrationOptions options;
  contact::LsdParameters law;  // the best fit (k_n, mass, diameter: the defaults)
  FitSummary lsd;
  bool errors_from_residuals = false;  // the data carry no errors: σ = 1, stderr scaled by √(χ²/dof)
  std::vector<LocalMinimum> minima;    // distinct local minima, best first
  std::optional<WaltonFit> walton;
  std::vector<RegimeComparison> comparison;
  std::optional<DtSearchResult> time_step;
  long impacts = 0;           // reference-solver impacts of the fits (the time step search excluded)
  double wall_seconds = 0.0;  // of the fits (grid, local fits, Walton), the time step search excluded
};

// progress(stage, done, total), if set, between two pieces of work ("grid" after each grid point,
// "local fits" after each fit, "time step" after each rung of the ladder), on the calling thread: an
// exception it throws stops the calibration (nothing is returned).
CalibrationResult calibrate(const RestitutionData& data, const CalibrationOptions& options,
                            const CalibrationProgress& progress = {});

// calibration.json's content (without provenance, which the caller adds).
nlohmann::json to_json(const CalibrationResult& r);
// The `law` block of a bed scene ({"law": {...}}): `stickslip bed --scene law.json` runs it.
nlohmann::json law_scene_json(const contact::LsdParameters& law);
// LAMMPS `pair_style gran/hooke/history` / `pair_coeff` (and the matching `fix wall/gran`) lines for
// the fitted law at stiffness k_n and mass m (law.k_n, law.mass, law.diameter).
std::vector<std::string> lammps_lines(const contact::LsdParameters& law);

}  // namespace stickslip::collision

#pragma once
// The options of `stickslip calibrate` as given, turned into the fit's inputs and into what the
// command writes (calibration.json, fit.csv, law.json, lammps.in): one function for the command line
// and the Python module, so both refuse the same inputs with the same words and give the same numbers.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "collision/calibration/calibration.hpp"
#include "common/provenance.hpp"

namespace stickslip::app {

struct CalibrateRequest {
  std::string data_file;                                          // --data; empty: `data` below
  std::optional<collision::RestitutionData> data;                 // the measurements given in memory (Python's arrays)
  std::string contact = "wall", end = "overlap";                  // --contact; --end overlap | force | both
  std::vector<std::string> fit;                                   // --fit: parameter names
  std::vector<std::pair<std::string, double>> fix;                // --fix NAME=VALUE
  std::vector<std::pair<std::string, collision::Bounds>> bounds;  // --bounds NAME=LOWER:UPPER
  double dt_tolerance = 0.01, max_steps_per_tc = 1e4, k_n = 1e8, mass = 1.0, diameter = 1.0;
  int grid = 400, starts = 8;
};

// The data and one set of fit options per end rule, all checked: throws ParameterError naming the
// first bad option (the CLI's names: --data, --fit, --fix NAME, --bounds NAME lower, --end, --kn, ...).
struct CalibrationPlan {
  collision::RestitutionData data;
  std::vector<collision::CalibrationOptions> per_rule;
};
CalibrationPlan plan_of(const CalibrateRequest& r);

// The fitted law and Walton's model every 0.25° from 0.25° to 89.75° (fit.csv's rows).
struct FitCurve {
  std::vector<collision::ModelPoint> lsd, walton;  // walton empty when not fitted
};
FitCurve fit_curve(const collision::CalibrationResult& r);

// What `stickslip calibrate` writes, as text and JSON.
struct CalibrationOutput {
  collision::CalibrationResult result;  // the chosen end rule's fit, with k_n, mass, diameter and its time step
  nlohmann::json calibration;           // calibration.json
  nlohmann::json law;                   // law.json
  FitCurve curve;                       // fit.csv's rows
  std::string fit_csv, lammps;          // fit.csv, lammps.in
};

// Every end rule fitted, the one of lowest chi² kept, its DEM time step found; `progress` as
// collision::calibrate's. `inv` is recorded in every output with the data file as given.
CalibrationOutput run_calibration(const CalibrateRequest& r, const CalibrationPlan& plan, const Provenance& inv,
                                  const collision::CalibrationProgress& progress = {});

}  // namespace stickslip::app

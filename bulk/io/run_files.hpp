#pragma once
// The files of a finished run, one writer each (bulk/README.md "Outputs"). A run's data flows
// RunRecord → RunStatistics (statistics_of) → the writers, each of which only formats: the text of
// one file from the statistics, the record and the '#' header every CSV starts with.
#include <string>
#include <vector>

#include "bulk/io/output.hpp"
#include "collision/tables/beta_table.hpp"

namespace stickslip::bulk {

// What the files report of a run, computed once from its record.
struct RunStatistics {
  double sample_interval = 0.0;  // as taken (RunRecord::sample_interval, or the scene's)
  double median_beta = 0.0;      // of the recorded binary pair contacts (NaN: none)
  BedStatistics bed;             // profiles, K, T_o, block errors
  ContactStatistics contacts;    // quartiles and regime fractions of the recorded contacts
};
RunStatistics statistics_of(const RunRecord& run);

// The "# key: value" lines every CSV of the run starts with: code version, command, engine,
// integrator, t_c, dt, N, U_0, normalisation, the scene.
std::string csv_header(const RunRecord& run, const RunInfo& info);

// profiles.csv: one row per bin of z up to the last populated one.
std::string profiles_csv(const std::string& header, const BedStatistics& st);

// contacts.csv: one row per recorded contact (ContactLog::records).
std::string contacts_csv(const std::string& header, const ContactLog& log);

// beta_table.csv: the rows of collision::beta_table_rows of the engine's map integrators.
std::string beta_table_csv(const std::string& header, const EngineDescription& engine,
                           const std::vector<collision::BetaTableRow>& rows);

// summary.json (with its final newline).
std::string summary_json(const RunRecord& run, const RunInfo& info, const RunStatistics& stats);

}  // namespace stickslip::bulk

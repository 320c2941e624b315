#pragma once
// Every scalar a run reports, declared once: its key in summary.json, its column in sweep.csv, and the
// number it stores. summary.json, sweep.csv and the MPI pack of a sweep's results are all written from this
// list, so a new observable is one entry here (plus where it is measured, in run.cpp).
#include <string>
#include <utility>
#include <vector>

#include "core/run.hpp"

namespace shaker {

// T_H / T_V (0 when T_V is 0), the anisotropy every report quotes.
inline double temperature_ratio(const RunSummary& r) {
  return r.T_V.value > 0 ? r.T_H.value / r.T_V.value : 0.0;
}

// Each collapse remedy's share of the collisions it could touch, by NAME (the diagnostics named
// remedy_NAME_fraction).
std::vector<std::pair<std::string, double>> remedy_fractions(const Measures& diagnostics);

// One line per collapse remedy that touched more than 1% of the events it could: above that the result
// depends on the remedy, not only on the collision law.
std::vector<std::string> remedy_warnings(const Measures& diagnostics);

// The rates a run reports, each a work counter over wall time: particle-steps/s (soft), events/s and
// collisions/s (event-driven: pair collisions and plate impacts, the physics, apart from the bookkeeping
// events such as cell crossings). Only those whose counter the backend has.
struct WorkRate {
  const char* counter;  // in Counters
  const char* unit;     // as printed, per second
  const char* json;     // key in summary.json's "speed"
};
const std::vector<WorkRate>& work_rates();
// The rates of a finished run: each counter's work in the run over the wall time. A run on a backend that had
// run before (a ramp's later windows) carries the counter's earlier total as COUNTER_before_run.
std::vector<std::pair<WorkRate, double>> measured_rates(const Counters& counters, double wall_seconds);

struct RunField {
  const char* json;  // key in summary.json, or nullptr
  const char* csv;   // column of sweep.csv, or nullptr
  double (*value)(const RunSummary&);
  // The stored number behind the field, or nullptr when it is derived from others (not packed).
  double* (*storage)(RunSummary&);
};

// In sweep.csv's column order; fields with no column follow.
const std::vector<RunField>& run_fields();

// sweep.csv: Gamma (the point's), then every field with a column.
std::string sweep_csv_header();
std::string sweep_csv_row(double gamma, const RunSummary& r);

// A run's summary bit for bit (every stored field, the histograms, counters, diagnostics and law): the MPI
// pack of a sweep's results and the sweep's checkpoint.
void put_run_summary(ArchiveWriter& archive, const RunSummary& summary);
void get_run_summary(ArchiveReader& archive, RunSummary& summary);

}  // namespace shaker

#pragma once
// Gathering a sweep's results: one row per (run, evaluation) from the files each job left
// (job.json, vo/run.json, vo/frames.csv, eval_<name>.json), and means/medians over the seeds
// and trajectories of each (scenario, lighting, camera set, evaluation) group.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/runner/sweep.hpp"

namespace mcvo::runner {

// A table of text cells; numbers are formatted when the table is built.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  // -1 if absent
};

std::string to_csv(const Table& t);
// RFC-4180-ish: commas, quotes doubled inside quoted cells; throws InputError on ragged rows.
Table read_csv(const std::filesystem::path& path);

// Identifying columns of a result row, in CSV order.
extern const std::vector<std::string> kKeyColumns;
// Numeric columns of a result row: the eval JSON keys, then run.json and job.json figures.
extern const std::vector<std::string> kMetricColumns;
// Group keys the aggregate keeps (trajectory and seed are averaged over).
extern const std::vector<std::string> kGroupColumns;
// Metrics whose aggregate carries a 95 % Student-t interval over the group's runs
// (<metric>_ci95: half-width, <metric>_n: runs with a value; experiments/runner/stats.hpp).
extern const std::vector<std::string> kIntervalColumns;

struct ResultRow {
  std::map<std::string, std::string> keys;  // every kKeyColumns entry
  std::map<std::string, double> values;     // every kMetricColumns entry, NaN when unknown
  bool ok() const;                          // status == "ok"
};

// Reads one run folder (job.json, vo/, eval_<eval>.json). Missing files give NaN values;
// status is "ok", "failed:<step>" or "missing".
ResultRow read_run(const std::filesystem::path& run_dir, const std::string& eval_name);

// One row per run and evaluation of the grid, in grid order; blocked or missing runs included.
std::vector<ResultRow> collect_rows(const SweepSpec& spec, const SweepGrid& grid, const SweepLayout& layout);

Table rows_table(const std::vector<ResultRow>& rows);

// Groups rows by kGroupColumns (in order of first appearance). Per group: n_runs, n_failed,
// n_seeds (distinct seeds), the mean of every metric over runs that have it, for
// kIntervalColumns the half-width of the 95 % Student-t interval of that mean and the number of
// runs behind it, medians of the drift metrics, and binary (the source every row was made from,
// or "mixed"). success_rate counts a failed run as 0 (the VO produced nothing usable); the other
// metrics are over the runs that finished.
Table aggregate(const std::vector<ResultRow>& rows);

// Number formatting used in every table: %.4g, NaN as "".
std::string format_value(double v);

// Mean of a numeric column of a CSV table (NaN if absent or empty).
double column_mean(const Table& t, const std::string& column);

}  // namespace mcvo::runner

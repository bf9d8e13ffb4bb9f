#pragma once
// Jobs that finish completely or leave nothing behind, run in parallel with dependencies.
//
// A job is a folder plus the commands that fill it. The commands write into a staging folder
// `<dir>.tmp-<pid>-<n>` beside the final one; when the last command returns, job.json (what ran,
// exit codes, times, peak memory) is written into it and the folder is renamed to `<dir>`.
// A folder `<dir>` holding a job.json is therefore a finished job, and a rerun skips it; a
// killed run leaves only a staging folder of a dead process, which the next run removes.
// A finished job is reused only when both its recorded command lines (the sweep file may have
// changed) and the identity of the binary that ran them (core/build_info.hpp: a rebuilt mcvo
// may give other figures) equal the current ones; otherwise it is redone.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/build_info.hpp"

namespace mcvo::runner {

// One step of a job. The token "{out}" inside any argument is replaced by the job's staging
// folder (in job.json it is recorded as the final folder, where the files end up).
struct Command {
  std::string name;               // "render", "run", "eval", ...
  std::vector<std::string> argv;  // argv[0] is an executable path
};

struct Job {
  std::string id;                 // unique; shown in progress lines
  std::filesystem::path dir;      // final folder
  std::vector<std::string> deps;  // ids of jobs that must have finished ok first
  std::vector<Command> commands;  // run in order; the first failure ends the job
};

struct StepRecord {
  std::string name;
  std::string command;  // quoted command line
  int exit_code = 0;
  double wall_s = 0.0;
  double peak_rss_mb = 0.0;
};

// Contents of <dir>/job.json.
struct JobRecord {
  std::string id;
  std::string status;          // "ok" | "failed"
  std::string failed_command;  // name of the failing step, "" if ok
  std::vector<StepRecord> steps;
  std::vector<std::string> commands;  // every planned command line (a changed plan redoes the job)
  double wall_s = 0.0;
  std::string binary_id;    // BuildInfo::id() of the binary that ran the commands ("" = not recorded)
  std::string binary_json;  // its whole "binary" object, as JSON text
};

// The record of a finished job, or nothing if <dir> or its job.json is missing or unreadable.
std::optional<JobRecord> read_job_record(const std::filesystem::path& dir);

struct JobOutcome {
  std::string id;
  std::string status;    // "ok" | "failed" | "blocked" (a dependency failed)
  bool reused = false;   // finished by an earlier invocation, not run now
  // A finished job that was redone because another binary (or an unrecorded one) had made it.
  bool redone_other_binary = false;
  JobRecord record;      // empty for blocked jobs
};

struct RunnerOptions {
  int jobs = 1;               // jobs running at the same time
  bool retry_failed = false;  // rerun jobs whose folder records a failure
  // Identity of the executable the commands run (recorded in job.json "binary"; a finished job
  // recorded by another binary is redone). Default: this process's own binary.
  std::string binary_id = build_info().id();
  std::string binary_json;    // the whole "binary" object as JSON text; "" = {"id": binary_id}
  std::ostream* progress = nullptr;  // one line per job start/finish; nullptr = silent
  std::string check() const;
};

// Runs every job not already finished. Throws std::invalid_argument for duplicate ids,
// unknown or cyclic dependencies.
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options);

// Removes staging folders `<dir>.tmp-<pid>-*` beside dir left by processes that no longer run.
// Returns how many were removed.
int remove_stale_staging(const std::filesystem::path& dir);

// The command lines of a job as recorded in job.json ("{out}" replaced by the final folder).
std::vector<std::string> planned_commands(const Job& job);

// The staging folder name for dir in this process (exposed for tests).
std::filesystem::path staging_path(const std::filesystem::path& dir, int serial);

}  // namespace mcvo::runner

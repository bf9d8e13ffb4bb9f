#include "experiments/runner/job_queue.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/runner/process.hpp"

namespace fs = std::filesystem;

namespace mcvo::runner {
namespace {

constexpr const char* kRecordName = "job.json";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

nlohmann::json to_json(const JobRecord& r) {
  nlohmann::json j;
  j["id"] = r.id;
  j["status"] = r.status;
  j["failed_command"] = r.failed_command;
  j["wall_s"] = r.wall_s;
  j["commands"] = r.commands;
  nlohmann::json binary = nlohmann::json::object();
  if (!r.binary_json.empty()) binary = nlohmann::json::parse(r.binary_json, nullptr, /*allow_exceptions=*/false);
  if (!binary.is_object()) binary = nlohmann::json::object();
  binary["id"] = r.binary_id;
  j["binary"] = binary;
  j["steps"] = nlohmann::json::array();
  for (const auto& s : r.steps) {
    j["steps"].push_back({{"name", s.name}, {"command", s.command}, {"exit_code", s.exit_code},
                          {"wall_s", s.wall_s}, {"peak_rss_mb", s.peak_rss_mb}});
  }
  return j;
}

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// Runs one job's commands in a fresh staging folder and renames it into place.
JobRecord execute(const Job& job, int serial, const RunnerOptions& options) {
  const fs::path staging = staging_path(job.dir, serial);
  register_temporary(staging);  // removed if the runner gets SIGINT/SIGTERM
  fs::remove_all(staging);
  fs::create_directories(staging);
  const fs::path log = staging / "log.txt";
  JobRecord rec;
  rec.id = job.id;
  rec.status = "ok";
  rec.commands = planned_commands(job);
  rec.binary_id = options.binary_id;
  rec.binary_json = options.binary_json;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& cmd : job.commands) {
    std::vector<std::string> argv, shown;
    for (const auto& a : cmd.argv) {
      argv.push_back(replace_all(a, "{out}", staging.string()));
      shown.push_back(replace_all(a, "{out}", job.dir.string()));
    }
    {
      std::ofstream l(log, std::ios::app);
      l << "$ " << quote_command(shown) << "\n";
    }
    StepRecord step;
    step.name = cmd.name;
    step.command = quote_command(shown);
    ProcessResult pr;
    try {
      pr = run_process(argv, log);
    } catch (const std::exception& e) {
      std::ofstream l(log, std::ios::app);
      l << "runner: " << e.what() << "\n";
      pr.exit_code = 127;
    }
    step.exit_code = pr.exit_code;
    step.wall_s = pr.wall_s;
    step.peak_rss_mb = pr.peak_rss_mb;
    rec.steps.push_back(step);
    if (!pr.ok()) {
      rec.status = "failed";
      rec.failed_command = cmd.name;
      break;
    }
  }
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_file_atomic(staging / kRecordName, to_json(rec).dump(2) + "\n");
  // A previous (failed) result at the final path is replaced only now.
  if (fs::exists(job.dir)) fs::remove_all(job.dir);
  fs::create_directories(job.dir.parent_path());
  rename_temporary(staging, job.dir);
  return rec;
}

}  // namespace

std::string RunnerOptions::check() const {
  if (jobs < 1 || jobs > 256) return "jobs must be in [1, 256], got " + std::to_string(jobs);
  return "";
}

std::vector<std::string> planned_commands(const Job& job) {
  std::vector<std::string> out;
  for (const auto& cmd : job.commands) {
    std::vector<std::string> shown;
    for (const auto& a : cmd.argv) shown.push_back(replace_all(a, "{out}", job.dir.string()));
    out.push_back(quote_command(shown));
  }
  return out;
}

fs::path staging_path(const fs::path& dir, int serial) {
  return dir.parent_path() /
         (dir.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(serial));
}

std::optional<JobRecord> read_job_record(const fs::path& dir) {
  std::ifstream f(dir / kRecordName);
  if (!f) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(f);
    JobRecord r;
    r.id = j.at("id").get<std::string>();
    r.status = j.at("status").get<std::string>();
    r.failed_command = j.value("failed_command", "");
    r.wall_s = j.value("wall_s", 0.0);
    if (j.contains("commands")) r.commands = j.at("commands").get<std::vector<std::string>>();
    if (j.contains("binary") && j["binary"].is_object()) {
      r.binary_json = j["binary"].dump();
      if (j["binary"].contains("id") && j["binary"]["id"].is_string()) r.binary_id = j["binary"]["id"].get<std::string>();
    }
    for (const auto& s : j.at("steps")) {
      StepRecord step;
      step.name = s.at("name").get<std::string>();
      step.command = s.value("command", "");
      step.exit_code = s.at("exit_code").get<int>();
      step.wall_s = s.value("wall_s", 0.0);
      step.peak_rss_mb = s.value("peak_rss_mb", 0.0);
      r.steps.push_back(step);
    }
    if (r.status != "ok" && r.status != "failed") return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

int remove_stale_staging(const fs::path& dir) {
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  if (!fs::is_directory(parent)) return 0;
  const std::string prefix = dir.filename().string() + ".tmp-";
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // <pid>-<serial>
    const size_t dash = rest.find('-');
    if (dash == std::string::npos) continue;
    long pid = 0;
    try {
      pid = std::stol(rest.substr(0, dash));
    } catch (const std::exception&) {
      continue;
    }
    if (pid == ::getpid() || process_alive(pid)) continue;
    fs::remove_all(entry.path());
    ++removed;
  }
  return removed;
}

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options) {
  if (const auto err = options.check(); !err.empty()) throw std::invalid_argument(err);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (!index.emplace(jobs[i].id, i).second) throw std::invalid_argument("duplicate job id " + jobs[i].id);
  }
  for (const auto& j : jobs) {
    for (const auto& d : j.deps) {
      if (!index.count(d)) throw std::invalid_argument("job " + j.id + " depends on unknown job " + d);
    }
  }
  // Cycle check by depth-first search.
  {
    std::vector<int> mark(jobs.size(), 0);
    std::function<void(size_t)> visit = [&](size_t i) {
      if (mark[i] == 2) return;
      if (mark[i] == 1) throw std::invalid_argument("dependency cycle through job " + jobs[i].id);
      mark[i] = 1;
      for (const auto& d : jobs[i].deps) visit(index.at(d));
      mark[i] = 2;
    };
    for (size_t i = 0; i < jobs.size(); ++i) visit(i);
  }

  enum class State { kPending, kRunning, kFinished };
  std::vector<State> state(jobs.size(), State::kPending);
  std::vector<JobOutcome> outcome(jobs.size());
  int to_run = 0;
  for (size_t i = 0; i < jobs.size(); ++i) {
    outcome[i].id = jobs[i].id;
    remove_stale_staging(jobs[i].dir);
    const auto rec = read_job_record(jobs[i].dir);
    // A job replaces its folder when it runs: never one that no job made (no job.json).
    std::error_code ec;
    const fs::path& dir = jobs[i].dir;
    if (!rec && fs::exists(fs::symlink_status(dir, ec)) && !fs::exists(dir / kRecordName, ec) &&
        !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec)))
      throw InputError(dir.string(), 0, "",
                       "exists and is not a job folder (no " + std::string(kRecordName) +
                           "): mcvo never deletes what it did not create; move it away or choose another --work");
    const bool same_plan = rec && rec->id == jobs[i].id && rec->commands == planned_commands(jobs[i]);
    if (same_plan && rec->binary_id != options.binary_id) outcome[i].redone_other_binary = true;
    // An unknown binary (a record without identity, an executable that cannot tell) matches none.
    const bool same_binary = rec && !rec->binary_id.empty() && rec->binary_id == options.binary_id;
    if (same_plan && same_binary && (rec->status == "ok" || !options.retry_failed)) {
      state[i] = State::kFinished;
      outcome[i].status = rec->status;
      outcome[i].reused = true;
      outcome[i].record = *rec;
    } else {
      ++to_run;
    }
  }
  std::mutex mu;
  std::condition_variable cv;
  int started = 0, finished = 0;
  const int reused = static_cast<int>(jobs.size()) - to_run;
  int other_binary = 0;
  for (const auto& o : outcome) other_binary += o.redone_other_binary ? 1 : 0;
  auto say = [&](const std::string& line) {
    if (options.progress) *options.progress << line << std::endl;
  };
  if (options.progress) {
    std::ostringstream s;
    s << "runner: " << jobs.size() << " jobs, " << reused << " already finished by this binary, " << to_run
      << " to run on " << options.jobs << " worker(s)";
    if (other_binary > 0) s << " (" << other_binary << " of them finished by another binary: redone)";
    say(s.str());
  }
  const int width = static_cast<int>(std::to_string(to_run).size());
  auto counter = [&](int k) {
    std::ostringstream s;
    s << "[" << std::setw(width) << k << "/" << to_run << "]";
    return s.str();
  };

  auto worker = [&](int worker_id) {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      // Pick the first pending job whose dependencies are settled.
      int pick = -1;
      bool any_pending = false;
      for (size_t i = 0; i < jobs.size(); ++i) {
        if (state[i] != State::kPending) continue;
        any_pending = true;
        bool ready = true, blocked = false;
        for (const auto& d : jobs[i].deps) {
          const size_t k = index.at(d);
          if (state[k] != State::kFinished) ready = false;
          else if (outcome[k].status != "ok") blocked = true;
        }
        if (blocked) {
          state[i] = State::kFinished;
          outcome[i].status = "blocked";
          ++finished;
          say(counter(finished) + " blocked " + jobs[i].id + " (a job it needs failed)");
          cv.notify_all();
          pick = -2;  // rescan: blocking may cascade
          break;
        }
        if (ready) {
          pick = static_cast<int>(i);
          break;
        }
      }
      if (pick == -2) continue;
      if (pick < 0) {
        if (!any_pending) return;
        cv.wait(lock);
        continue;
      }
      state[pick] = State::kRunning;
      ++started;
      say(counter(started) + " start   " + jobs[pick].id);
      const int serial = worker_id * 1000000 + started;
      lock.unlock();
      JobRecord rec;
      try {
        rec = execute(jobs[pick], serial, options);
      } catch (const std::exception& e) {
        rec.id = jobs[pick].id;
        rec.status = "failed";
        rec.failed_command = std::string("runner: ") + e.what();
      }
      lock.lock();
      state[pick] = State::kFinished;
      outcome[pick].status = rec.status;
      outcome[pick].record = rec;
      ++finished;
      std::ostringstream s;
      s << counter(finished) << (rec.status == "ok" ? " done    " : " FAILED  ") << jobs[pick].id << " ("
        << std::fixed << std::setprecision(1) << rec.wall_s << " s)";
      if (rec.status != "ok") {
        s << ": step '" << rec.failed_command << "'";
        if (!rec.steps.empty()) s << " exit " << rec.steps.back().exit_code;
        s << ", log " << (jobs[pick].dir / "log.txt").string();
      }
      say(s.str());
      cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < options.jobs; ++w) threads.emplace_back(worker, w);
  for (auto& t : threads) t.join();
  return outcome;
}

}  // namespace mcvo::runner

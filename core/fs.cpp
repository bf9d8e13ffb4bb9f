#include "core/fs.hpp"

#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/error.hpp"

namespace mcvo {
namespace fs = std::filesystem;

namespace {

std::string unique_suffix() {
  static std::atomic<int> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// ---- staging paths removed on SIGINT/SIGTERM -------------------------------------------------
// The signal thread holds the lock while it removes, so no staging path is registered, renamed
// into place or unregistered meanwhile.
struct StagingRegistry {
  std::mutex mutex;
  std::set<std::string> paths;
};
StagingRegistry& registry() {
  static auto* r = new StagingRegistry;  // never destroyed: the signal thread may outlive main()
  return *r;
}
void register_staging(const fs::path& p) {
  std::lock_guard<std::mutex> lock(registry().mutex);
  registry().paths.insert(p.string());
}
void unregister_staging(const fs::path& p) {
  std::lock_guard<std::mutex> lock(registry().mutex);
  registry().paths.erase(p.string());
}

// The signals that end the process with a cleanup; one ignored by whoever started us (nohup's
// SIGHUP, SIGINT for a background job) stays ignored.
sigset_t cleanup_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    if (::sigaction(sig, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaddset(&set, sig);
  }
  return set;
}

std::atomic<bool> g_cleaning_up{false};

[[noreturn]] void clean_up_and_exit(int sig) {
  g_cleaning_up = true;
  registry().mutex.lock();  // held until _exit
  // Other threads keep running until then: one may be between two files and recreate a folder
  // (create_directories) before it blocks on the lock at its next file. So remove, give them a
  // moment to reach the lock, remove again.
  for (int pass = 0; pass < 3; ++pass) {
    if (pass > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const std::string& p : registry().paths) {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  }
  const std::string msg = std::string("mcvo: interrupted by ") + (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP") +
                          "; partial outputs removed\n";
  [[maybe_unused]] auto n = ::write(STDERR_FILENO, msg.data(), msg.size());
  ::_exit(128 + sig);
}

// ---- path relations ---------------------------------------------------------------------------
fs::path normal_absolute(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) return p.lexically_normal();
  fs::path canon = fs::weakly_canonical(abs, ec);
  if (ec) return abs.lexically_normal();
  // weakly_canonical keeps a trailing separator ("out/"): drop it so that comparisons hold.
  if (canon.filename().empty() && canon.has_relative_path()) canon = canon.parent_path();
  return canon;
}

// True when p is dir or lies inside it (both normal and absolute).
bool within(const fs::path& p, const fs::path& dir) {
  auto pi = p.begin();
  for (auto di = dir.begin(); di != dir.end(); ++di) {
    if (di->empty()) continue;  // a trailing separator names no element
    if (pi == p.end() || *pi != *di) return false;
    ++pi;
  }
  return true;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

[[noreturn]] void refuse(const fs::path& given, const OutputRules& r, const std::string& why) {
  throw InputError(given.string(), 0, r.flag, why);
}

// The path as written, without trailing separators ("out/" -> "out").
fs::path strip_trailing_separators(fs::path p) {
  while (p.filename().empty() && p.has_relative_path()) p = p.parent_path();
  return p;
}

// Refuses unless entries can be created in dir's nearest existing ancestor: it must be a folder
// and a probe folder must be creatable (permissions alone say nothing for root or /proc).
void require_creatable_in(const fs::path& dir, const fs::path& given, const OutputRules& r) {
  fs::path a = dir.empty() ? fs::path(".") : dir;
  std::error_code ec;
  while (!fs::exists(fs::symlink_status(a, ec)) && a.has_relative_path()) a = a.parent_path();
  if (!fs::is_directory(a, ec)) refuse(given, r, "cannot be created: '" + a.string() + "' is not a folder");
  const fs::path probe = a / (".mcvo-probe-" + unique_suffix());
  if (::mkdir(probe.c_str(), 0700) != 0) {
    refuse(given, r, "cannot be created: nothing can be written in '" + a.string() + "' (" + std::strerror(errno) + ")");
  }
  ::rmdir(probe.c_str());
}

// Refusals shared by folders and files: names that are not a new entry, and the inputs.
void check_against_inputs(const fs::path& abs, const fs::path& given, const OutputRules& r, bool replaces_folder) {
  for (const fs::path& in : r.inputs) {
    if (in.empty()) continue;
    const fs::path in_abs = normal_absolute(in);
    std::error_code ec;
    if (abs == in_abs || same_file(abs, in_abs))
      refuse(given, r, "is one of the command's inputs ('" + in.string() + "'); give a new path for the output");
    if (within(abs, in_abs) && fs::is_directory(in_abs, ec))
      refuse(given, r, "lies inside the input folder '" + in.string() + "'; a command never writes into its inputs");
    if (replaces_folder && within(in_abs, abs))
      refuse(given, r, "holds the input '" + in.string() + "', which replacing the folder would delete");
  }
}

// ".NAME.partial-<pid>-<n>": the hidden staging name beside a final folder (built by appending:
// "." + string trips a false -Wrestrict of GCC 12).
std::string partial_name(const fs::path& final_path) {
  std::string name = ".";
  name += final_path.filename().string();
  name += ".partial-";
  name += unique_suffix();
  return name;
}

bool has_legacy_file(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& n : names)
    if (fs::exists(dir / n, ec)) return true;
  return false;
}

}  // namespace

void write_file_atomic(const fs::path& path, const std::string& content) {
  // Registered first: once the signal thread cleans up, this blocks before recreating a folder.
  const fs::path tmp = path.string() + ".tmp-" + unique_suffix();
  register_staging(tmp);
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) {
      unregister_staging(tmp);
      throw std::runtime_error("cannot write " + tmp.string());
    }
    f << content;
    f.flush();
    if (!f) {
      unregister_staging(tmp);
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("write failed: " + tmp.string());
    }
  }
  std::lock_guard<std::mutex> lock(registry().mutex);
  registry().paths.erase(tmp.string());
  fs::rename(tmp, path);
}

void mark_output(const fs::path& dir, const std::string& command) {
  write_file_atomic(dir / kOutputMarker, "mcvo " + command + "\n");
}

std::optional<std::string> output_marker(const fs::path& dir) {
  std::ifstream f(dir / kOutputMarker);
  std::string word, command;
  if (!(f >> word >> command) || word != "mcvo") return std::nullopt;
  return command;
}

void check_output_dir(const fs::path& path, const OutputRules& r) {
  if (path.empty()) refuse(path, r, "an output folder name (got an empty path)");
  const fs::path given = strip_trailing_separators(path);
  const fs::path lexical = given.lexically_normal();
  const std::string name = strip_trailing_separators(lexical).filename().string();
  if (name.empty() || name == "." || name == "..")
    refuse(path, r, "names '.', '..' or '/', not a new folder; give the output folder a name");
  const bool replace = r.use == OutputUse::kReplace;
  const fs::path abs = normal_absolute(given);
  std::error_code ec;
  if (replace && within(normal_absolute(fs::current_path(ec)), abs))
    refuse(path, r, "is the current folder or one of its parents; it cannot be replaced");
  check_against_inputs(abs, path, r, replace);
  remove_stale_staging(abs);

  const fs::file_status st = fs::symlink_status(given, ec);
  if (fs::exists(st)) {
    if (replace && fs::is_symlink(st))
      refuse(path, r, "is a symbolic link; name the folder itself or a new path");
    if (!fs::is_directory(abs, ec))
      refuse(path, r, "exists and is not a folder; mcvo " + r.command + " writes a folder here: give a new path");
    const bool empty = fs::is_empty(abs, ec);
    const std::optional<std::string> marker = output_marker(abs);
    if (!empty) {
      if (marker && *marker != r.command)
        refuse(path, r, "holds the output of `mcvo " + *marker + "`, not of `mcvo " + r.command + "`; give another path");
      if (replace && !marker)
        refuse(path, r, "exists and was not made by `mcvo " + r.command + "` (no " + kOutputMarker +
                            " marker): mcvo never deletes what it did not create; give a new path");
      if (replace && !r.force)
        refuse(path, r, "holds an earlier `mcvo " + r.command + "` output; pass --force to replace it");
      if (!replace && !marker && !r.force && !has_legacy_file(abs, r.legacy_files))
        refuse(path, r, "exists and is not an output of `mcvo " + r.command + "` (no " + kOutputMarker +
                            " marker); give a new path, or pass --force to write into it");
    }
    require_creatable_in(replace ? abs.parent_path() : abs, path, r);
    return;
  }
  require_creatable_in(abs.parent_path(), path, r);
}

void check_output_file(const fs::path& path, const OutputRules& r) {
  if (path.empty()) refuse(path, r, "an output file name (got an empty path)");
  const std::string text = path.string();
  const std::string name = path.lexically_normal().filename().string();
  if (text.back() == '/' || name.empty() || name == "." || name == "..")
    refuse(path, r, "names a folder, not a file; give a file name");
  const fs::path abs = normal_absolute(path);
  check_against_inputs(abs, path, r, false);
  std::error_code ec;
  const fs::path parent = abs.parent_path();
  if (fs::is_directory(parent, ec)) remove_stale_staging(abs);
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(abs, ec)) refuse(path, r, "is a folder; give a file name");
    if (!fs::is_regular_file(abs, ec)) refuse(path, r, "exists and is not a regular file");
    if (!r.force)
      refuse(path, r, "exists; pass --force to overwrite it (a file carries no marker, so mcvo cannot tell "
                      "its own earlier output from another file)");
  }
  require_creatable_in(parent, path, r);
}

void check_distinct_outputs(const std::vector<std::pair<std::string, fs::path>>& flag_paths) {
  for (size_t i = 0; i < flag_paths.size(); ++i) {
    if (flag_paths[i].second.empty()) continue;
    const fs::path a = normal_absolute(flag_paths[i].second);
    for (size_t k = i + 1; k < flag_paths.size(); ++k) {
      if (flag_paths[k].second.empty()) continue;
      const fs::path b = normal_absolute(flag_paths[k].second);
      if (within(a, b) || within(b, a))
        throw InputError(flag_paths[k].second.string(), 0, flag_paths[k].first,
                         "is the same path as, or lies inside or around, " + flag_paths[i].first + " '" +
                             flag_paths[i].second.string() + "'; give each output its own path");
    }
  }
}

int remove_stale_staging(const fs::path& path) {
  const fs::path target = strip_trailing_separators(path);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string name = target.filename().string();
  std::error_code ec;
  if (name.empty() || !fs::is_directory(parent, ec)) return 0;
  const std::string folder_prefix = "." + name + ".partial-", file_prefix = name + ".tmp-";
  int removed = 0;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    std::string rest;  // "<pid>-<n>"
    if (entry.rfind(folder_prefix, 0) == 0) rest = entry.substr(folder_prefix.size());
    else if (entry.rfind(file_prefix, 0) == 0) rest = entry.substr(file_prefix.size());
    else continue;
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos) continue;
    if (rest.find_first_not_of("0123456789-") != std::string::npos) continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;  // still running
    std::error_code rm;
    fs::remove_all(it->path(), rm);
    if (!rm) ++removed;
  }
  return removed;
}

void register_temporary(const fs::path& path) { register_staging(path); }
void unregister_temporary(const fs::path& path) { unregister_staging(path); }
void rename_temporary(const fs::path& from, const fs::path& to) {
  std::lock_guard<std::mutex> lock(registry().mutex);
  fs::rename(from, to);
  registry().paths.erase(from.string());
}

void install_signal_cleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    const sigset_t set = cleanup_signals();
    ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int sig = 0;
      while (::sigwait(&set, &sig) != 0) {
      }
      clean_up_and_exit(sig);
    }).detach();
  });
}

void wait_for_signal_cleanup() {
  if (!g_cleaning_up) return;
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

int run_shell(const std::string& command) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    unblock_cleanup_signals();
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

void unblock_cleanup_signals() {
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
}

StagedDirectory::StagedDirectory(fs::path final_path, std::string command)
    : final_(strip_trailing_separators(std::move(final_path))), command_(std::move(command)) {
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  fs::create_directories(parent);
  remove_stale_staging(final_);
  staging_ = parent / partial_name(final_);
  register_staging(staging_);
  fs::remove_all(staging_);
  fs::create_directories(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
    unregister_staging(staging_);
  }
}

void StagedDirectory::commit() {
  if (committed_) return;
  if (!command_.empty()) {
    // The callers checked the path before the work; re-check what is there now, so that a folder
    // that appeared meanwhile and is not this command's output is never replaced.
    std::error_code ec;
    if (fs::exists(fs::symlink_status(final_, ec)) && !(fs::is_directory(final_, ec) && fs::is_empty(final_, ec)) &&
        output_marker(final_) != command_)
      throw InputError(final_.string(), 0, "", "appeared while `mcvo " + command_ +
                                                   "` ran and is not its output; the result stays unpublished");
    mark_output(staging_, command_);
  }
  std::lock_guard<std::mutex> lock(registry().mutex);  // not while the signal thread removes
  std::error_code ec;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    // Move the old folder aside first so that the final path is never half old, half new.
    const fs::path old = final_.parent_path() / partial_name(final_);
    fs::rename(final_, old);
    fs::rename(staging_, final_);
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, final_);
  }
  registry().paths.erase(staging_.string());
  committed_ = true;
}

}  // namespace mcvo

#pragma once
// Files and folders that appear complete or not at all, and the one rule every command applies
// to its output paths before it starts any work (docs/experiments.md, "Outputs and --force"):
// a command never deletes or overwrites what it did not create, and never writes over or inside
// one of its own inputs.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mcvo {

// Writes content to path.tmp-<pid>-<n> and renames it over path.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// The file a command writes into every output folder it makes; holds "mcvo <command>".
inline constexpr const char* kOutputMarker = ".mcvo-output";

// Writes dir/.mcvo-output naming the command.
void mark_output(const std::filesystem::path& dir, const std::string& command);
// The command named by dir/.mcvo-output, or nothing without a readable marker.
std::optional<std::string> output_marker(const std::filesystem::path& dir);

// How a command uses its output folder.
enum class OutputUse {
  kReplace,  // builds the folder anew and renames it over the path (mcvo run, mcvo render)
  kUpdate,   // writes its own files into the folder and leaves the rest (sweep, demo, eval --plots)
};

struct OutputRules {
  std::string flag;     // the option that named the path, e.g. "--out" (named in errors)
  std::string command;  // e.g. "render": written to and compared with the marker
  std::vector<std::filesystem::path> inputs;  // files and folders the command reads ("" skipped)
  bool force = false;   // --force: replace (kReplace) or write into (kUpdate) a previous output
  OutputUse use = OutputUse::kReplace;
  // kUpdate: a folder without a marker that holds one of these names counts as an earlier output
  // of the command (results folders made before markers existed).
  std::vector<std::string> legacy_files;
};

// Throws InputError(path, 0, flag, why) unless `path` may become the command's output folder:
//  - it does not exist and its nearest existing ancestor is a folder we can create entries in;
//  - or it is an empty folder;
//  - or it holds the marker of the same command and (kReplace) --force was given;
//  - or (kUpdate) it holds the marker or a legacy file, or --force was given.
// Always refused: a path that is not a folder, ".", "..", the current folder or one of its
// parents (kReplace), a symbolic link (kReplace), a path equal to an input, inside an input
// folder, or (kReplace) a folder that holds an input. Removes stale staging siblings of dead
// processes (see remove_stale_staging).
void check_output_dir(const std::filesystem::path& path, const OutputRules& rules);

// The same for a single output file (eval --json, gmm --per-frame, bench render --out):
// refused when it names a folder (an existing one, or a path ending in '/'), equals one of the
// inputs or lies inside an input folder, or its folder cannot be created or written; an
// existing file is overwritten only with --force (a file carries no marker, so mcvo cannot tell
// its own earlier output from a user's file).
void check_output_file(const std::filesystem::path& path, const OutputRules& rules);

// Throws InputError when two output paths of one command are the same or one lies inside the other.
void check_distinct_outputs(const std::vector<std::pair<std::string, std::filesystem::path>>& flag_paths);

// Removes the staging siblings of `path` left by processes that no longer run: folders
// `.NAME.partial-<pid>-<n>` (StagedDirectory) and files `NAME.tmp-<pid>-<n>` (write_file_atomic).
// Returns how many were removed.
int remove_stale_staging(const std::filesystem::path& path);

// A temporary path (file or folder) removed by the signal thread on SIGINT/SIGTERM/SIGHUP, for
// staging that is not a StagedDirectory (the runner's job folders).
void register_temporary(const std::filesystem::path& path);
void unregister_temporary(const std::filesystem::path& path);
// Renames a registered temporary path into place and unregisters it; never while the signal
// thread removes (a folder half removed must not be renamed into place).
void rename_temporary(const std::filesystem::path& from, const std::filesystem::path& to);

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread (call it first in main, before any
// thread starts, so that every thread inherits the mask) and starts a thread that waits for
// them: it removes every live staging folder and temporary file, then exits with 128 + signal
// (130 for SIGINT, 143 for SIGTERM). Child processes must unblock the signals before exec
// (unblock_cleanup_signals()).
void install_signal_cleanup();
// If the signal thread is cleaning up, blocks until it ends the process (so that main() does not
// exit with another code meanwhile, e.g. after a write into a removed folder failed); else returns.
void wait_for_signal_cleanup();
// Runs `/bin/sh -c command` (instead of std::system, whose child would inherit the blocked
// signals): the child gets an empty signal mask and SIGTERM when this process dies. Returns the
// exit code, 128 + signal if the child was killed, 127 if no shell could start.
int run_shell(const std::string& command);
// Restores an empty signal mask; async-signal-safe, for a child between fork and exec.
void unblock_cleanup_signals();

// A folder built under a temporary name beside its final path and renamed into place by
// commit(). If destroyed before commit() (or the process gets SIGINT/SIGTERM after
// install_signal_cleanup()), the partial folder is removed. A folder at the final path is
// replaced only at commit(); callers check the path first with check_output_dir().
class StagedDirectory {
 public:
  // With a command, commit() writes the output marker (mark_output) into the folder.
  explicit StagedDirectory(std::filesystem::path final_path, std::string command = "");
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write while staging.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  std::string command_;
  bool committed_ = false;
};

}  // namespace mcvo

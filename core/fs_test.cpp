#include "core/fs.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/test_support.hpp"

namespace mcvo {
namespace {
namespace fs = std::filesystem;

TEST(Fs, AtomicWriteReplacesWholeFile) {
  test::TempDir dir;
  const fs::path p = dir.path() / "a" / "b.txt";
  write_file_atomic(p, "first");
  write_file_atomic(p, "second");
  EXPECT_EQ(test::read_text(p), "second");
  int entries = 0;
  for (auto& e : fs::directory_iterator(p.parent_path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1);  // no temporary left behind
}

TEST(Fs, StagedDirectoryAppearsOnlyOnCommit) {
  test::TempDir dir;
  const fs::path final_path = dir.path() / "dataset";
  {
    StagedDirectory staged(final_path);
    test::write_text(staged.path() / "x.txt", "1");
    EXPECT_FALSE(fs::exists(final_path));
    // destroyed without commit: an interrupted job leaves nothing that looks complete
  }
  EXPECT_FALSE(fs::exists(final_path));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
  {
    StagedDirectory staged(final_path);
    test::write_text(staged.path() / "x.txt", "2");
    staged.commit();
  }
  EXPECT_EQ(test::read_text(final_path / "x.txt"), "2");
  {
    StagedDirectory staged(final_path);  // replacing an existing folder
    test::write_text(staged.path() / "y.txt", "3");
    staged.commit();
  }
  EXPECT_FALSE(fs::exists(final_path / "x.txt"));
  EXPECT_EQ(test::read_text(final_path / "y.txt"), "3");
}

// A dead process id for staging names: a child that has exited and been reaped.
long dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

OutputRules rules(const std::string& command, std::vector<fs::path> inputs = {}, bool force = false,
                  OutputUse use = OutputUse::kReplace) {
  OutputRules r;
  r.flag = "--out";
  r.command = command;
  r.inputs = std::move(inputs);
  r.force = force;
  r.use = use;
  return r;
}

TEST(Fs, StagedDirectoryWithCommandMarksItsOutput) {
  test::TempDir dir;
  const fs::path out = dir.path() / "run";
  {
    StagedDirectory staged(out, "run");
    staged.commit();
  }
  ASSERT_TRUE(output_marker(out).has_value());
  EXPECT_EQ(*output_marker(out), "run");
  EXPECT_FALSE(output_marker(dir.path()).has_value());
}

TEST(Fs, StagedDirectoryWithCommandNeverReplacesAForeignFolder) {
  test::TempDir dir;
  const fs::path out = dir.path() / "run";
  StagedDirectory staged(out, "run");
  test::write_text(out / "notes.txt", "made meanwhile by someone else");
  test::expect_input_error([&] { staged.commit(); }, {out.string(), "not its output"});
  EXPECT_EQ(test::read_text(out / "notes.txt"), "made meanwhile by someone else");
}

TEST(Fs, OutputDirNewOrEmptyIsAccepted) {
  test::TempDir dir;
  EXPECT_NO_THROW(check_output_dir(dir.path() / "new" / "deeper", rules("run")));
  fs::create_directories(dir.path() / "empty");
  EXPECT_NO_THROW(check_output_dir(dir.path() / "empty", rules("run")));
  EXPECT_NO_THROW(check_output_dir(dir.path() / "empty/", rules("run")));
}

TEST(Fs, OutputDirOfUserFilesIsRefusedEvenWithForce) {
  test::TempDir dir;
  const fs::path out = dir.path() / "mine";
  test::write_text(out / "notes.txt", "keep me");
  test::expect_input_error([&] { check_output_dir(out, rules("render")); }, {out.string(), "--out", "not made by"});
  test::expect_input_error([&] { check_output_dir(out, rules("render", {}, true)); }, {"not made by"});
  EXPECT_EQ(test::read_text(out / "notes.txt"), "keep me");
}

TEST(Fs, OutputDirOfTheSameCommandNeedsForce) {
  test::TempDir dir;
  const fs::path out = dir.path() / "run";
  {
    StagedDirectory staged(out, "run");
    staged.commit();
  }
  test::expect_input_error([&] { check_output_dir(out, rules("run")); }, {"--force"});
  EXPECT_NO_THROW(check_output_dir(out, rules("run", {}, true)));
  // Another command's output is never replaced.
  test::expect_input_error([&] { check_output_dir(out, rules("render", {}, true)); }, {"mcvo run"});
}

TEST(Fs, OutputDirThatIsAFileIsRefused) {
  test::TempDir dir;
  const fs::path f = dir.path() / "file.txt";
  test::write_text(f, "x");
  test::expect_input_error([&] { check_output_dir(f, rules("run", {}, true)); }, {"not a folder"});
  test::expect_input_error([&] { check_output_dir(f / "sub", rules("run")); }, {"is not a folder"});
}

TEST(Fs, OutputDirNeverOverOrAroundAnInput) {
  test::TempDir dir;
  const fs::path ds = dir.path() / "parent" / "ds";
  test::write_text(ds / "mav0" / "x.csv", "1");
  test::expect_input_error([&] { check_output_dir(ds, rules("run", {ds}, true)); }, {"inputs"});
  test::expect_input_error([&] { check_output_dir(dir.path() / "parent", rules("run", {ds}, true)); },
                           {"holds the input"});
  test::expect_input_error([&] { check_output_dir(ds / "vo", rules("run", {ds})); }, {"inside the input"});
  const fs::path scen = dir.path() / "exp" / "scen.yaml";
  test::write_text(scen, "seed: 1\n");
  test::expect_input_error([&] { check_output_dir(dir.path() / "exp", rules("render", {scen}, true)); },
                           {"holds the input"});
  // The same folder spelled differently is still the input.
  test::expect_input_error([&] { check_output_dir(ds / ".." / "ds" / "", rules("run", {ds})); }, {"inputs"});
}

TEST(Fs, OutputDirDotAndUnwritableAreRefused) {
  test::TempDir dir;
  test::expect_input_error([&] { check_output_dir(".", rules("render")); }, {"'.'"});
  test::expect_input_error([&] { check_output_dir("..", rules("render")); }, {"'.'"});
  test::expect_input_error([&] { check_output_dir("/", rules("render")); }, {"'/'"});
  test::expect_input_error([&] { check_output_dir("/proc/x", rules("render")); }, {"/proc/x", "cannot be created"});
  test::expect_input_error([&] { check_output_dir("", rules("render")); }, {"empty"});
}

TEST(Fs, OutputDirUpdatedInPlaceAcceptsItsOwnAndLegacyFolders) {
  test::TempDir dir;
  const fs::path out = dir.path() / "results";
  test::write_text(out / "README.md", "# a user's readme");
  OutputRules r = rules("demo", {}, false, OutputUse::kUpdate);
  test::expect_input_error([&] { check_output_dir(out, r); }, {"--force"});
  r.legacy_files = {"sweep.json"};
  test::write_text(out / "sweep.json", "{}");
  EXPECT_NO_THROW(check_output_dir(out, r));
  r.legacy_files.clear();
  mark_output(out, "demo");
  EXPECT_NO_THROW(check_output_dir(out, r));  // a rerun updates its own folder without --force
  r.command = "sweep";
  test::expect_input_error([&] { check_output_dir(out, r); }, {"mcvo demo"});
}

TEST(Fs, OutputFileRules) {
  test::TempDir dir;
  const fs::path est = dir.path() / "est.tum";
  test::write_text(est, "0 0 0 0 0 0 0 1\n");
  OutputRules r = rules("eval", {est, dir.path() / "gt_dataset"}, true);
  r.flag = "--json";
  test::expect_input_error([&] { check_output_file(est, r); }, {est.string(), "--json", "inputs"});
  test::expect_input_error([&] { check_output_file(dir.path() / "." / "est.tum", r); }, {"inputs"});
  fs::create_directories(dir.path() / "gt_dataset");
  test::expect_input_error([&] { check_output_file(dir.path() / "gt_dataset" / "x.json", r); }, {"inside the input"});
  test::expect_input_error([&] { check_output_file(dir.path(), r); }, {"is a folder"});
  test::expect_input_error([&] { check_output_file(dir.path() / "new/", r); }, {"names a folder"});
  test::expect_input_error([&] { check_output_file("/proc/x/eval.json", r); }, {"/proc/x/eval.json", "cannot be created"});
  test::expect_input_error([&] { check_output_file(est / "x.json", r); }, {"is not a folder"});
  const fs::path old = dir.path() / "old.json";
  test::write_text(old, "{}");
  r.force = false;
  test::expect_input_error([&] { check_output_file(old, r); }, {"--force"});
  r.force = true;
  EXPECT_NO_THROW(check_output_file(old, r));
  EXPECT_NO_THROW(check_output_file(dir.path() / "sub" / "new.json", r));
}

TEST(Fs, DistinctOutputs) {
  EXPECT_NO_THROW(check_distinct_outputs({{"--json", "a.json"}, {"--csv", "a.csv"}, {"--md", ""}}));
  test::expect_input_error([] { check_distinct_outputs({{"--json", "a.json"}, {"--csv", "./a.json"}}); },
                           {"--csv", "--json"});
  test::expect_input_error([] { check_distinct_outputs({{"--out", "run"}, {"--overlays", "run/ov"}}); },
                           {"--overlays"});
}

TEST(Fs, StaleStagingOfDeadProcessesIsRemoved) {
  test::TempDir dir;
  const fs::path out = dir.path() / "ds";
  const long dead = dead_pid();
  const fs::path stale_dir = dir.path() / (".ds.partial-" + std::to_string(dead) + "-0");
  const fs::path stale_file = dir.path() / ("ds.tmp-" + std::to_string(dead) + "-3");
  const fs::path live = dir.path() / (".ds.partial-" + std::to_string(::getppid()) + "-0");
  const fs::path other = dir.path() / (".dsx.partial-" + std::to_string(dead) + "-0");
  test::write_text(stale_dir / "a.png", "x");
  test::write_text(stale_file, "x");
  test::write_text(live / "a.png", "x");
  test::write_text(other / "a.png", "x");
  EXPECT_EQ(remove_stale_staging(out), 2);
  EXPECT_FALSE(fs::exists(stale_dir));
  EXPECT_FALSE(fs::exists(stale_file));
  EXPECT_TRUE(fs::exists(live));   // its process still runs
  EXPECT_TRUE(fs::exists(other));  // another output's staging
  // A new StagedDirectory clears them too.
  test::write_text(stale_dir / "a.png", "x");
  StagedDirectory staged(out, "render");
  EXPECT_FALSE(fs::exists(stale_dir));
}

TEST(Fs, RunShellGivesTheExitCodeAndUnblockedSignals) {
  EXPECT_EQ(run_shell("exit 3"), 3);
  EXPECT_EQ(run_shell("kill -TERM $$; sleep 5"), 128 + SIGTERM);  // not blocked in the child
}

TEST(Fs, SigtermRemovesLiveStagingAndExits143) {
  test::TempDir dir;
  const fs::path out = dir.path() / "ds";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    install_signal_cleanup();
    StagedDirectory staged(out, "render");
    test::write_text(staged.path() / "frame.png", "x");
    [[maybe_unused]] auto n = ::write(ready[1], "r", 1);
    for (;;) ::pause();
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
}

}  // namespace
}  // namespace mcvo

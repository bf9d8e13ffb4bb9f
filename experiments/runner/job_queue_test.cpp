#include "experiments/runner/job_queue.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/test_support.hpp"

namespace fs = std::filesystem;
using mcvo::test::read_text;
using mcvo::test::TempDir;

namespace mcvo::runner {
namespace {

Command sh(const std::string& name, const std::string& script) { return Command{name, {"/bin/sh", "-c", script}}; }

int count_lines(const fs::path& p) {
  if (!fs::exists(p)) return 0;
  const std::string s = read_text(p);
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

int count_staging(const fs::path& parent) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(parent)) n += e.path().filename().string().find(".tmp-") != std::string::npos;
  return n;
}

// The pid of a process that has exited (reaped), so no live process owns it right now.
pid_t dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  ::waitpid(p, nullptr, 0);
  return p;
}

TEST(JobQueue, CommandsFillTheFolderWhichAppearsComplete) {
  TempDir tmp;
  Job j{"a", tmp.path() / "jobs" / "a", {}, {sh("one", "echo hello > {out}/x.txt"), sh("two", "cat {out}/x.txt > {out}/y.txt")}};
  const auto out = run_jobs({j}, RunnerOptions{});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].status, "ok");
  EXPECT_FALSE(out[0].reused);
  EXPECT_EQ(read_text(j.dir / "y.txt"), "hello\n");
  const auto rec = read_job_record(j.dir);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->status, "ok");
  ASSERT_EQ(rec->steps.size(), 2u);
  EXPECT_EQ(rec->steps[0].name, "one");
  // The record names the final folder, where the files are, not the staging one.
  EXPECT_NE(rec->steps[0].command.find((j.dir / "x.txt").string()), std::string::npos) << rec->steps[0].command;
  EXPECT_NE(read_text(j.dir / "log.txt").find("$ /bin/sh"), std::string::npos);
  EXPECT_EQ(count_staging(j.dir.parent_path()), 0);
}

TEST(JobQueue, FinishedJobIsSkippedOnRerun) {
  TempDir tmp;
  const fs::path counter = tmp.path() / "calls.txt";
  Job j{"a", tmp.path() / "a", {}, {sh("count", "echo x >> " + counter.string() + "; touch {out}/done")}};
  EXPECT_EQ(run_jobs({j}, RunnerOptions{})[0].status, "ok");
  const auto again = run_jobs({j}, RunnerOptions{});
  EXPECT_EQ(again[0].status, "ok");
  EXPECT_TRUE(again[0].reused);
  EXPECT_EQ(count_lines(counter), 1);
}

TEST(JobQueue, AJobFinishedByAnotherBinaryIsRedone) {
  TempDir tmp;
  const fs::path counter = tmp.path() / "calls.txt";
  Job j{"a", tmp.path() / "a", {}, {sh("count", "echo x >> " + counter.string() + "; touch {out}/done")}};
  RunnerOptions first;
  first.binary_id = "abc1234 (Release, GNU 12.2.0, baseline sse2)";
  first.binary_json = R"({"commit": "abc1234", "dirty": false})";
  run_jobs({j}, first);
  const auto rec = read_job_record(j.dir);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->binary_id, first.binary_id);
  EXPECT_NE(read_text(j.dir / "job.json").find("\"commit\": \"abc1234\""), std::string::npos);
  // Same command line, same binary: reused.
  auto out = run_jobs({j}, first);
  EXPECT_TRUE(out[0].reused);
  EXPECT_EQ(count_lines(counter), 1);
  // Same command line, another binary (a rebuild after a commit): redone, and recorded as such.
  RunnerOptions second = first;
  second.binary_id = "def5678 (Release, GNU 12.2.0, baseline sse2)";
  out = run_jobs({j}, second);
  EXPECT_FALSE(out[0].reused);
  EXPECT_TRUE(out[0].redone_other_binary);
  EXPECT_EQ(count_lines(counter), 2);
  EXPECT_EQ(read_job_record(j.dir)->binary_id, second.binary_id);
  // A record without identity (written before identities existed) is never taken for this binary.
  test::write_text(j.dir / "job.json", R"({"id": "a", "status": "ok", "steps": [], "commands": )" +
                                     nlohmann::json(planned_commands(j)).dump() + "}");
  out = run_jobs({j}, second);
  EXPECT_FALSE(out[0].reused);
  EXPECT_EQ(count_lines(counter), 3);
}

TEST(JobQueue, FailureStopsTheJobBlocksDependentsAndIsKeptUnlessRetried) {
  TempDir tmp;
  const fs::path flag = tmp.path() / "fixed";
  const fs::path counter = tmp.path() / "calls.txt";
  Job a{"a", tmp.path() / "a", {},
        {sh("check", "echo x >> " + counter.string() + "; test -e " + flag.string()), sh("after", "touch {out}/after")}};
  Job b{"b", tmp.path() / "b", {"a"}, {sh("b", "touch {out}/b")}};
  Job c{"c", tmp.path() / "c", {"b"}, {sh("c", "touch {out}/c")}};
  auto out = run_jobs({a, b, c}, RunnerOptions{});
  EXPECT_EQ(out[0].status, "failed");
  EXPECT_EQ(out[0].record.failed_command, "check");
  ASSERT_EQ(out[0].record.steps.size(), 1u);  // "after" never ran
  EXPECT_EQ(out[0].record.steps[0].exit_code, 1);
  EXPECT_FALSE(fs::exists(a.dir / "after"));
  EXPECT_EQ(out[1].status, "blocked");
  EXPECT_EQ(out[2].status, "blocked");  // blocking cascades
  EXPECT_FALSE(fs::exists(b.dir));
  EXPECT_EQ(read_job_record(a.dir)->status, "failed");

  // Rerun: the recorded failure stands.
  out = run_jobs({a, b, c}, RunnerOptions{});
  EXPECT_EQ(out[0].status, "failed");
  EXPECT_TRUE(out[0].reused);
  EXPECT_EQ(count_lines(counter), 1);

  // With retry_failed and the cause fixed, everything runs.
  test::write_text(flag, "");
  RunnerOptions retry;
  retry.retry_failed = true;
  out = run_jobs({a, b, c}, retry);
  EXPECT_EQ(out[0].status, "ok");
  EXPECT_EQ(out[2].status, "ok");
  EXPECT_TRUE(fs::exists(a.dir / "after"));
  EXPECT_TRUE(fs::exists(c.dir / "c"));
  EXPECT_EQ(count_lines(counter), 2);
}

TEST(JobQueue, StagingFolderOfADeadProcessIsRemovedAndTheJobRedone) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "a";
  // What a killed run leaves: a half-written staging folder and no final folder.
  const fs::path stale = dir.parent_path() / ("a.tmp-" + std::to_string(dead_pid()) + "-3");
  test::write_text(stale / "partial.txt", "half");
  // A staging folder of a live process (our parent) belongs to a concurrent run: left alone.
  const fs::path live = dir.parent_path() / ("a.tmp-" + std::to_string(::getppid()) + "-1");
  fs::create_directories(live);
  Job j{"a", dir, {}, {sh("w", "echo full > {out}/result.txt")}};
  const auto out = run_jobs({j}, RunnerOptions{});
  EXPECT_EQ(out[0].status, "ok");
  EXPECT_FALSE(out[0].reused);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_EQ(read_text(dir / "result.txt"), "full\n");
  EXPECT_FALSE(fs::exists(dir / "partial.txt"));
}

TEST(JobQueue, FinishedJobWithDifferentCommandsIsRedone) {
  TempDir tmp;
  Job j{"a", tmp.path() / "a", {}, {sh("w", "echo one > {out}/v")}};
  run_jobs({j}, RunnerOptions{});
  EXPECT_TRUE(run_jobs({j}, RunnerOptions{})[0].reused);
  j.commands = {sh("w", "echo two > {out}/v")};  // e.g. the sweep file now sets another option
  const auto out = run_jobs({j}, RunnerOptions{});
  EXPECT_FALSE(out[0].reused);
  EXPECT_EQ(read_text(j.dir / "v"), "two\n");
}

TEST(JobQueue, FolderWithUnreadableRecordIsRedone) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "a";
  test::write_text(dir / "job.json", "{ truncated");
  Job j{"a", dir, {}, {sh("w", "touch {out}/ok")}};
  EXPECT_FALSE(run_jobs({j}, RunnerOptions{})[0].reused);
  EXPECT_TRUE(fs::exists(dir / "ok"));
}

TEST(JobQueue, ForeignFolderAtAJobPathIsRefusedNotDeleted) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "a";
  test::write_text(dir / "notes.txt", "a user's file");
  Job j{"a", dir, {}, {sh("w", "touch {out}/ok")}};
  test::expect_input_error([&] { run_jobs({j}, RunnerOptions{}); }, {dir.string(), "not a job folder"});
  EXPECT_EQ(read_text(dir / "notes.txt"), "a user's file");
  EXPECT_FALSE(fs::exists(dir / "ok"));
}

TEST(JobQueue, KilledRunnerLeavesNoFinishedFolderAndResumes) {
  TempDir tmp;
  const fs::path started = tmp.path() / "started";
  Job quick{"quick", tmp.path() / "quick", {}, {sh("w", "touch {out}/q")}};
  Job slow{"slow", tmp.path() / "slow", {"quick"},
           {sh("w", "echo partial > {out}/part.txt; touch " + started.string() + "; sleep 30; touch {out}/end")}};
  const pid_t child = ::fork();
  if (child == 0) {
    run_jobs({quick, slow}, RunnerOptions{});
    ::_exit(0);
  }
  for (int i = 0; i < 200 && !fs::exists(started); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_TRUE(fs::exists(started));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_TRUE(read_job_record(quick.dir).has_value());
  EXPECT_FALSE(fs::exists(slow.dir));
  EXPECT_EQ(count_staging(tmp.path()), 1);

  // The rerun keeps the finished job, discards the partial one and completes it.
  slow.commands = {sh("w", "touch {out}/end")};
  const auto out = run_jobs({quick, slow}, RunnerOptions{});
  EXPECT_TRUE(out[0].reused);
  EXPECT_EQ(out[1].status, "ok");
  EXPECT_FALSE(out[1].reused);
  EXPECT_TRUE(fs::exists(slow.dir / "end"));
  EXPECT_FALSE(fs::exists(slow.dir / "part.txt"));
  EXPECT_EQ(count_staging(tmp.path()), 0);
}

TEST(JobQueue, DependentJobSeesItsDependencyFinished) {
  TempDir tmp;
  Job a{"a", tmp.path() / "a", {}, {sh("w", "sleep 0.2; echo data > {out}/d")}};
  Job b{"b", tmp.path() / "b", {"a"}, {sh("r", "cp " + (tmp.path() / "a" / "d").string() + " {out}/copy")}};
  RunnerOptions o;
  o.jobs = 4;
  const auto out = run_jobs({b, a}, o);  // listed before its dependency on purpose
  EXPECT_EQ(out[0].status, "ok");
  EXPECT_EQ(read_text(b.dir / "copy"), "data\n");
}

TEST(JobQueue, IndependentJobsRunAtTheSameTime) {
  // Each job waits (up to 10 s) for the other's marker: both finish only if they overlap.
  TempDir tmp;
  const std::string m1 = (tmp.path() / "m1").string(), m2 = (tmp.path() / "m2").string();
  auto rendezvous = [](const std::string& mine, const std::string& other) {
    return "touch " + mine + "; i=0; while [ ! -e " + other + " ] && [ $i -lt 200 ]; do sleep 0.05; i=$((i+1)); done; test -e " + other;
  };
  Job a{"a", tmp.path() / "a", {}, {sh("w", rendezvous(m1, m2))}};
  Job b{"b", tmp.path() / "b", {}, {sh("w", rendezvous(m2, m1))}};
  RunnerOptions o;
  o.jobs = 2;
  const auto out = run_jobs({a, b}, o);
  EXPECT_EQ(out[0].status, "ok");
  EXPECT_EQ(out[1].status, "ok");
}

TEST(JobQueue, RejectsDuplicateUnknownAndCyclicDependencies) {
  TempDir tmp;
  Job a{"a", tmp.path() / "a", {}, {}};
  Job a2{"a", tmp.path() / "a2", {}, {}};
  EXPECT_THROW(run_jobs({a, a2}, RunnerOptions{}), std::invalid_argument);
  Job b{"b", tmp.path() / "b", {"nope"}, {}};
  EXPECT_THROW(run_jobs({b}, RunnerOptions{}), std::invalid_argument);
  Job c{"c", tmp.path() / "c", {"d"}, {}};
  Job d{"d", tmp.path() / "d", {"c"}, {}};
  EXPECT_THROW(run_jobs({c, d}, RunnerOptions{}), std::invalid_argument);
  RunnerOptions bad;
  bad.jobs = 0;
  EXPECT_NE(bad.check().find("jobs"), std::string::npos);
}

TEST(JobQueue, MissingExecutableIsAFailedStepNotACrash) {
  TempDir tmp;
  Job j{"a", tmp.path() / "a", {}, {Command{"x", {(tmp.path() / "no-such-binary").string()}}}};
  const auto out = run_jobs({j}, RunnerOptions{});
  EXPECT_EQ(out[0].status, "failed");
  EXPECT_EQ(out[0].record.steps.at(0).exit_code, 127);
}

}  // namespace
}  // namespace mcvo::runner

# SIGKILL of `mcvo sweep` while its VO run job runs: the finished render job is kept, the run job's
# staging folder is not taken for a result; the rerun removes it, reuses the dataset (not rendered
# again) and completes the sweep.
source "$SRC/tests/faults/faults_lib.sh"
write_tiny_sweep tiny.yaml
start_mcvo sweep tiny.yaml --out results --work work --jobs 1
wait_for_glob './work/runs/*.tmp-*' 120
kill_and_reap KILL
[ "$KILLED_RC" = 137 ] || fail "expected exit 137 after SIGKILL, got $KILLED_RC"
[ -f work/datasets/*/job.json ] || fail "the finished render job was not kept"
[ -z "$(find work/runs -mindepth 1 -maxdepth 1 ! -name '*.tmp-*')" ] || fail "a run job looks finished: $(ls work/runs)"
snapshot work/datasets
sleep 0.5  # the killed sweep's children end on SIGTERM (PR_SET_PDEATHSIG)
run_mcvo sweep tiny.yaml --out results --work work --jobs 1
expect_exit 0
expect_unchanged work/datasets
[ -z "$(find work/runs -maxdepth 1 -name '*.tmp-*')" ] || fail "stale staging kept: $(ls work/runs)"
grep -q ',ok' results/summary.csv || fail "summary.csv has no ok run: $(cat results/summary.csv)"
grep -qx "mcvo sweep" results/.mcvo-output || fail "results not marked as a sweep output"

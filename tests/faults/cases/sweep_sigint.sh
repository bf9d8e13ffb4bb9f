# SIGINT (Ctrl-C) of `mcvo sweep` while a job runs: exit 130, the running job's staging folder is
# removed (its child gets SIGTERM and removes its own), and the rerun completes the sweep.
source "$SRC/tests/faults/faults_lib.sh"
write_tiny_sweep tiny.yaml
start_mcvo sweep tiny.yaml --out results --work work --jobs 1
wait_for_glob './work/runs/*.tmp-*' 120
kill_and_reap INT
[ "$KILLED_RC" = 130 ] || fail "expected exit 130 after SIGINT, got $KILLED_RC: $(tail -3 bg.err)"
sleep 1  # the child ends on SIGTERM (PR_SET_PDEATHSIG) and removes its own staging
[ -z "$(find work -name '*.tmp-*' -o -name '.*.partial-*')" ] || fail "staging left: $(find work -name '*.tmp-*' -o -name '.*.partial-*')"
[ -z "$(ls work/runs)" ] || fail "a run job looks finished: $(ls work/runs)"
run_mcvo sweep tiny.yaml --out results --work work --jobs 1
expect_exit 0
grep -q ',ok' results/summary.csv || fail "summary.csv has no ok run"

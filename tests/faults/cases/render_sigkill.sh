# SIGKILL during `mcvo render`: no dataset at the output path (the staging folder stays), `mcvo run`
# on it is refused, the rerun removes the dead staging folder and completes.
source "$SRC/tests/faults/faults_lib.sh"
start_mcvo render "$SRC/experiments/scenarios/default.yaml" --out ds "${SLOW_SETS[@]}"
wait_for_glob './.ds.partial-*/mav0/cam0/data/*.png' 60
kill_and_reap KILL
[ "$KILLED_RC" = 137 ] || fail "expected exit 137 after SIGKILL, got $KILLED_RC"
[ -e ds ] && fail "a killed render left a dataset at ds"
[ -n "$(find . -maxdepth 1 -name '.ds.partial-*')" ] || fail "expected the killed render's staging folder"
run_mcvo run ds --out vo
expect_exit 2
expect_absent vo
render_tiny ds "${SLOW_SETS[@]}"
expect_absent .ds.partial
[ -f ds/.mcvo-output ] && [ -f ds/mav0/cam0/data.csv ] || fail "rerun did not complete the dataset"
run_mcvo run ds --out vo --quiet --max-frames 3
[ -f vo/run.json ] || fail "run on the rerendered dataset failed (exit $RC)"

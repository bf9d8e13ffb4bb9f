# SIGINT (Ctrl-C) during `mcvo render`: exit 130, the partial dataset is removed.
source "$SRC/tests/faults/faults_lib.sh"
start_mcvo render "$SRC/experiments/scenarios/default.yaml" --out ds "${SLOW_SETS[@]}"
wait_for_glob './.ds.partial-*/mav0/cam0/data/*.png' 60
kill_and_reap INT
[ "$KILLED_RC" = 130 ] || fail "expected exit 130 after SIGINT, got $KILLED_RC: $(tail -3 bg.err)"
expect_absent ds

# SIGTERM during `mcvo render`: exit 143, the partial dataset is removed, nothing left beside ds.
source "$SRC/tests/faults/faults_lib.sh"
start_mcvo render "$SRC/experiments/scenarios/default.yaml" --out ds "${SLOW_SETS[@]}"
wait_for_glob './.ds.partial-*/mav0/cam0/data/*.png' 60
kill_and_reap TERM
[ "$KILLED_RC" = 143 ] || fail "expected exit 143 after SIGTERM, got $KILLED_RC: $(tail -3 bg.err)"
grep -q "interrupted by SIGTERM" bg.err || fail "no interruption message: $(tail -3 bg.err)"
expect_absent ds

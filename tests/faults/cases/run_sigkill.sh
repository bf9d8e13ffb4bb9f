# SIGKILL during `mcvo run`: no run folder at --out; a second run removes the dead staging folder and
# completes; the dataset is untouched.
source "$SRC/tests/faults/faults_lib.sh"
render_tiny ds --set rig.width=160 --set rig.height=120 --set duration_s=4
snapshot ds
start_mcvo run ds --out vo --overlays ov --overlay-every 1
wait_for_glob './.ov.partial-*/000001_cam0.png' 120
kill_and_reap KILL
[ "$KILLED_RC" = 137 ] || fail "expected exit 137 after SIGKILL, got $KILLED_RC"
[ -e vo ] && fail "a killed run left a run folder at vo"
[ -e ov ] && fail "a killed run left an overlays folder at ov"
[ -n "$(find . -maxdepth 1 -name '.vo.partial-*')" ] || fail "expected the killed run's staging folder"
# eval on the missing run output is refused, not scored.
run_mcvo eval --gt ds --est vo/trajectory.tum
expect_exit 2
run_mcvo run ds --out vo --overlays ov --quiet --max-frames 5
[ -f vo/run.json ] || fail "rerun failed (exit $RC): $(tail -3 "$ERR")"
expect_absent .vo.partial
expect_absent .ov.partial
expect_unchanged ds

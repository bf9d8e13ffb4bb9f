# SIGTERM during `mcvo run`: exit 143, no run folder and no staging left; the dataset is untouched.
source "$SRC/tests/faults/faults_lib.sh"
render_tiny ds --set rig.width=160 --set rig.height=120 --set duration_s=4
snapshot ds
start_mcvo run ds --out vo --overlays ov --overlay-every 1
wait_for_glob './.ov.partial-*/000001_cam0.png' 120
kill_and_reap TERM
[ "$KILLED_RC" = 143 ] || fail "expected exit 143 after SIGTERM, got $KILLED_RC: $(tail -3 bg.err)"
expect_absent vo
expect_absent ov
expect_unchanged ds

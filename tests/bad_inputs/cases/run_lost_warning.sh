# More than 10 % of frames lost: a warning on stderr and in run.json "warnings" (exit 0: poses exist).
render_tiny ds --set rig.width=160 --set rig.height=120 --set duration_s=1
run_mcvo run ds --out vo --quiet --set tracker.min_inliers=100000
expect_exit 0
expect_err "^mcvo run: warning: [0-9]+ of 20 frames \([0-9]+ %\) lost"
grep -Eq '"[0-9]+ of 20 frames \([0-9]+ %\) lost' vo/run.json || fail "run.json lacks the warning"

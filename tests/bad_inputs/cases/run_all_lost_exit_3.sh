# `mcvo run` on a dataset where every frame is lost (64x48: too few points) exits 3 with a one-line
# reason; the run folder is still written and run.json names the reason in "warnings".
render_tiny ds
run_mcvo run ds --out vo
expect_exit 3
expect_err "^mcvo run: no pose estimated: every one of the 2 frames was lost \(mostly: .+\) \(exit 3\)$"
[ -f vo/run.json ] && [ -f vo/frames.csv ] || fail "no run folder written"
grep -q '"no pose estimated: every one of the 2 frames was lost' vo/run.json || fail "run.json lacks the warning"

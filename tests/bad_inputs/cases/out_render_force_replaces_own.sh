# An earlier `mcvo render` output is replaced only with --force; the marker names the command.
render_tiny ds
grep -qx "mcvo render" ds/.mcvo-output || fail "ds/.mcvo-output does not name mcvo render"
snapshot ds
run_mcvo render "$SRC/experiments/scenarios/default.yaml" --out ds "${TINY_SETS[@]}"
expect_exit 2
expect_err "ds: key '--out': holds an earlier .mcvo render. output; pass --force"
expect_unchanged ds
render_tiny ds --force
[ -f ds/mav0/cam0/data.csv ] || fail "no dataset after --force"
expect_absent .ds.old
# A run output is no render output: never replaced by render.
run_mcvo run ds --out vo --quiet --max-frames 1
[ -d vo ] || fail "run did not write vo (exit $RC)"
snapshot vo
run_mcvo render "" --out vo --force "${TINY_SETS[@]}"
expect_exit 2
expect_err "holds the output of .mcvo run."
expect_unchanged vo

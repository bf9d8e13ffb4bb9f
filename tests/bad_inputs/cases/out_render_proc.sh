# `mcvo render --out /proc/x`: exit 2 naming /proc/x (not the staging path), before any rendering.
run_mcvo render "" --out /proc/x "${TINY_SETS[@]}"
expect_exit 2
expect_err "^mcvo: error: /proc/x: key '--out': cannot be created"
grep -q "partial\|filesystem error" "$ERR" && fail "message names the staging path or a filesystem error"
true

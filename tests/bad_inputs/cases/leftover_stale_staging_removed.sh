# Staging siblings of a dead process (as a SIGKILL leaves them) are removed by the next render and run.
mkdir -p .ds.partial-999999999-0/mav0 .vo.partial-999999999-3 && touch .ds.partial-999999999-0/mav0/x.png ds.tmp-999999999-1
render_tiny ds
expect_absent .ds.partial-999999999-0
[ -e ds.tmp-999999999-1 ] && fail "stale ds.tmp-999999999-1 kept"
run_mcvo run ds --out vo --quiet
[ -d vo ] || fail "run failed: $RC"
expect_absent .vo.partial-999999999-3
true

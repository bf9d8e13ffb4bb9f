# An existing output file is overwritten only with --force (a file carries no marker).
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > gt.tum
for i in 0 1 2 3 4 5 6 7 8 9; do echo "$i.0 $i.0 0 0 0 0 0 1"; done > est.tum
echo '{"mine": true}' > eval.json
snapshot eval.json
run_mcvo eval --gt gt.tum --est est.tum --json eval.json
expect_exit 2
expect_err "eval.json: key '--json': exists; pass --force"
expect_unchanged eval.json
run_mcvo eval --gt gt.tum --est est.tum --json eval.json --force
expect_exit 0
grep -q ate eval.json || fail "eval.json not rewritten with --force"
expect_absent eval.json.tmp

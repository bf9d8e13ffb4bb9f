. "$SRC/tests/bad_inputs/helpers.sh"
# an empty estimate
make_tum gt.tum 50
make_tum est.tum 50 0.01
: > est.tum
run_mcvo eval --gt gt.tum --est est.tum --json out.json
expect_exit 2; expect_err 'est\.tum.*empty'; expect_absent out.json

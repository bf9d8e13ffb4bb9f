. "$SRC/tests/bad_inputs/helpers.sh"

# --frames naming a file that does not exist
make_tum gt.tum 30
make_tum est.tum 30 0.01
run_mcvo eval --gt gt.tum --est est.tum --frames nope.csv --json out.json
expect_exit 2; expect_err 'nope\.csv.*not found'; expect_absent out.json

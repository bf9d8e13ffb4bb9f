. "$SRC/tests/bad_inputs/helpers.sh"
# a TUM row with 7 columns
make_tum gt.tum 50
make_tum est.tum 50 0.01
sed -i '7s/ 1$//' est.tum
run_mcvo eval --gt gt.tum --est est.tum --json out.json
expect_exit 2; expect_err 'est\.tum:7: key .columns.*8 columns, got 7'; expect_absent out.json

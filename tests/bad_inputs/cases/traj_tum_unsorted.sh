. "$SRC/tests/bad_inputs/helpers.sh"
# TUM rows out of order
make_tum gt.tum 50
make_tum est.tum 50 0.01
sed -i '10s/^0.8 /0.95 /' gt.tum
run_mcvo eval --gt gt.tum --est est.tum --json out.json
expect_exit 2; expect_err 'gt\.tum:11: key .timestamp.*increasing'; expect_absent out.json

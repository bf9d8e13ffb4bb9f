. "$SRC/tests/bad_inputs/helpers.sh"
# a TUM quaternion that is far from unit
make_tum gt.tum 50
make_tum est.tum 50 0.01
sed -i '4s/ 1$/ 5/' est.tum
run_mcvo eval --gt gt.tum --est est.tum --json out.json
expect_exit 2; expect_err 'est\.tum:4: key .quaternion.*unit'; expect_absent out.json

. "$SRC/tests/bad_inputs/helpers.sh"
# a NaN coordinate in a TUM file
make_tum gt.tum 50
make_tum est.tum 50 0.01
sed -i '5s/^\([^ ]*\) [^ ]*/\1 nan/' est.tum
run_mcvo eval --gt gt.tum --est est.tum --json out.json
expect_exit 2; expect_err 'est\.tum:5: key .tx.*finite'; expect_absent out.json

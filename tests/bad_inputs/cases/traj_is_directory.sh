. "$SRC/tests/bad_inputs/helpers.sh"
# an estimate path that is a directory: named as a directory, not "file is empty"
make_tum gt.tum 50
make_tum est.tum 50 0.01
mkdir estdir
run_mcvo eval --gt gt.tum --est estdir --json out.json
expect_exit 2; expect_err 'estdir.*directory'; expect_absent out.json

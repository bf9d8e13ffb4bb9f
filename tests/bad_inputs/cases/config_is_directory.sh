. "$SRC/tests/bad_inputs/helpers.sh"

# a --config path that is a directory
make_euroc ds
mkdir vo.yaml
run_mcvo run ds --config vo.yaml --out out
expect_exit 2; expect_err 'vo\.yaml.*directory'; expect_absent out

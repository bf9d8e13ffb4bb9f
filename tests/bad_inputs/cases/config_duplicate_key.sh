. "$SRC/tests/bad_inputs/helpers.sh"

# a duplicate key in a vo.yaml given to mcvo run --config
make_euroc ds
printf 'tracker:\n  levels: 3\n  levels: 4\n' > vo.yaml
run_mcvo run ds --config vo.yaml --out out
expect_exit 2; expect_err 'vo\.yaml:3: key .tracker\.levels.*duplicate'; expect_absent out

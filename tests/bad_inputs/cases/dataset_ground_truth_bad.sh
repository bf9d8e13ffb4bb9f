. "$SRC/tests/bad_inputs/helpers.sh"
# a ground-truth CSV with a non-unit quaternion
make_euroc ds
sed -i 's/^50000000,0.5,0,0,1,0,0,0/50000000,0.5,0,0,3,0,0,0/' ds/mav0/state_groundtruth_estimate0/data.csv
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'state_groundtruth_estimate0/data\.csv:3: key .quaternion'; expect_absent out; expect_unchanged ds

. "$SRC/tests/bad_inputs/helpers.sh"
# intrinsics with three numbers
make_euroc ds
sed -i 's/intrinsics: \[30, 30, 16, 12\]/intrinsics: [30, 30, 16]/' ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml:13: key .intrinsics.*4 numbers'; expect_absent out; expect_unchanged ds

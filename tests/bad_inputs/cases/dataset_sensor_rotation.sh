. "$SRC/tests/bad_inputs/helpers.sh"
# T_BS whose rotation block is not a rotation
make_euroc ds
sed -i 's/data: \[0, 0, 1, 0,/data: [0, 0, 2, 0,/' ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml:3: key .T_BS.*rotation'; expect_absent out; expect_unchanged ds

. "$SRC/tests/bad_inputs/helpers.sh"
# resolution: [0, 0] in sensor.yaml is reported at its own line and key (not intrinsics)
make_euroc ds
sed -i 's/resolution: \[32, 24\]/resolution: [0, 0]/' ds/mav0/cam1/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/sensor\.yaml:11: key .resolution.*\[8, 16384\]'; expect_absent out; expect_unchanged ds

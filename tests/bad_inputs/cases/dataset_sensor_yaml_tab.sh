. "$SRC/tests/bad_inputs/helpers.sh"
# a tab in the indentation of sensor.yaml
make_euroc ds
sed -i 's/^  cols: 4/\tcols: 4/' ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml:4: .*tab'; expect_absent out; expect_unchanged ds

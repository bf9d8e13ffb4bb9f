. "$SRC/tests/bad_inputs/helpers.sh"
# a duplicate key in sensor.yaml
make_euroc ds
printf 'rate_hz: 30\n' >> ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml:[0-9]+: key .rate_hz.*duplicate'; expect_absent out; expect_unchanged ds

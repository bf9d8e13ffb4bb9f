. "$SRC/tests/bad_inputs/helpers.sh"
# rate_hz that is not a number (was an internal YAML conversion error)
make_euroc ds
sed -i 's/rate_hz: 20/rate_hz: fast/' ds/mav0/cam1/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/sensor\.yaml:10: key .rate_hz.*number'; expect_absent out; expect_unchanged ds

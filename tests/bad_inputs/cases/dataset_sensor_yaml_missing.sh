. "$SRC/tests/bad_inputs/helpers.sh"
# a camera folder without sensor.yaml
make_euroc ds
rm ds/mav0/cam1/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/sensor\.yaml.*not found'; expect_absent out; expect_unchanged ds

. "$SRC/tests/bad_inputs/helpers.sh"
# a sensor.yaml that is a directory
make_euroc ds
rm ds/mav0/cam0/sensor.yaml && mkdir ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml.*directory'; expect_absent out; expect_unchanged ds

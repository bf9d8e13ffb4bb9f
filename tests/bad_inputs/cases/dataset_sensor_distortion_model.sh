. "$SRC/tests/bad_inputs/helpers.sh"
# a distortion model mcvo does not know
make_euroc ds
sed -i 's/distortion_model: none/distortion_model: fisheye62/' ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml:14: key .distortion_model.*fisheye62'; expect_absent out; expect_unchanged ds

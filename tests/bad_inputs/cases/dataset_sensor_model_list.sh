. "$SRC/tests/bad_inputs/helpers.sh"
# camera_model given as a list (was silently read as the default, pinhole)
make_euroc ds
sed -i 's/camera_model: pinhole/camera_model: [a]/' ds/mav0/cam0/sensor.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam0/sensor\.yaml:12: key .camera_model.*single value'; expect_absent out; expect_unchanged ds

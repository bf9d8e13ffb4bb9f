. "$SRC/tests/bad_inputs/helpers.sh"

# an image of another size than sensor.yaml says
make_euroc ds
make_png ds/mav0/cam1/data/0.png 40 30
run_mcvo run ds --out out
expect_exit 2; expect_err 'cam1/data/0\.png.*40x30.*cam1/sensor\.yaml.*32x24'; expect_absent out

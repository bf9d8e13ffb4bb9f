. "$SRC/tests/bad_inputs/helpers.sh"
# a lamp in body.yaml with cos_outer > cos_inner: the message names body.yaml, line and key
make_euroc ds
printf 'illuminators:\n  - {position: [0, 0, 1], axis: [1, 0, 0], intensity_w_sr: 5, cos_inner: 0.5, cos_outer: 0.9}\n' > ds/mav0/body.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'mav0/body\.yaml:2: key .illuminators\[0\]\.cos_outer'; expect_absent out; expect_unchanged ds

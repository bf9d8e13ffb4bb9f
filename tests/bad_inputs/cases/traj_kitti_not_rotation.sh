. "$SRC/tests/bad_inputs/helpers.sh"
# a KITTI row whose rotation block is not a rotation
make_tum gt.tum 50
make_tum est.tum 50 0.01
printf '1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 1 0 1 0 0 0 0 1 0\n' > k.txt
run_mcvo eval --gt k.txt --est est.tum --json out.json
expect_exit 2; expect_err 'k\.txt:2: key .rotation'; expect_absent out.json

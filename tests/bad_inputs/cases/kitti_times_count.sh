. "$SRC/tests/bad_inputs/helpers.sh"
# times.txt with fewer times than images
make_kitti seq
printf '0.0\n' > seq/times.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'times\.txt.*1 times for 2 images'; expect_absent out

. "$SRC/tests/bad_inputs/helpers.sh"
# a times.txt line that is not a time
make_kitti seq
printf '0.0\nsoon\n' > seq/times.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'times\.txt:2: .*soon'; expect_absent out

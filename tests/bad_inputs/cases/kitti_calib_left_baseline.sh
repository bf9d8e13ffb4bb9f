. "$SRC/tests/bad_inputs/helpers.sh"
# P1 with the right camera on the left
make_kitti seq
sed -i '2s/-15/15/' seq/calib.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'calib\.txt:2: key .P1.*baseline'; expect_absent out

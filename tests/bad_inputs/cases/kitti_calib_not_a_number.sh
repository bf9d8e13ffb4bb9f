. "$SRC/tests/bad_inputs/helpers.sh"
# a calib.txt entry that is not a number
make_kitti seq
sed -i '2s/-15/minus15/' seq/calib.txt
run_mcvo run seq --out out
expect_exit 2; expect_err 'calib\.txt:2: key .P1.*minus15'; expect_absent out
